#pragma once
// Helpers for the loader tests: shared files, wall lengths, error text.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

#include "core/error.h"
#include "sim/scene_loader.h"

namespace mbl::test {

inline std::string EyeSim(const std::string& name) { return std::string(MBL_THIRD_PARTY_DIR) + "/eyesim/" + name; }
inline std::string Micromouse(const std::string& name) {
  return std::string(MBL_THIRD_PARTY_DIR) + "/micromouse/" + name;
}

inline std::string Slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream out;
  out << in.rdbuf();
  return out.str();
}

inline std::vector<std::string> LinesOf(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

inline double WallLength(const WorldModel& w) {
  double total = 0;
  for (const Wall& wall : w.walls) total += Norm(wall.b - wall.a);
  return total;
}

/// The what() of the InputError `f` throws, or "no error".
template <class F>
std::string ErrorOf(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

inline FileReader NoFiles() {
  return [](const std::string&) -> std::optional<std::string> { return std::nullopt; };
}

}  // namespace mbl::test
