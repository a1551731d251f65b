#include "core/png.h"

#include <png.h>

#include <gtest/gtest.h>

#include <stdexcept>
#include <vector>

namespace mbl {
namespace {

// Decodes with libpng's simplified reader into `format`'s layout.
std::vector<uint8_t> Decode(const std::string& file, png_uint_32 format, int* width, int* height) {
  png_image image{};
  image.version = PNG_IMAGE_VERSION;
  EXPECT_TRUE(png_image_begin_read_from_memory(&image, file.data(), file.size()));
  image.format = format;
  std::vector<uint8_t> pixels(PNG_IMAGE_SIZE(image));
  EXPECT_TRUE(png_image_finish_read(&image, nullptr, pixels.data(), 0, nullptr));
  *width = static_cast<int>(image.width);
  *height = static_cast<int>(image.height);
  return pixels;
}

TEST(Png, RgbRoundTripsWithAStride) {
  // 3 x 2 RGB pixels in rows of 12 bytes (3 bytes of padding each).
  const std::vector<uint8_t> rows = {255, 0,  0,  0,  255, 0,  0,  0,  255, 9, 9, 9,
                                     10,  20, 30, 40, 50,  60, 70, 80, 90,  9, 9, 9};
  const std::string file = EncodePng({rows.data(), 3, 2, 3, 12});
  ASSERT_GE(file.size(), 8u);
  EXPECT_EQ(file.substr(1, 3), "PNG");
  int w = 0, h = 0;
  const std::vector<uint8_t> back = Decode(file, PNG_FORMAT_RGB, &w, &h);
  EXPECT_EQ(w, 3);
  EXPECT_EQ(h, 2);
  EXPECT_EQ(back, std::vector<uint8_t>({255, 0, 0, 0, 255, 0, 0, 0, 255, 10, 20, 30, 40, 50, 60, 70, 80, 90}));
}

TEST(Png, RgbaKeepsItsAlpha) {
  const std::vector<uint8_t> rgba = {1, 2, 3, 255, 4, 5, 6, 0};  // opaque, then transparent
  int w = 0, h = 0;
  EXPECT_EQ(Decode(EncodePng({rgba.data(), 2, 1, 4, 0}), PNG_FORMAT_RGBA, &w, &h), rgba);
  EXPECT_EQ(w, 2);
}

TEST(Png, GreyRoundTripsAtEveryCompressionLevel) {
  std::vector<uint8_t> grey(40 * 30);
  for (size_t i = 0; i < grey.size(); ++i) grey[i] = static_cast<uint8_t>(i * 7);
  for (int level = 0; level <= 9; ++level) {
    int w = 0, h = 0;
    EXPECT_EQ(Decode(EncodePng({grey.data(), 40, 30, 1, 0}, level), PNG_FORMAT_GRAY, &w, &h), grey) << level;
  }
}

TEST(Png, EncodingIntoABufferReplacesItsContents) {
  const uint8_t rgb[3] = {1, 2, 3};
  std::string out = "old bytes";
  EncodePng({rgb, 1, 1, 3, 0}, 6, out);
  EXPECT_EQ(out, EncodePng({rgb, 1, 1, 3, 0}));
}

TEST(Png, BadImagesAreRefused) {
  const uint8_t pixel[3] = {};
  EXPECT_THROW(EncodePng({pixel, 0, 1, 3, 0}), std::invalid_argument);
  EXPECT_THROW(EncodePng({pixel, 1, 1, 2, 0}), std::invalid_argument);
  EXPECT_THROW(EncodePng({pixel, 2, 1, 3, 3}), std::invalid_argument);  // stride < row
  EXPECT_THROW(EncodePng({nullptr, 1, 1, 3, 0}), std::invalid_argument);
  EXPECT_THROW(EncodePng({pixel, 1, 1, 3, 0}, 10), std::invalid_argument);
}

}  // namespace
}  // namespace mbl
