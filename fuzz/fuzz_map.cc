// libFuzzer target for world memory files (`--map-in`: a map_server YAML and its PGM): the input
// is the YAML, a NUL, then the image's bytes. Any input is a memory whose grid matches its size
// and whose cells are unknown, free or occupied, or an InputError; nothing else.
#include <cstdint>
#include <cstdlib>
#include <string>

#include "core/error.h"
#include "plan/map_file.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string input(reinterpret_cast<const char*>(data), size);
  const size_t nul = input.find('\0');
  const std::string yaml = input.substr(0, nul);
  const std::string image = nul == std::string::npos ? std::string() : input.substr(nul + 1);
  try {
    const mbl::WorldMemory m = mbl::ParseWorldMemory(yaml, "fuzz/map.yaml", [&](const std::string&) { return image; });
    const mbl::OccupancyGrid& g = m.grid;
    if (g.cells.size() != static_cast<size_t>(g.width) * g.height) std::abort();
    for (int8_t c : g.cells)
      if (c != mbl::OccupancyGrid::kUnknown && c != mbl::OccupancyGrid::kFree && c != mbl::OccupancyGrid::kOccupied)
        std::abort();
    (void)g.At({1, 1});
  } catch (const mbl::InputError&) {}
  return 0;
}
