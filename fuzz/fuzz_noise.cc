// libFuzzer target for noise files (robots' NAME.noise.yaml, a scene's `noise FILE`): any input
// is a noise model within the figures' ranges or an InputError; nothing else.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "core/error.h"
#include "sim/noise.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    const mbl::NoiseModel m =
        mbl::ParseNoiseFile(std::string(reinterpret_cast<const char*>(data), size), "fuzz.noise.yaml");
    // Every figure taken is finite and in its range (the parser's bounds), so a run can use it.
    if (!(m.psd.dropout >= 0 && m.psd.dropout <= 1 && std::isfinite(m.wheels.diameter_error) &&
          std::abs(m.wheels.base_error) <= 0.5 && m.camera.vignetting <= 0.9 && m.camera.exposure_time <= 0.1)) {
      std::abort();
    }
  } catch (const mbl::InputError&) {}
  return 0;
}
