#include "perception/canny.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <utility>

namespace mbl {
namespace {

// Sobel: dx = S(c + 1) - S(c - 1) with S = up + 2 mid + down; dy = D(c - 1) + 2 D(c) + D(c + 1)
// with D = down - up; columns replicate at the sides. The L1 magnitude is at most 2040: 16 bits
// hold everything, and 16-bit lanes vectorise (as do only loops whose pointers cannot alias, hence
// __restrict; `sum` and `diff` hold width + 2).
void GradientRow(const uint8_t* __restrict up, const uint8_t* __restrict mid, const uint8_t* __restrict down, int width,
                 int32_t low, int16_t* __restrict sum, int16_t* __restrict diff, int16_t* __restrict dx,
                 int16_t* __restrict dy, int16_t* __restrict mag, uint8_t* __restrict over) {
  for (int c = 0; c < width; ++c) {
    sum[c + 1] = static_cast<int16_t>(up[c] + 2 * mid[c] + down[c]);
    diff[c + 1] = static_cast<int16_t>(down[c] - up[c]);
  }
  sum[0] = sum[1];
  sum[width + 1] = sum[width];
  diff[0] = diff[1];
  diff[width + 1] = diff[width];
  for (int c = 0; c < width; ++c) {
    const auto x = static_cast<int16_t>(sum[c + 2] - sum[c]);
    const auto y = static_cast<int16_t>(diff[c] + 2 * diff[c + 1] + diff[c + 2]);
    const auto m = static_cast<int16_t>(std::abs(x) + std::abs(y));
    dx[c] = x;
    dy[c] = y;
    mag[c] = m;
    over[c] = m > low;
  }
}

}  // namespace

void CannyEdges::Detect(const cv::Mat& image, int top, double low_threshold, double high_threshold, cv::Mat& edges) {
  CV_Assert(image.type() == CV_8UC1 && edges.type() == CV_8UC1 && edges.size() == image.size());
  CV_Assert(top >= 0 && top <= image.rows);
  if (low_threshold > high_threshold) std::swap(low_threshold, high_threshold);
  const auto low = static_cast<int32_t>(std::floor(low_threshold));
  const auto high = static_cast<int32_t>(std::floor(high_threshold));
  const int width = image.cols, last_row = image.rows - 1, n = image.rows - top;
  if (n <= 0 || width == 0) return;
  const auto ms = static_cast<size_t>(width) + 2;  // stride of the bordered buffers
  const size_t size = (static_cast<size_t>(n) + 2) * ms;
  dx_.resize(size);
  dy_.resize(size);
  mag_.resize(size);
  std::fill_n(mag_.begin(), ms, int16_t{0});  // the rows above and below the band
  std::fill_n(mag_.end() - static_cast<ptrdiff_t>(ms), ms, int16_t{0});
  map_.assign(size, 1);
  over_.resize(size + 8);  // (read 8 at a time)
  sum_.resize(ms);
  diff_.resize(ms);

  for (int i = 0; i < n; ++i) {
    const int r = top + i;
    const size_t row = (static_cast<size_t>(i) + 1) * ms;
    GradientRow(image.ptr<uint8_t>(std::max(r - 1, top)), image.ptr<uint8_t>(r),
                image.ptr<uint8_t>(std::min(r + 1, last_row)), width, low, sum_.data(), diff_.data(),
                dx_.data() + row + 1, dy_.data() + row + 1, mag_.data() + row + 1, over_.data() + row + 1);
    mag_[row] = mag_[row + ms - 1] = 0;
    over_[row] = over_[row + ms - 1] = 0;
  }

  // Non-maximum suppression along the gradient's direction (one of four, split at 22.5 and 67.5
  // degrees in 15-bit fixed point), with OpenCV's tie-breaking: a local maximum above `low` is a
  // candidate (0), above `high` an edge (2). Most pixels are below `low`: skipped 8 at a time.
  constexpr int kShift = 15;
  constexpr int32_t kTan22 = 13573;  // round(tan(22.5 deg) * 2^15)
  const auto step = static_cast<ptrdiff_t>(ms);
  stack_.clear();
  const size_t first = ms, end = size - ms;  // the band's rows, borders included (never over)
  for (size_t block = first; block < end; block += 8) {
    uint64_t any;
    std::memcpy(&any, over_.data() + block, sizeof any);
    if (any == 0) continue;
    for (size_t j = block; j < std::min(block + 8, end); ++j) {
      if (!over_[j]) continue;
      const int32_t m = mag_[j];
      const int32_t xs = dx_[j], ys = dy_[j];
      const int32_t x = std::abs(xs), y = std::abs(ys) << kShift;
      const int32_t tan22x = x * kTan22;
      const int16_t* g = mag_.data() + j;
      bool peak;
      if (y < tan22x) {
        peak = m > g[-1] && m >= g[1];
      } else if (y > tan22x + (x << (kShift + 1))) {
        peak = m > g[-step] && m >= g[step];
      } else {
        const ptrdiff_t s = (xs ^ ys) < 0 ? -1 : 1;
        peak = m > g[-step - s] && m > g[step + s];
      }
      if (!peak) continue;
      if (m > high) {
        map_[j] = 2;
        stack_.push_back(static_cast<int32_t>(j));
      } else {
        map_[j] = 0;
      }
    }
  }

  // Hysteresis: candidates 8-connected to an edge become edges (the border is never a candidate).
  const ptrdiff_t neighbours[8] = {-1, 1, -step - 1, -step, -step + 1, step - 1, step, step + 1};
  while (!stack_.empty()) {
    const ptrdiff_t j = stack_.back();
    stack_.pop_back();
    for (const ptrdiff_t o : neighbours) {
      uint8_t& v = map_[static_cast<size_t>(j + o)];
      if (v == 0) {
        v = 2;
        stack_.push_back(static_cast<int32_t>(j + o));
      }
    }
  }

  for (int i = 0; i < n; ++i) {
    const uint8_t* map = map_.data() + (static_cast<size_t>(i) + 1) * ms + 1;
    uint8_t* out = edges.ptr<uint8_t>(top + i);
    for (int c = 0; c < width; ++c) out[c] = map[c] == 2 ? 255 : 0;
  }
}

}  // namespace mbl
