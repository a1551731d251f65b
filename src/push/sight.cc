#include "push/sight.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace mbl::push {
namespace {

// Colour by the dominant channel: shade and light scale all three, the hue stays.
bool Blue(const uint8_t* p) { return p[2] > p[0] + 40 && p[2] > p[1] + 30; }
bool Green(const uint8_t* p) { return p[1] > p[0] + 40 && p[1] > p[2] + 40; }

struct Blob {
  int pixels = 0;
  double column_sum = 0;
  int top = -1;                 // topmost row with a pixel
  int widest = 0;               // the most pixels in one row
  std::vector<int> bottom;      // per column: the lowest row with a pixel, -1 for none
  bool touches_bottom = false;  // a pixel in the last row
  bool touches_side = false;    // a pixel in the first or the last column
  double Column() const { return column_sum / pixels; }
};

template <class Is>
Blob Find(const Image& im, Is is) {
  Blob b;
  b.bottom.assign(im.width, -1);
  for (int row = 0; row < im.height; ++row) {
    const uint8_t* p = &im.rgb[static_cast<size_t>(row) * im.width * 3];
    int in_row = 0;
    for (int col = 0; col < im.width; ++col, p += 3) {
      if (!is(p)) continue;
      b.widest = std::max(b.widest, ++in_row);
      ++b.pixels;
      b.column_sum += col;
      if (b.top < 0) b.top = row;
      b.bottom[col] = row;
    }
  }
  b.touches_bottom = std::any_of(b.bottom.begin(), b.bottom.end(), [&](int r) { return r == im.height - 1; });
  b.touches_side = im.width > 0 && (b.bottom.front() >= 0 || b.bottom.back() >= 0);
  return b;
}

double BearingOf(const CameraModel& camera, double column) {
  const Vec3 ray = camera.Ray(column + 0.5, camera.HorizonRow());
  return std::atan2(ray.y, ray.x);
}

Vec2 Along(double bearing, double distance) { return {distance * std::cos(bearing), distance * std::sin(bearing)}; }

}  // namespace

std::optional<Sighting> SeeBox(const CameraFrame& frame, const RobotSpec& robot, double side) {
  if (!robot.camera || frame.image.width <= 0) return std::nullopt;
  const Blob blob = Find(frame.image, Blue);
  if (blob.pixels < 12) return std::nullopt;
  const CameraModel camera(*robot.camera, frame.pan, frame.tilt);
  Sighting s;
  s.pixels = blob.pixels;
  s.bearing = BearingOf(camera, blob.Column());
  s.close = blob.touches_bottom;
  if (s.close) {  // against the robot's front (or nearly)
    s.at = Along(s.bearing, robot.diameter / 2 + side / 2);
    return s;
  }
  // The foot of the visible face(s): where each column's lowest blue pixel meets the floor.
  std::vector<Vec2> foot;
  for (int col = 0; col < frame.image.width; ++col) {
    if (blob.bottom[col] < 0) continue;
    if (const auto p = camera.FloorPoint(col + 0.5, blob.bottom[col] + 1.0)) foot.push_back(*p);
  }
  if (foot.empty()) return std::nullopt;
  Vec2 mean;
  for (const Vec2& p : foot) mean = mean + (1.0 / static_cast<double>(foot.size())) * p;
  // The face: a box shows one face or two, meeting at the corner nearest the camera; the wider
  // of the two in the image (more columns: the one more square on) stretches from that corner to
  // one end of the foot.
  size_t corner = 0;
  for (size_t k = 1; k < foot.size(); ++k)
    if (Norm(foot[k]) < Norm(foot[corner])) corner = k;
  const Vec2 a = foot.front() - foot[corner], b = foot.back() - foot[corner];
  const Vec2 along = corner > foot.size() - 1 - corner ? a : b;
  const double sight = std::atan2(mean.y, mean.x);
  s.face = Norm(along) > 0 ? WrapAngle(std::atan2(along.y, along.x) - sight - kPi / 2) : 0.0;
  if (s.face > kPi / 2) s.face -= kPi;
  if (s.face < -kPi / 2) s.face += kPi;
  s.at = mean + Along(sight, side / 2);  // the centre: half a side beyond the face
  return s;
}

std::optional<Sighting> SeeTarget(const CameraFrame& frame, const RobotSpec& robot, double height, double diameter) {
  if (!robot.camera || frame.image.width <= 0) return std::nullopt;
  const Blob blob = Find(frame.image, Green);
  // Cut by the image's side, a post shows its grazed edge, which the renderer (like a real lens's
  // edge) gets wrong: only a whole post is placed.
  if (blob.pixels < 6 || blob.touches_side) return std::nullopt;
  const CameraModel camera(*robot.camera, frame.pan, frame.tilt);
  Sighting s;
  s.pixels = blob.pixels;
  const double column = blob.Column();
  s.bearing = BearingOf(camera, column);
  s.close = blob.top == 0 && blob.touches_bottom;
  if (blob.top > 0) {  // the top: where the ray through the top edge of the topmost pixel reaches the post's height
    const Vec3 ray = camera.Ray(column + 0.5, blob.top);
    const Vec3 o = camera.Origin();
    if (ray.z > 1e-6) {
      const double t = (height - o.z) / ray.z;
      const Vec2 rim{o.x + t * ray.x, o.y + t * ray.y};  // the top's near edge
      s.at = rim + Along(std::atan2(rim.y, rim.x), diameter / 2);
      return s;
    }
  }
  // Too near for its top to show (and its foot may be behind the box): its width in the image.
  const double distance = camera.Focal() * diameter / std::max(blob.widest, 1);
  s.at = camera.Origin().x * Vec2{1, 0} + Along(s.bearing, distance);
  return s;
}

}  // namespace mbl::push
