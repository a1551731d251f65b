#pragma once
// JPEG encoding and decoding through libjpeg-turbo's TurboJPEG API: recordings keep the camera
// image as JPEG because a noisy sensor's pixels hardly compress losslessly (raw, zstd leaves
// them at about 70 % of their size and spends most of the recorder's time trying).
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

namespace mbl {

/// 8-bit pixels, rows top to bottom, `stride` bytes apart; 1 channel (grey) or 3 (R, G, B).
struct JpegPixels {
  const uint8_t* data = nullptr;
  int width = 0;
  int height = 0;
  int channels = 3;
  size_t stride = 0;  ///< bytes per row; 0 = width * channels
};

/// The JFIF bytes into `out` (replaced; its capacity is reused), `quality` 1..100, colour
/// subsampled 4:2:0, the accurate DCT. Throws std::invalid_argument for bad dimensions,
/// channels or quality and std::runtime_error when the library fails.
void EncodeJpeg(const JpegPixels& pixels, int quality, std::string& out);

struct JpegImage {
  int width = 0, height = 0, channels = 0;
  std::string pixels;  ///< height rows of width * channels bytes
};

/// Decodes JFIF bytes to 3-channel RGB (or 1-channel grey when the JPEG is grey). Throws
/// std::runtime_error naming the library's complaint for bytes that are not a JPEG, and for
/// images larger than `max_pixels`.
JpegImage DecodeJpeg(std::string_view bytes, size_t max_pixels = size_t{1} << 24);

}  // namespace mbl
