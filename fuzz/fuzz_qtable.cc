// libFuzzer target for the qtable.q and demonstration file parsers: any input parses into a
// consistent table / step list or throws InputError; it never crashes.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "core/error.h"
#include "learn/demo.h"
#include "learn/qtable.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const mbl::learn::QTable t = mbl::learn::ParseQTable(text, "fuzz.q");
    if (t.States() != t.Def().states.rings * t.Def().states.sectors) std::abort();
    for (int s = 0; s < t.States(); ++s) {
      if (t.Best(s) < 0 || t.Best(s) >= t.Actions() || !std::isfinite(t.Value(s))) std::abort();
    }
    // Round trip: what we write we read back the same.
    if (mbl::learn::FormatQTable(mbl::learn::ParseQTable(mbl::learn::FormatQTable(t), "again.q")) !=
        mbl::learn::FormatQTable(t))
      std::abort();
  } catch (const mbl::InputError&) {}
  try {
    for (const auto& step : mbl::learn::ParseDemos(text, "fuzz.demo")) {
      if (!std::isfinite(step.time) || step.time < 0) std::abort();
    }
  } catch (const mbl::InputError&) {}
  return 0;
}
