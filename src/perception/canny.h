#pragma once
// Canny edges of a band of rows of an 8-bit image: the same pixels as
// cv::Canny(image.rowRange(top, rows), edges, low, high) (3 x 3 Sobel, L1 gradient, which is what
// vision uses), made for the camera's small frames. On a 160 x 60 band cv::Canny's own set-up and
// bookkeeping cost more than its pixels (15 % of a navigation run's instructions); this takes
// 2.3 times fewer. canny_test checks it against cv::Canny pixel for pixel.
#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

namespace mbl {

class CannyEdges {
 public:
  /// Writes rows [top, image.rows) of `edges` (CV_8UC1, image's size): 255 on an edge, else 0. As
  /// in cv::Canny, the band stands alone: its first and last rows and its sides replicate (no pixel
  /// above `top` is read). Thresholds are in L1 gradient units and, like OpenCV's, floored and
  /// swapped if low > high.
  void Detect(const cv::Mat& image, int top, double low, double high, cv::Mat& edges);

 private:
  // Per band row (stride cols + 2, a zero border all round for the magnitudes, a "no edge" border
  // for the map): gradients, L1 magnitudes, and the map 0 = candidate, 1 = no edge, 2 = edge.
  std::vector<int16_t> dx_, dy_, mag_;
  std::vector<uint8_t> map_;
  std::vector<uint8_t> over_;        // 1 where the magnitude is above `low` (0 on the border)
  std::vector<int16_t> sum_, diff_;  // one row's vertical Sobel halves, a column of padding each side
  std::vector<int32_t> stack_;       // map indices of edges whose neighbours are still to visit
};

}  // namespace mbl
