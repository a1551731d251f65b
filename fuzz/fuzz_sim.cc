// libFuzzer target for the .sim parser, with a small in-memory file tree (no disk): any input
// parses into a sane world or throws InputError.
#include <cstdint>
#include <map>
#include <string>
#include <string_view>

#include "core/error.h"
#include "sim/scene_loader.h"
#include "world_check.h"

namespace {

const std::map<std::string, std::string>& Files() {
  static const std::map<std::string, std::string> files = {
      {"w/m.maz", " ___\n|S  |\n|_|_|\n360\n"},
      {"w/r.wld", "width 2000\npush 100 100 90\n0 0 1000 0 10 100 255 0 0\npop\nposition 500 500 0\n"},
      {"w/mm.txt", "o---o---o\n| S   G |\no---o---o\n"},
      {"w/x.robi", "name X\ndiameter 100\npsd P 1 2 3 4\ncamera 1 2 3 SERVO1(-10,10) 0 80 60\n"},
      {"root/m.maz", "|u|\n"},
  };
  return files;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  mbl::SceneOptions options;
  options.sim_root = "root";
  const mbl::FileReader read = [](const std::string& path) -> std::optional<std::string> {
    auto it = Files().find(path);
    if (it == Files().end()) return std::nullopt;
    return it->second;
  };
  if (!mbl::fuzz::AsRead(text)) return 0;
  try {
    mbl::WorldModel w = mbl::ParseSim(text, "w/fuzz.sim", options, read);
    mbl::fuzz::CheckWorld(w);
    mbl::fuzz::CheckRobot(w.robot);
    mbl::fuzz::CheckSimulates(std::move(w));
  } catch (const mbl::InputError&) {}
  return 0;
}
