// libFuzzer target for the micromouse parser: any input parses into a sane world or throws InputError.
#include <cstdint>
#include <string_view>

#include "core/error.h"
#include "sim/scene_loader.h"
#include "world_check.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  if (!mbl::fuzz::AsRead(text)) return 0;
  try {
    mbl::WorldModel w = mbl::ParseMicromouse(text, "fuzz.txt", 0.36);
    mbl::fuzz::CheckWorld(w);
    mbl::fuzz::CheckSimulates(std::move(w));
  } catch (const mbl::InputError&) {}
  return 0;
}
