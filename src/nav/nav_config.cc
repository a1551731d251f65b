#include "nav/nav_config.h"

#include <yaml-cpp/yaml.h>

#include <fstream>
#include <functional>
#include <map>
#include <sstream>

#include "core/error.h"
#include "core/file.h"
#include "core/yaml_input.h"

namespace mbl {
namespace {

// Each key with its unit conversion from the file (degrees, metres, seconds) to SI.
struct Key {
  double NavConfig::*field;
  double scale;
};

const std::map<std::string, Key>& Keys() {
  constexpr double kDeg = kPi / 180.0;
  static const std::map<std::string, Key> keys = {
      {"camera_side_pan_deg", {&NavConfig::camera_side_pan, kDeg}},
      {"camera_recent_s", {&NavConfig::camera_recent, 1}},
      {"camera_side_min_deg", {&NavConfig::camera_side_min, kDeg}},
      {"small_turn_deg", {&NavConfig::small_turn, kDeg}},
      {"large_turn_deg", {&NavConfig::large_turn, kDeg}},
      {"step_length_m", {&NavConfig::step_length, 1}},
      {"step_angle_deg", {&NavConfig::step_angle, kDeg}},
      {"max_move_m", {&NavConfig::max_move, 1}},
      {"min_move_m", {&NavConfig::min_move, 1}},
      {"heading_tolerance_deg", {&NavConfig::heading_tolerance, kDeg}},
      {"point_tolerance_m", {&NavConfig::point_tolerance, 1}},
      {"keep_clearance_m", {&NavConfig::keep_clearance, 1}},
      {"near_interim_m", {&NavConfig::near_interim, 1}},
      {"suspend_time_s", {&NavConfig::suspend_time, 1}},
      {"goal_reached_distance_m", {&NavConfig::goal_reached_distance, 1}},
      {"goal_reached_width_deg", {&NavConfig::goal_reached_width, kDeg}},
      {"goal_memory_s", {&NavConfig::goal_memory, 1}},
      {"cautious_speed_m_s", {&NavConfig::cautious_speed, 1}},
      {"cautious_turn_deg_s", {&NavConfig::cautious_turn, kDeg}},
      {"face_tolerance_deg", {&NavConfig::face_tolerance, kDeg}},
      {"unknown_fraction", {&NavConfig::unknown_fraction, 1}},
      {"side_access_m", {&NavConfig::side_access, 1}},
      {"dead_end_length_m", {&NavConfig::dead_end_length, 1}},
      {"heading_window_s", {&NavConfig::heading_window, 1}},
      {"heading_change_deg", {&NavConfig::heading_change, kDeg}},
      {"novel_visit_s", {&NavConfig::novel_visit, 1}},
      {"linger_window_s", {&NavConfig::linger_window, 1}},
      {"linger_radius_m", {&NavConfig::linger_radius, 1}},
      {"stuck_time_s", {&NavConfig::stuck_time, 1}},
      {"stuck_radius_m", {&NavConfig::stuck_radius, 1}},
      {"time_limit_s", {&NavConfig::time_limit, 1}},
  };
  return keys;
}

}  // namespace

NavConfig ParseNavConfig(const std::string& text, const std::string& filename) {
  NavConfig config;
  const YAML::Node root = LoadYaml(text, filename);
  if (root.IsNull()) return config;
  if (!root.IsMap()) throw YamlError(filename, root.Mark(), "expected a map of key: number");
  for (const auto& item : root) {
    const std::string key = item.first.as<std::string>();
    const YAML::Mark mark = item.first.Mark();
    if (key == "correct_drift") {
      try {
        config.correct_drift = item.second.as<bool>();
      } catch (const YAML::Exception&) {
        const YAML::Mark vm = item.second.Mark();
        throw InputError({filename, vm.line + 1, vm.column + 1}, "expected true or false for '" + key + "'");
      }
      continue;
    }
    const auto it = Keys().find(key);
    if (it == Keys().end()) {
      throw InputError({filename, mark.line + 1, mark.column + 1}, "unknown navigation setting '" + key + "'");
    }
    double value = 0;
    try {
      value = item.second.as<double>();
    } catch (const YAML::Exception&) {
      const YAML::Mark vm = item.second.Mark();
      throw InputError({filename, vm.line + 1, vm.column + 1}, "expected a number for '" + key + "'");
    }
    if (!std::isfinite(value) || value < 0) {
      const YAML::Mark vm = item.second.Mark();
      throw InputError({filename, vm.line + 1, vm.column + 1}, "expected a finite number >= 0 for '" + key + "'");
    }
    config.*(it->second.field) = value * it->second.scale;
  }
  return config;
}

NavConfig LoadNavConfig(const std::string& path) {
  return ParseNavConfig(ReadInputFile(path, "navigation config"), path);
}

}  // namespace mbl
