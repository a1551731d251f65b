#include "perception/map_image.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

namespace mbl {
namespace {

// BGR.
const cv::Scalar kWhite(255, 255, 255), kOrange(0, 140, 255), kGrey(110, 110, 110), kYellow(0, 220, 255),
    kRed(0, 0, 230), kLightBlue(230, 216, 173), kTea(80, 150, 200), kDim(70, 70, 70);

}  // namespace

std::vector<Vec2> FloorFootprint(const CameraModel& camera, double awareness) {
  const double w = camera.Width(), h = camera.Height();
  const double far_row = std::clamp(camera.FloorRow(awareness), 0.0, h);
  std::vector<Vec2> outline;
  if (far_row >= h) return outline;
  const auto add = [&](double u, double v) {
    if (auto p = camera.FloorPoint(u, v)) {
      const double r = Norm(*p);
      outline.push_back(r > awareness ? (awareness / r) * *p : *p);
    }
  };
  constexpr int kSteps = 16;
  for (int i = 0; i <= kSteps; ++i) add(w * i / kSteps, h);                       // bottom
  for (int i = 1; i <= kSteps; ++i) add(w, h + (far_row - h) * i / kSteps);       // right
  for (int i = 1; i <= kSteps; ++i) add(w - w * i / kSteps, far_row);             // far
  for (int i = 1; i < kSteps; ++i) add(0, far_row + (h - far_row) * i / kSteps);  // left
  return outline;
}

cv::Mat DrawMap(const SpatialMap& map, const Thread& thread, const Pose2& odometry, std::span<const Vec2> footprint,
                const MapImageOptions& options) {
  cv::Mat image(options.size, options.size, CV_8UC3, cv::Scalar(0, 0, 0));
  const double c = options.size / 2.0;
  const auto px = [&](Vec2 p) {
    return cv::Point(static_cast<int>(std::lround(c - p.y * options.scale)),
                     static_cast<int>(std::lround(c - p.x * options.scale)));
  };
  const auto polar = [](double r, double deg) {
    return Vec2{r * std::cos(DegToRad(deg)), r * std::sin(DegToRad(deg))};
  };
  // Awareness horizon, faint.
  cv::circle(image, px({0, 0}), static_cast<int>(map.Config().awareness_mm / 1000.0 * options.scale), kDim, 1,
             cv::LINE_AA);
  // Accessible area (grey) and areas of interest (yellow), one sector per bin.
  for (int b = 0; b < kBins; ++b) {
    const auto ub = static_cast<size_t>(b);
    const double acc = map.AccessibleMm()[ub] / 1000.0;
    if (acc > 0) {
      const cv::Point tri[3] = {px({0, 0}), px(polar(acc, b - 0.5)), px(polar(acc, b + 0.5))};
      cv::fillConvexPoly(image, tri, 3, kGrey, cv::LINE_AA);
    }
  }
  for (int b = 0; b < kBins; ++b) {
    const double d = map.InterestMm()[static_cast<size_t>(b)] / 1000.0;
    if (d <= 0) continue;
    const double inner = std::max(0.0, d - 0.2);
    const cv::Point quad[4] = {px(polar(inner, b - 0.5)), px(polar(d, b - 0.5)), px(polar(d, b + 0.5)),
                               px(polar(inner, b + 0.5))};
    cv::fillConvexPoly(image, quad, 4, kYellow, cv::LINE_AA);
  }
  // Unknown directions: red arcs just outside the robot.
  const int arc_r = static_cast<int>((options.robot_radius + 0.12) * options.scale);
  for (int b = 0; b < kBins; ++b) {
    if (!map.UnknownBins()[static_cast<size_t>(b)]) continue;
    // Image angle (clockwise from +x image axis) of robot bearing b: up is 0 bearing.
    cv::ellipse(image, px({0, 0}), {arc_r, arc_r}, 0, -90 - b - 0.5, -90 - b + 0.5, kRed, 2);
  }
  // Camera footprint.
  if (footprint.size() >= 2) {
    std::vector<cv::Point> outline;
    for (Vec2 p : footprint) outline.push_back(px(p));
    cv::polylines(image, outline, true, kWhite, 1, cv::LINE_AA);
  }
  // Boundary points.
  for (int b = 0; b < kBins; ++b) {
    const Source s = map.Sources()[static_cast<size_t>(b)];
    if (!IsObstacle(s)) continue;
    const cv::Point p = px(map.Point(b));
    cv::rectangle(image, p - cv::Point(1, 1), p + cv::Point(1, 1), s == Source::kPsd ? kOrange : kWhite, cv::FILLED);
  }
  // Thread, newest to oldest.
  for (size_t age = 0; age + 1 < thread.Size(); ++age) {
    const ThreadPoint a = thread.Recent(age);
    const ThreadPoint b = thread.Recent(age + 1);
    cv::line(image, px(odometry.ToLocal(a.Position())), px(odometry.ToLocal(b.Position())),
             b.interest ? kLightBlue : kTea, 2, cv::LINE_AA);
  }
  // The robot.
  const double r = options.robot_radius;
  const cv::Point robot[3] = {px({r, 0}), px({-0.6 * r, 0.6 * r}), px({-0.6 * r, -0.6 * r})};
  cv::fillConvexPoly(image, robot, 3, kWhite, cv::LINE_AA);
  return image;
}

}  // namespace mbl
