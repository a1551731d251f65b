#include "core/jpeg.h"

#include <turbojpeg.h>

#include <memory>
#include <stdexcept>

namespace mbl {
namespace {

struct Handle {
  explicit Handle(tjhandle handle) : h(handle) {
    if (!h) throw std::runtime_error(std::string("JPEG: ") + tjGetErrorStr2(nullptr));
  }
  ~Handle() { tjDestroy(h); }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  tjhandle h;
};

// One compressor per thread: a TurboJPEG handle is not thread-safe, and creating one per image
// costs as much as encoding a small image.
tjhandle Compressor() {
  thread_local Handle handle(tjInitCompress());
  return handle.h;
}

}  // namespace

void EncodeJpeg(const JpegPixels& p, int quality, std::string& out) {
  const size_t row = static_cast<size_t>(p.width) * static_cast<size_t>(p.channels);
  if (!p.data || p.width < 1 || p.height < 1 || p.width > 65535 || p.height > 65535 ||
      (p.channels != 1 && p.channels != 3) || (p.stride != 0 && p.stride < row)) {
    throw std::invalid_argument("JPEG: need 1..65535 x 1..65535 pixels of 1 or 3 channels");
  }
  if (quality < 1 || quality > 100) throw std::invalid_argument("JPEG: quality must be 1..100");
  tjhandle h = Compressor();
  const int samp = p.channels == 1 ? TJSAMP_GRAY : TJSAMP_420;
  out.resize(tjBufSize(p.width, p.height, samp));
  auto* buffer = reinterpret_cast<unsigned char*>(out.data());
  unsigned long size = out.size();
  // TJFLAG_NOREALLOC: write into `out`, sized by tjBufSize for the worst case.
  if (tjCompress2(h, p.data, p.width, static_cast<int>(p.stride ? p.stride : row), p.height,
                  p.channels == 1 ? TJPF_GRAY : TJPF_RGB, &buffer, &size, samp, quality,
                  TJFLAG_ACCURATEDCT | TJFLAG_NOREALLOC) != 0) {
    throw std::runtime_error(std::string("JPEG: ") + tjGetErrorStr2(h));
  }
  out.resize(size);
}

JpegImage DecodeJpeg(std::string_view bytes, size_t max_pixels) {
  Handle h(tjInitDecompress());
  const auto* data = reinterpret_cast<const unsigned char*>(bytes.data());
  int width = 0, height = 0, samp = 0, colourspace = 0;
  if (bytes.empty() || tjDecompressHeader3(h.h, data, bytes.size(), &width, &height, &samp, &colourspace) != 0) {
    throw std::runtime_error(std::string("JPEG: ") + (bytes.empty() ? "no bytes" : tjGetErrorStr2(h.h)));
  }
  if (width < 1 || height < 1 || static_cast<size_t>(width) * static_cast<size_t>(height) > max_pixels) {
    throw std::runtime_error("JPEG: " + std::to_string(width) + " x " + std::to_string(height) +
                             " pixels is more than this reader takes");
  }
  JpegImage image;
  image.width = width;
  image.height = height;
  image.channels = samp == TJSAMP_GRAY ? 1 : 3;
  image.pixels.resize(static_cast<size_t>(width) * static_cast<size_t>(height) * static_cast<size_t>(image.channels));
  if (tjDecompress2(h.h, data, bytes.size(), reinterpret_cast<unsigned char*>(image.pixels.data()), width, 0, height,
                    image.channels == 1 ? TJPF_GRAY : TJPF_RGB, TJFLAG_ACCURATEDCT) != 0) {
    throw std::runtime_error(std::string("JPEG: ") + tjGetErrorStr2(h.h));
  }
  return image;
}

}  // namespace mbl
