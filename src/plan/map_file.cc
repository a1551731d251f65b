#include "plan/map_file.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>

#include "core/error.h"
#include "core/file.h"
#include "core/rule.h"
#include "core/yaml_input.h"

namespace mbl {
namespace {

// A binary PGM's pixels (P5, 8 bits): the header's tokens, comments skipped.
std::vector<uint8_t> ReadPgm(const std::string& text, const std::string& path, int& width, int& height) {
  size_t at = 0;
  const auto token = [&]() {
    while (at < text.size()) {
      if (text[at] == '#') {
        while (at < text.size() && text[at] != '\n') ++at;
      } else if (std::isspace(static_cast<unsigned char>(text[at]))) {
        ++at;
      } else {
        break;
      }
    }
    const size_t start = at;
    while (at < text.size() && !std::isspace(static_cast<unsigned char>(text[at])) && text[at] != '#') ++at;
    return text.substr(start, at - start);
  };
  const auto number = [&](const char* what, int max) {
    const std::string t = token();
    char* end = nullptr;
    const long v = std::strtol(t.c_str(), &end, 10);
    if (t.empty() || *end != '\0' || v < 1 || v > max)
      throw InputError({path, 0, 0}, std::string("expected the PGM's ") + what + " (1.." + std::to_string(max) +
                                         "), got '" + t + "'");
    return static_cast<int>(v);
  };
  if (token() != "P5") throw InputError({path, 0, 0}, "expected a binary PGM image (P5)");
  width = number("width", kMaxMapCells);
  height = number("height", kMaxMapCells);
  if (number("maximum value", 255) != 255) throw InputError({path, 0, 0}, "expected 8-bit pixels (maximum 255)");
  ++at;  // the one whitespace character before the pixels
  const size_t n = static_cast<size_t>(width) * height;
  if (text.size() < at + n) {
    throw InputError({path, 0, 0}, "the image has " + std::to_string(text.size() - std::min(at, text.size())) +
                                       " bytes of pixels, expected " + std::to_string(n));
  }
  return {text.begin() + static_cast<std::ptrdiff_t>(at), text.begin() + static_cast<std::ptrdiff_t>(at + n)};
}

}  // namespace

WorldMemory LoadWorldMemory(const std::string& path) {
  return ParseWorldMemory(ReadInputFile(path, "map"), path,
                          [](const std::string& image) { return ReadInputBytes(image, "map image"); });
}

WorldMemory ParseWorldMemory(const std::string& text, const std::string& path,
                             const std::function<std::string(const std::string&)>& read_image) {
  const auto error = [&](const YAML::Mark& m, const std::string& message) { return YamlError(path, m, message); };
  const YAML::Node root = LoadYaml(text, path);
  if (!root.IsMap()) throw error(root.Mark(), "expected a map_server YAML map (image, resolution, origin, ...)");
  const auto get = [&](const char* key) {
    const YAML::Node node = root[key];
    if (!node) throw error(root.Mark(), std::string("expected '") + key + ":'");
    return node;
  };
  const auto real = [&](const YAML::Node& node, const char* what) {
    try {
      const double v = node.as<double>();
      if (std::isfinite(v)) return v;
    } catch (const YAML::Exception&) {}
    throw error(node.Mark(), std::string("expected ") + what + " (a number)");
  };
  const auto point = [&](const YAML::Node& node, size_t n, const char* what) {
    if (!node.IsSequence() || node.size() != n)
      throw error(node.Mark(), std::string("expected ") + what + ": [" + (n == 2 ? "x, y" : "x, y, theta") + "]");
    std::vector<double> v;
    for (const YAML::Node& item : node) v.push_back(real(item, what));
    for (size_t k = 0; k < 2; ++k)
      if (std::abs(v[k]) > 1e4) throw error(node.Mark(), std::string(what) + " beyond 10 km");
    return v;
  };
  for (const auto& item : root) {
    static const std::vector<std::string> kKeys = {"image",       "mode",           "resolution",
                                                   "origin",      "negate",         "occupied_thresh",
                                                   "free_thresh", "mbl_correction", "mbl_places"};
    const std::string key = item.first.as<std::string>("");
    if (std::find(kKeys.begin(), kKeys.end(), key) == kKeys.end())
      throw error(item.first.Mark(), "unknown key '" + key + "'");
  }
  WorldMemory memory;
  OccupancyGrid& grid = memory.grid;
  grid.resolution = real(get("resolution"), "resolution in m per pixel");
  if (!(grid.resolution >= 0.001 && grid.resolution <= 10))
    throw error(get("resolution").Mark(), "expected a resolution of 0.001..10 m");
  const std::vector<double> origin = point(get("origin"), 3, "origin");
  if (origin[2] != 0) throw error(get("origin").Mark(), "a rotated map (origin yaw not 0) is not supported");
  grid.origin = {origin[0], origin[1]};
  const double occupied = root["occupied_thresh"] ? real(root["occupied_thresh"], "occupied_thresh") : 0.65;
  // (Without them, ROS 1 map_saver's thresholds: 205, unknown, at 0.196, is not below free.)
  const double free = root["free_thresh"] ? real(root["free_thresh"], "free_thresh") : 0.196;
  if (!(free >= 0 && free < occupied && occupied <= 1))
    throw error(root.Mark(), "expected 0 <= free_thresh < occupied_thresh <= 1");
  const bool negate = root["negate"] && real(root["negate"], "negate") != 0;
  if (root["mode"] && root["mode"].as<std::string>("") != "trinary")
    throw error(root["mode"].Mark(), "expected mode: trinary (scale and raw maps are not supported)");
  if (root["mbl_correction"]) {
    const std::vector<double> c = point(root["mbl_correction"], 3, "mbl_correction");
    memory.correction = {c[0], c[1], c[2]};
  }
  if (const YAML::Node places = root["mbl_places"]) {
    if (!places.IsMap()) throw error(places.Mark(), "expected mbl_places: {name: [x, y], ...}");
    for (const auto& item : places) {
      const std::string name = item.first.as<std::string>("");
      // (Names are written back as plain YAML keys.)
      const bool word = !name.empty() && name.size() <= 64 && std::all_of(name.begin(), name.end(), [](char ch) {
        return std::isalnum(static_cast<unsigned char>(ch)) || ch == '_';
      });
      if (!word) throw error(item.first.Mark(), "expected a place name of letters, digits and '_'");
      const std::vector<double> p = point(item.second, 2, "a place");
      memory.places[name] = {p[0], p[1]};
    }
  }
  const YAML::Node image = get("image");
  std::filesystem::path image_path = image.as<std::string>("");
  if (image_path.empty()) throw error(image.Mark(), "expected the image's file name");
  if (image_path.is_relative()) image_path = std::filesystem::path(path).parent_path() / image_path;
  const std::string pgm_path = image_path.lexically_normal().string();
  const std::vector<uint8_t> pixels = ReadPgm(read_image(pgm_path), pgm_path, grid.width, grid.height);
  grid.cells.resize(pixels.size());
  for (int row = 0; row < grid.height; ++row) {  // image row 0 is the top: the grid's last row
    for (int x = 0; x < grid.width; ++x) {
      const double value = pixels[static_cast<size_t>(row) * grid.width + x];
      const double p = negate ? value / 255 : (255 - value) / 255;
      grid.cells[static_cast<size_t>(grid.height - 1 - row) * grid.width + x] = p > occupied ? OccupancyGrid::kOccupied
                                                                                : p < free   ? OccupancyGrid::kFree
                                                                                             : OccupancyGrid::kUnknown;
    }
  }
  return memory;
}

void SaveWorldMemory(const WorldMemory& memory, const std::string& path) {
  if (!path.ends_with(".yaml")) throw InputError({path, 0, 0}, "expected a .yaml file name (the PGM goes beside it)");
  const std::filesystem::path pgm = std::filesystem::path(path).replace_extension(".pgm");
  const OccupancyGrid& g = memory.grid;
  std::string image = "P5\n# MBL world memory (map_server trinary)\n" + std::to_string(std::max(g.width, 1)) + " " +
                      std::to_string(std::max(g.height, 1)) + "\n255\n";
  if (g.empty()) {
    image += static_cast<char>(205);
  } else {
    for (int row = g.height - 1; row >= 0; --row) {
      for (int x = 0; x < g.width; ++x) {
        const int8_t v = g.cells[static_cast<size_t>(row) * g.width + x];
        image += static_cast<char>(v == OccupancyGrid::kOccupied ? 0 : v == OccupancyGrid::kFree ? 254 : 205);
      }
    }
  }
  std::string yaml = "# MBL world memory: ROS map_server format (docs/file-formats.md)\n";
  yaml += "image: " + pgm.filename().string() + "\nmode: trinary\nresolution: " + FormatNumber(g.resolution) +
          "\norigin: [" + FormatNumber(g.origin.x) + ", " + FormatNumber(g.origin.y) +
          ", 0.0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";  // (205, unknown, is 0.196: not below)
  const Pose2& c = memory.correction;
  yaml += "mbl_correction: [" + FormatNumber(c.x) + ", " + FormatNumber(c.y) + ", " + FormatNumber(c.theta) + "]\n";
  if (!memory.places.empty()) {
    yaml += "mbl_places:\n";
    for (const auto& [name, p] : memory.places)
      yaml += "  " + name + ": [" + FormatNumber(p.x) + ", " + FormatNumber(p.y) + "]\n";
  }
  WriteFileAtomically(pgm.string(), image, "map image");
  WriteFileAtomically(path, yaml, "map");
}

}  // namespace mbl
