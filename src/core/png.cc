#include "core/png.h"

#include <png.h>

#include <csetjmp>
#include <stdexcept>

#include "core/file.h"

namespace mbl {
namespace {

void Append(png_structp png, png_bytep data, png_size_t length) {
  static_cast<std::string*>(png_get_io_ptr(png))->append(reinterpret_cast<const char*>(data), length);
}
void Flush(png_structp) {}

// libpng reports errors by longjmp; this frame holds no C++ object with a destructor, so the
// jump skips nothing. Returns false when libpng failed.
bool Encode(const PngPixels& p, int compression, std::string* out) {
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  if (!png) return false;
  png_infop info = png_create_info_struct(png);
  if (!info || setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    return false;
  }
  png_set_write_fn(png, out, Append, Flush);
  png_set_compression_level(png, compression);
  png_set_IHDR(png, info, static_cast<png_uint_32>(p.width), static_cast<png_uint_32>(p.height), 8,
               p.channels == 4   ? PNG_COLOR_TYPE_RGBA
               : p.channels == 3 ? PNG_COLOR_TYPE_RGB
                                 : PNG_COLOR_TYPE_GRAY,
               PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  const size_t stride = p.stride ? p.stride : static_cast<size_t>(p.width) * static_cast<size_t>(p.channels);
  for (int row = 0; row < p.height; ++row) {
    // (libpng takes a non-const row pointer but only reads it.)
    png_write_row(png, const_cast<png_bytep>(p.data + static_cast<size_t>(row) * stride));
  }
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return true;
}

}  // namespace

std::string EncodePng(const PngPixels& pixels, int compression) {
  std::string out;
  EncodePng(pixels, compression, out);
  return out;
}

void EncodePng(const PngPixels& pixels, int compression, std::string& out) {
  if (!pixels.data || pixels.width < 1 || pixels.height < 1 || pixels.width > 65535 || pixels.height > 65535 ||
      (pixels.channels != 1 && pixels.channels != 3 && pixels.channels != 4) ||
      (pixels.stride != 0 &&
       pixels.stride < static_cast<size_t>(pixels.width) * static_cast<size_t>(pixels.channels))) {
    throw std::invalid_argument("PNG: need 1..65535 x 1..65535 pixels of 1, 3 or 4 channels");
  }
  if (compression < 0 || compression > 9) throw std::invalid_argument("PNG: compression must be 0..9");
  out.clear();
  if (!Encode(pixels, compression, &out)) throw std::runtime_error("PNG: libpng failed to encode the image");
}

void WritePngFile(const std::string& path, const PngPixels& pixels) {
  WriteFileAtomically(path, EncodePng(pixels), "PNG file");
}

}  // namespace mbl
