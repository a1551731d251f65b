// The recorder's camera JPEGs: what comes back is close to what went in, encoding is
// deterministic, and bytes that are not a JPEG are an error, never a crash.
#include "core/jpeg.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <random>
#include <stdexcept>
#include <vector>

namespace mbl {
namespace {

// A camera-like image: a wall above a floor, a red box, and sensor noise.
std::vector<uint8_t> CameraLike(int w, int h, int channels, size_t stride) {
  std::vector<uint8_t> px(stride * static_cast<size_t>(h), 0xAB);
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0, 4);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const bool box = x > w / 2 && x < w / 2 + 20 && y > h / 3 && y < h / 2;
      const double base[3] = {box         ? 200.0
                              : y < h / 2 ? 170.0
                                          : 90.0,
                              box         ? 30.0
                              : y < h / 2 ? 170.0
                                          : 80.0,
                              box         ? 30.0
                              : y < h / 2 ? 160.0
                                          : 70.0};
      for (int c = 0; c < channels; ++c) {
        const double v = base[c] + noise(rng);
        px[static_cast<size_t>(y) * stride + static_cast<size_t>(x * channels + c)] =
            static_cast<uint8_t>(v < 0     ? 0
                                 : v > 255 ? 255
                                           : v);
      }
    }
  }
  return px;
}

double MeanAbsError(const std::vector<uint8_t>& in, size_t stride, const JpegImage& out) {
  const size_t row = static_cast<size_t>(out.width * out.channels);
  double sum = 0;
  for (int y = 0; y < out.height; ++y) {
    for (size_t i = 0; i < row; ++i) {
      sum +=
          std::abs(int{in[static_cast<size_t>(y) * stride + i]} - int{static_cast<uint8_t>(out.pixels[y * row + i])});
    }
  }
  return sum / static_cast<double>(row * static_cast<size_t>(out.height));
}

TEST(Jpeg, ACameraImageComesBackCloseAndSmall) {
  const int w = 160, h = 120;
  const size_t stride = w * 3 + 5;  // rows with padding, as a cv::Mat ROI has
  const std::vector<uint8_t> in = CameraLike(w, h, 3, stride);
  std::string jpeg;
  EncodeJpeg({in.data(), w, h, 3, stride}, 90, jpeg);
  ASSERT_GE(jpeg.size(), 4u);
  EXPECT_EQ(jpeg.substr(0, 3), "\xFF\xD8\xFF");                // SOI and the next marker
  EXPECT_LT(jpeg.size(), static_cast<size_t>(w * h * 3) / 4);  // noisy pixels do not stay raw size
  const JpegImage out = DecodeJpeg(jpeg);
  EXPECT_EQ(out.width, w);
  EXPECT_EQ(out.height, h);
  EXPECT_EQ(out.channels, 3);
  EXPECT_LT(MeanAbsError(in, stride, out), 6.0);  // about the sensor noise, not the scene's contrast
}

TEST(Jpeg, GreyStaysGrey) {
  const std::vector<uint8_t> in = CameraLike(40, 30, 1, 40);
  std::string jpeg;
  EncodeJpeg({in.data(), 40, 30, 1, 0}, 95, jpeg);
  const JpegImage out = DecodeJpeg(jpeg);
  EXPECT_EQ(out.channels, 1);
  EXPECT_LT(MeanAbsError(in, 40, out), 5.0);
}

TEST(Jpeg, EncodingIsDeterministicAndReusesTheBuffer) {
  const std::vector<uint8_t> in = CameraLike(64, 48, 3, 64 * 3);
  std::string a = "old bytes", b;
  EncodeJpeg({in.data(), 64, 48, 3, 0}, 90, a);
  EncodeJpeg({in.data(), 64, 48, 3, 0}, 90, b);
  EXPECT_EQ(a, b);
  EXPECT_EQ(a.substr(0, 2), "\xFF\xD8");
}

TEST(Jpeg, BadArgumentsAreRefused) {
  const uint8_t px[12] = {};
  std::string out;
  EXPECT_THROW(EncodeJpeg({nullptr, 2, 2, 3, 0}, 90, out), std::invalid_argument);
  EXPECT_THROW(EncodeJpeg({px, 0, 2, 3, 0}, 90, out), std::invalid_argument);
  EXPECT_THROW(EncodeJpeg({px, 2, 2, 4, 0}, 90, out), std::invalid_argument);
  EXPECT_THROW(EncodeJpeg({px, 2, 2, 3, 5}, 90, out), std::invalid_argument);  // stride < a row
  EXPECT_THROW(EncodeJpeg({px, 2, 2, 3, 0}, 0, out), std::invalid_argument);
  EXPECT_THROW(EncodeJpeg({px, 2, 2, 3, 0}, 101, out), std::invalid_argument);
}

TEST(Jpeg, WhatIsNotAJpegIsAnErrorNotACrash) {
  EXPECT_THROW(DecodeJpeg(""), std::runtime_error);
  EXPECT_THROW(DecodeJpeg("not a jpeg at all"), std::runtime_error);
  const std::vector<uint8_t> in = CameraLike(32, 16, 3, 96);
  std::string jpeg;
  EncodeJpeg({in.data(), 32, 16, 3, 0}, 90, jpeg);
  EXPECT_THROW(DecodeJpeg(jpeg, 32 * 16 - 1), std::runtime_error);  // more pixels than allowed
  // Every truncation and a flipped byte at every position: decoded or refused, never read past.
  for (size_t n = 0; n < jpeg.size(); ++n) {
    try {
      const JpegImage out = DecodeJpeg(std::string_view(jpeg).substr(0, n));
      EXPECT_EQ(out.pixels.size(), static_cast<size_t>(out.width * out.height * out.channels));
    } catch (const std::runtime_error&) {}
    std::string flipped = jpeg;
    flipped[n] = static_cast<char>(flipped[n] ^ 0x5A);
    try {
      const JpegImage out = DecodeJpeg(flipped);
      EXPECT_EQ(out.pixels.size(), static_cast<size_t>(out.width * out.height * out.channels));
    } catch (const std::runtime_error&) {}
  }
}

}  // namespace
}  // namespace mbl
