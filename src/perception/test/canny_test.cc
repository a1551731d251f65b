#include "perception/canny.h"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>
#include <random>

#include "perception/test/synthetic_camera.h"
#include "perception/vision.h"

namespace mbl {
namespace {

// Compares CannyEdges with cv::Canny on the band [top, rows) of `image`, pixel for pixel; returns
// how many edge pixels there were.
int ExpectSameAsOpenCv(const cv::Mat& image, int top, double low, double high) {
  cv::Mat expected = cv::Mat::zeros(image.size(), CV_8UC1);
  cv::Mat band = expected.rowRange(top, image.rows);
  cv::Canny(image.rowRange(top, image.rows), band, low, high);
  cv::Mat got = cv::Mat::zeros(image.size(), CV_8UC1);
  CannyEdges canny;
  canny.Detect(image, top, low, high, got);
  cv::Mat differ;
  cv::compare(expected, got, differ, cv::CMP_NE);
  EXPECT_EQ(cv::countNonZero(differ), 0) << image.cols << " x " << image.rows << " from row " << top << ", thresholds "
                                         << low << " " << high;
  return cv::countNonZero(expected);
}

TEST(CannyEdges, SameEdgesAsOpenCvOnNoiseAndBlobs) {
  std::mt19937 rng(7);
  int with_edges = 0;
  for (int k = 0; k < 300; ++k) {
    const int cols = std::uniform_int_distribution<int>(3, 170)(rng);
    const int rows = std::uniform_int_distribution<int>(3, 125)(rng);
    cv::Mat image(rows, cols, CV_8UC1);
    cv::randu(image, 0, 256);
    if (k % 2 == 1) {  // blobs with soft, curved edges
      cv::GaussianBlur(image, image, {0, 0}, 1.0 + k % 3);
      cv::normalize(image, image, 0, 255, cv::NORM_MINMAX);
    }
    if (k % 3 == 2) cv::threshold(image, image, 128, 200, cv::THRESH_BINARY);  // hard steps
    const int top = std::uniform_int_distribution<int>(0, rows - 3)(rng);
    const double low = std::uniform_real_distribution<double>(1, 80)(rng);
    const double high = std::uniform_real_distribution<double>(1, 160)(rng);  // sometimes below low
    with_edges += ExpectSameAsOpenCv(image, top, low, high) > 0;
  }
  EXPECT_GT(with_edges, 250);  // (the comparisons are not of empty images)
}

TEST(CannyEdges, SameEdgesAsOpenCvOnCameraFrames) {
  const CameraSpec spec = *test::TestRobot().camera;
  const test::SynthScene scene{{{{1.2, -4}, {1.2, 4}}, {{0.4, 0.3}, {2.0, 0.9}}, {{0.5, -0.2}, {0.9, -1.5}}}, {}};
  for (double pan : {-0.6, 0.0, 0.45}) {
    const CameraFrame frame = test::Render(scene, spec, pan, spec.tilt);
    cv::Mat rgb(frame.image.height, frame.image.width, CV_8UC3, const_cast<uint8_t*>(frame.image.rgb.data()));
    std::vector<cv::Mat> planes;
    cv::split(rgb, planes);
    cv::Mat value;
    cv::max(planes[0], planes[1], value);
    cv::max(value, planes[2], value);
    const VisionConfig config;
    EXPECT_GT(ExpectSameAsOpenCv(value, 0, config.canny_low, config.canny_high), 100) << "pan " << pan;
    for (int top : {value.rows / 2 - 3, value.rows - 10})
      ExpectSameAsOpenCv(value, top, config.canny_low, config.canny_high);
  }
}

TEST(CannyEdges, OnlyTheBandIsWritten) {
  cv::Mat image(20, 30, CV_8UC1, cv::Scalar(50));
  image.colRange(15, 30).setTo(200);  // a vertical step through every row
  cv::Mat edges(image.size(), CV_8UC1, cv::Scalar(7));
  CannyEdges().Detect(image, 12, 30, 60, edges);
  EXPECT_EQ(cv::countNonZero(edges.rowRange(0, 12) != 7), 0);
  EXPECT_EQ(cv::countNonZero(edges.rowRange(12, 20) == 255),
            8 * 1);  // one pixel wide, each row
}

}  // namespace
}  // namespace mbl
