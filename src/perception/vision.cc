#include "perception/vision.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <opencv2/imgproc.hpp>

namespace mbl {

const char* SideName(Side side) {
  switch (side) {
    case Side::kLeft: return "left";
    case Side::kAhead: return "ahead";
    case Side::kRight: return "right";
  }
  return "?";
}

Side SideOf(double bearing, double ahead_half_width) {
  bearing = WrapAngle(bearing);
  if (bearing > ahead_half_width) return Side::kLeft;
  if (bearing < -ahead_half_width) return Side::kRight;
  return Side::kAhead;
}

namespace {

// max(R, G, B) and min(R, G, B) of `pixels` interleaved RGB pixels, in one pass that vectorises
// (with __restrict; twice as fast as splitting into planes and four OpenCV max/min calls).
void MaxAndMin(const uint8_t* __restrict rgb, size_t pixels, uint8_t* __restrict high, uint8_t* __restrict low) {
  for (size_t i = 0; i < pixels; ++i) {
    const uint8_t r = rgb[3 * i], g = rgb[3 * i + 1], b = rgb[3 * i + 2];
    high[i] = std::max(std::max(r, g), b);
    low[i] = std::min(std::min(r, g), b);
  }
}

}  // namespace

Vision::Vision(const CameraSpec& spec, VisionConfig config)
    : spec_(spec), config_(config), camera_(spec, spec.pan, spec.tilt) {
  if (config_.edge_blur > 0) blur_.emplace(config_.edge_blur);
  // Camera images are tiny (160 x 120): OpenCV's thread pool costs more in hand-offs than it
  // saves, and it would compete with `mbl eval --jobs` for the cores.
  cv::setNumThreads(1);
  Allocate(spec.width, spec.height);
}

void Vision::Allocate(int width, int height) {
  spec_.width = width;
  spec_.height = height;
  raw_.create(height, width, CV_8UC3);
  edges_ = cv::Mat::zeros(height, width, CV_8UC1);
  hsv_.create(height, width, CV_8UC3);
  value_.create(height, width, CV_8UC1);
  low_.create(height, width, CV_8UC1);
  goal_mask_ = cv::Mat::zeros(height, width, CV_8UC1);
  rays_.assign(static_cast<size_t>(width), FloorRay{});
}

void Vision::Process(const CameraFrame& frame) {
  const Image& image = frame.image;
  if (image.width != raw_.cols || image.height != raw_.rows) Allocate(image.width, image.height);
  ray_count_ = 0;
  goal_ = {};
  if (image.rgb.size() != static_cast<size_t>(image.width) * static_cast<size_t>(image.height) * 3 ||
      image.width == 0) {
    return;  // malformed frame: nothing seen
  }
  std::memcpy(raw_.data, image.rgb.data(), image.rgb.size());  // (Allocate made raw_ continuous)
  camera_ = CameraModel(spec_, frame.pan, frame.tilt);
  // The edges run on HSV's value channel, max(R, G, B), which carries the edges of red and grey
  // alike. Converting the whole frame to HSV for the goal cost more than the rest of vision, so
  // the value is computed directly, with the rows holding a pixel that could pass the goal's
  // saturation and value thresholds (a necessary condition, see FindValueAndGoalRows); FindGoal
  // converts only those rows.
  FindValueAndGoalRows();
  FindBoundary();
  FindGoal(frame.time);
}

// Sub-pixel row of the floor/obstacle boundary near Canny's edge pixel `row`: with floor-coverage
// fractions c_k of rows a..b (0 = obstacle colour at a, 1 = floor colour at b), a step at y has
// sum(c_k) = b + 1 - y. Exact for a sharp step, and recovers anti-aliased renderings too.
double Vision::RefineRow(int col, int row) const {
  const int a = std::max(row - 2, 0), b = std::min(row + 2, raw_.rows - 1);
  if (b - a < 2) return row + 0.5;
  const uint8_t* top = raw_.ptr<uint8_t>(a) + 3 * col;
  const uint8_t* bottom = raw_.ptr<uint8_t>(b) + 3 * col;
  int channel = 0, best = -1;
  for (int c = 0; c < 3; ++c) {
    const int step = std::abs(bottom[c] - top[c]);
    if (step > best) best = step, channel = c;
  }
  const double w = top[channel], f = bottom[channel];
  if (std::abs(f - w) < 8) return row + 0.5;
  double sum = 0;
  for (int k = a; k <= b; ++k) {
    const double value = raw_.ptr<uint8_t>(k)[3 * col + channel];
    sum += std::clamp((value - w) / (f - w), 0.0, 1.0);
  }
  return std::clamp(b + 1 - sum, row - 1.0, row + 2.0);
}

void Vision::FindBoundary() {
  const int width = raw_.cols, height = raw_.rows;
  // Only the floor within awareness is searched, from two rows beyond it (the map clips what
  // lies beyond) down; Canny gets two more rows so the first searched row has neighbours.
  const double far_row = std::max(camera_.FloorRow(config_.awareness), camera_.HorizonRow());
  const int first = std::clamp(static_cast<int>(std::floor(far_row)) - 2, 0, height);
  const int top = std::max(first - 2, 0);
  search_top_ = first;
  std::memset(edges_.data, 0, static_cast<size_t>(top) * edges_.step);  // (setTo allocates)
  if (height - first < 3) return;                                       // no floor within awareness in view
  if (blur_) {
    // A real camera's pixel noise would make edges all over the floor: smooth the band first.
    blur_->Apply(value_, top, smooth_);
    canny_.Detect(smooth_, top, config_.canny_low, config_.canny_high, edges_);
  } else {
    canny_.Detect(value_, top, config_.canny_low, config_.canny_high, edges_);  // = cv::Canny on the rows
  }

  const double free_row = std::max(far_row, 0.5);
  for (int col = 0; col < width; ++col) {
    int row = height - 1;
    while (row >= first && edges_.ptr<uint8_t>(row)[col] == 0) --row;
    FloorRay ray;
    std::optional<Vec2> floor;
    if (row >= first) {
      floor = camera_.FloorPoint(col + 0.5, RefineRow(col, row));
      ray.obstacle = true;
    }
    if (!floor) {
      floor = camera_.FloorPoint(col + 0.5, free_row);
      ray.obstacle = false;
    }
    if (!floor) continue;
    ray.end = *floor;
    if (auto bottom = camera_.FloorPoint(col + 0.5, height)) ray.near = Norm(*bottom);
    rays_[ray_count_++] = ray;
  }
}

// A pixel is a candidate when v >= value_min and (v - min) * 255 >= (saturation_min - 1) * v.
// OpenCV's 8-bit saturation is (diff * round(255 * 4096 / v) + 2048) >> 12 <= diff * 255 / v +
// diff / 8192 + 0.5, so every pixel with s >= saturation_min is a candidate: a row without one
// has no goal pixel.
void Vision::FindValueAndGoalRows() {
  const GoalThresholds& t = config_.goal;
  MaxAndMin(raw_.ptr<uint8_t>(), raw_.total(), value_.ptr<uint8_t>(), low_.ptr<uint8_t>());
  goal_rows_.assign(static_cast<size_t>(raw_.rows), 0);
  // (Locals: through uint8_t pointers the compiler must assume the members change, and would
  // not vectorise.)
  // In 16-bit lanes (8 pixels an SSE operation): (v - min) * 255 and (s - 1) * v stay below 2^16.
  const int width = raw_.cols;
  const auto value_min = static_cast<uint16_t>(std::clamp(t.value_min, 0, 256));
  const auto saturation = static_cast<uint16_t>(std::clamp(t.saturation_min - 1, 0, 255));
  for (int row = 0; row < raw_.rows; ++row) {
    const uint8_t* high = value_.ptr<uint8_t>(row);
    const uint8_t* low = low_.ptr<uint8_t>(row);
    uint16_t candidates = 0;
    for (int col = 0; col < width; ++col) {
      const uint16_t hi = high[col], lo = low[col];
      const auto chroma = static_cast<uint16_t>((hi - lo) * 255), need = static_cast<uint16_t>(saturation * hi);
      candidates |= static_cast<uint16_t>((hi >= value_min) & (chroma >= need));
    }
    goal_rows_[static_cast<size_t>(row)] = static_cast<uint8_t>(candidates);
  }
}

void Vision::FindGoal(double time) {
  const GoalThresholds& t = config_.goal;
  // The RGB data is read as BGR on purpose: that mirrors the hue to h' = 120 - h (OpenCV's 0..180
  // units), so red, which wraps around h = 0, becomes one band around 120 and needs one inRange.
  const cv::Scalar low(120 - t.hue_low_max, t.saturation_min, t.value_min);
  const cv::Scalar high(120 + (180 - t.hue_high_min), 255, 255);
  // Runs of candidate rows are converted together: every OpenCV call and Mat header costs
  // about as much as converting a row (the pixels' results do not depend on the grouping).
  for (int row = 0; row < raw_.rows;) {
    if (!goal_rows_[static_cast<size_t>(row)]) {
      std::memset(goal_mask_.ptr<uint8_t>(row), 0, static_cast<size_t>(raw_.cols));
      ++row;
      continue;
    }
    int end = row + 1;
    while (end < raw_.rows && goal_rows_[static_cast<size_t>(end)]) ++end;
    cv::Mat hsv = hsv_.rowRange(row, end), mask = goal_mask_.rowRange(row, end);
    cv::cvtColor(raw_.rowRange(row, end), hsv, cv::COLOR_BGR2HSV);
    cv::inRange(hsv, low, high, mask);
    row = end;
  }
  goal_.time = time;
  const cv::Rect all = cv::boundingRect(goal_mask_);
  if (all.empty() || cv::countNonZero(goal_mask_(all)) < t.min_pixels) return;
  // The goal is the largest red blob: the box around every red pixel would join a noisy
  // camera's scattered red pixels into a goal as wide as the image (false successes).
  const int blobs = cv::connectedComponentsWithStats(goal_mask_(all), blob_labels_, blob_stats_, blob_centres_, 8);
  int best = 0, area = 0;
  for (int i = 1; i < blobs; ++i) {
    if (blob_stats_.at<int>(i, cv::CC_STAT_AREA) > area) best = i, area = blob_stats_.at<int>(i, cv::CC_STAT_AREA);
  }
  goal_.pixels = area;
  if (area < t.min_pixels) return;
  const cv::Rect box(all.x + blob_stats_.at<int>(best, cv::CC_STAT_LEFT),
                     all.y + blob_stats_.at<int>(best, cv::CC_STAT_TOP), blob_stats_.at<int>(best, cv::CC_STAT_WIDTH),
                     blob_stats_.at<int>(best, cv::CC_STAT_HEIGHT));
  const auto bearing_at = [&](double u, double v) {
    const Vec3 d = camera_.Ray(u, v);
    return std::atan2(d.y, d.x);
  };
  const double mid_v = box.y + 0.5 * box.height;
  goal_.visible = true;
  goal_.bearing = bearing_at(box.x + 0.5 * box.width, mid_v);
  goal_.width = std::abs(WrapAngle(bearing_at(box.x, mid_v) - bearing_at(box.x + box.width, mid_v)));
  goal_.side = SideOf(goal_.bearing, config_.ahead_half_width);
  // The base is in view unless the blob touches the image bottom.
  if (box.y + box.height < raw_.rows) {
    if (auto base = camera_.FloorPoint(box.x + 0.5 * box.width, box.y + box.height)) {
      goal_.distance = Norm(*base);
    }
  }
}

}  // namespace mbl
