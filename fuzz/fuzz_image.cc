// libFuzzer target for the recorded images the console's replay decodes: any input is a ROS 2
// Image, a CompressedImage whose JPEG decodes, or refused (nullopt / std::runtime_error).
#include <cstdint>
#include <stdexcept>
#include <string_view>

#include "core/jpeg.h"
#include "record/ros2_image.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  size_t n = 0;
  if (const auto image = mbl::record::Ros2ImageFromCdr(bytes)) n += image->pixels.size();
  const auto compressed = mbl::record::Ros2CompressedImageFromCdr(bytes);
  for (const std::string_view jpeg : {bytes, compressed ? compressed->data : std::string_view()}) {
    try {
      n += mbl::DecodeJpeg(jpeg, 1 << 20).pixels.size();
    } catch (const std::runtime_error&) {}
  }
  (void)n;
  return 0;
}
