#pragma once
// PNG encoding through libpng. OpenCV's imgcodecs did this before, but it links ~120 shared
// libraries (GDAL, HDF5, Poppler, ...) whose loading took 0.13 s of every mbl start.
#include <cstddef>
#include <cstdint>
#include <string>

namespace mbl {

/// 8-bit pixels, rows top to bottom, `stride` bytes apart; 1 channel (grey), 3 (R, G, B) or 4 (R, G, B, alpha).
struct PngPixels {
  const uint8_t* data = nullptr;
  int width = 0;
  int height = 0;
  int channels = 3;
  size_t stride = 0;  ///< bytes per row; 0 = width * channels
};

/// The PNG file's bytes; `compression` is zlib's level 0..9. Throws std::invalid_argument for
/// bad dimensions or channels and std::runtime_error when libpng fails.
std::string EncodePng(const PngPixels& pixels, int compression = 6);
/// The same into `out` (replaced), whose capacity is reused: for encoders in a loop.
void EncodePng(const PngPixels& pixels, int compression, std::string& out);

/// Encodes and writes `path` atomically; throws InputError naming the path when it cannot.
void WritePngFile(const std::string& path, const PngPixels& pixels);

}  // namespace mbl
