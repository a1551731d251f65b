#include "ros2/profile.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <set>

#include "core/error.h"
#include "core/file.h"
#include "core/rule.h"
#include "core/yaml_input.h"
#include "robot/robot_file.h"
#include "sim/builtin_files.h"

namespace mbl::ros2 {

namespace {

struct Parser {
  const std::string& file;

  [[noreturn]] void Fail(const YAML::Node& node, const std::string& message) const {
    throw YamlError(file, node.Mark(), message);
  }
  std::string Text(const YAML::Node& node, const std::string& key) const {
    if (!node.IsScalar()) Fail(node, "expected text for '" + key + "'");
    return node.Scalar();
  }
  /// A topic name: ROS 2's characters (letters, digits, '_', '/', '~' is not allowed here).
  std::string Topic(const YAML::Node& node, const std::string& key) const {
    std::string name = Text(node, key);
    for (char c : name) {
      if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '/'))
        Fail(node, "topic '" + name + "' for '" + key + "': only letters, digits, '_' and '/' are allowed");
    }
    if (name.find("//") != std::string::npos) Fail(node, "topic '" + name + "' for '" + key + "' has an empty part");
    return name;
  }
  double Number(const YAML::Node& node, const std::string& key, double min, double max) const {
    double v = 0;
    try {
      v = node.as<double>();
    } catch (const YAML::Exception&) {
      Fail(node, "expected a number for '" + key + "'");
    }
    if (!(v >= min && v <= max))
      Fail(node, "expected a number from " + FormatNumber(min) + " to " + FormatNumber(max) + " for '" + key + "'");
    return v;
  }
  /// Calls `f(key, value)` for each entry of a map whose keys must be among `allowed`.
  template <class F>
  void Each(const YAML::Node& map, const std::string& what, const std::set<std::string>& allowed, F f) const {
    if (!map.IsMap()) Fail(map, "expected a map for '" + what + "'");
    for (const auto& item : map) {
      const std::string key = item.first.IsScalar() ? item.first.Scalar() : "";
      if (!allowed.empty() && !allowed.count(key)) {
        std::string names;
        for (const std::string& k : allowed) names += (names.empty() ? "" : ", ") + k;
        Fail(item.first, "unknown key '" + key + "' in '" + what + "' (expected " + names + ")");
      }
      f(key, item.second, item.first);
    }
  }
};

RobotSpec LoadProfileRobot(const std::string& name, const std::string& profile_file) {
  if (name.starts_with(kBuiltinPrefix)) {
    const auto text = BuiltinFileNamed(name);
    if (!text) throw InputError({profile_file, 0, 0}, "no built-in robot file '" + name + "'");
    return ParseRobi(*text, name);
  }
  if (profile_file.starts_with(kBuiltinPrefix)) {  // a shipped profile names a shipped robot
    return LoadProfileRobot(std::string(kBuiltinPrefix) + "robots/" + name, profile_file);
  }
  const std::filesystem::path path = std::filesystem::path(profile_file).parent_path() / name;
  return LoadRobi(path.string());
}

}  // namespace

Ros2Profile ParseRos2Profile(const std::string& text, const std::string& filename) {
  const Parser p{filename};
  const YAML::Node root = LoadYaml(text, filename);
  if (!root.IsMap()) p.Fail(root, "expected a robot profile: a map with robot, namespace, topics, psds, timeouts");
  Ros2Profile profile;
  profile.source = filename;
  std::map<std::string, std::pair<std::string, YAML::Node>> psd_topics;  // PSD name -> topic, where named
  YAML::Node robot_node, psds_node;
  bool has_robot = false, has_psds = false;
  p.Each(root, "profile",
         {"name", "robot", "distro", "namespace", "topics", "pan_joint", "psds", "scan", "timeouts", "calibration"},
         [&](const std::string& key, const YAML::Node& v, const YAML::Node&) {
           if (key == "name") {
             p.Text(v, key);
           } else if (key == "robot") {
             robot_node = v;
             has_robot = true;
           } else if (key == "namespace") {
             profile.ns = v.IsNull() ? "" : p.Topic(v, key);
           } else if (key == "distro") {
             const std::string d = p.Text(v, key);
             if (d == "foxy" || d == "galactic" || d == "humble") {
               profile.range_without_variance = true;
             } else if (!(d == "iron" || d == "jazzy" || d == "kilted" || d == "rolling")) {
               p.Fail(v, "unknown ROS 2 distribution '" + d + "' (expected humble, iron, jazzy, kilted or rolling)");
             }
           } else if (key == "pan_joint") {
             profile.pan_joint = p.Text(v, key);
           } else if (key == "topics") {
             p.Each(v, key, {"cmd_vel", "odom", "camera", "joint_states", "pan_command", "ground_truth", "clock"},
                    [&](const std::string& k, const YAML::Node& t, const YAML::Node&) {
                      const std::string name = t.IsNull() ? "" : p.Topic(t, k);
                      if (name.empty() && (k == "cmd_vel" || k == "odom")) p.Fail(t, "'" + k + "' needs a topic");
                      if (k == "cmd_vel") profile.cmd_vel = name;
                      if (k == "odom") profile.odom = name;
                      if (k == "camera") profile.camera = name;
                      if (k == "joint_states") profile.joint_states = name;
                      if (k == "pan_command") profile.pan_command = name;
                      if (k == "ground_truth") profile.ground_truth = name;
                      if (k == "clock") profile.clock = name;
                    });
           } else if (key == "psds") {
             psds_node = v;
             has_psds = true;
             p.Each(v, key, {}, [&](const std::string& k, const YAML::Node& t, const YAML::Node&) {
               psd_topics[k] = {p.Topic(t, k), t};
             });
           } else if (key == "scan") {
             p.Each(v, key, {"topic", "sector_deg"}, [&](const std::string& k, const YAML::Node& t, const YAML::Node&) {
               if (k == "topic") profile.scan = p.Topic(t, k);
               if (k == "sector_deg") profile.scan_sector = DegToRad(p.Number(t, k, 0.1, 180));
             });
           } else if (key == "calibration") {
             Calibration c;
             p.Each(v, key,
                    {"max_accel", "max_turn_accel_deg", "motor_lag", "deadband", "odometry_scale", "camera_latency"},
                    [&](const std::string& k, const YAML::Node& t, const YAML::Node&) {
                      if (k == "max_accel") c.max_accel = p.Number(t, k, 0.01, 100);
                      if (k == "max_turn_accel_deg") c.max_turn_accel = DegToRad(p.Number(t, k, 1, 100000));
                      if (k == "motor_lag") c.motor_lag = p.Number(t, k, 0, 2);
                      if (k == "deadband") c.deadband = p.Number(t, k, 0, 1);
                      if (k == "odometry_scale") c.odometry_scale = p.Number(t, k, 0.5, 2);
                      if (k == "camera_latency") c.camera_latency = p.Number(t, k, 0, 0.09);
                    });
             profile.calibration = c;
           } else if (key == "timeouts") {
             p.Each(v, key, {"start", "odom", "psd", "camera", "joint_states", "cmd_vel"},
                    [&](const std::string& k, const YAML::Node& t, const YAML::Node&) {
                      const double s = p.Number(t, k, 0.01, k == "start" ? 600 : 60);
                      if (k == "start") profile.start_timeout = s;
                      if (k == "odom") profile.odom_timeout = s;
                      if (k == "psd") profile.psd_timeout = s;
                      if (k == "camera") profile.camera_timeout = s;
                      if (k == "joint_states") profile.joint_timeout = s;
                      if (k == "cmd_vel") profile.cmd_timeout = s;
                    });
           }
         });
  if (!has_robot) p.Fail(root, "the profile needs 'robot:' (the robot's .robi file, relative to the profile)");
  try {
    profile.robot = LoadProfileRobot(p.Text(robot_node, "robot"), filename);
  } catch (const InputError& e) {
    p.Fail(robot_node, "robot file: " + std::string(e.what()));
  }
  if (profile.calibration) {
    if (profile.calibration->max_accel > 0) profile.robot.max_accel = profile.calibration->max_accel;
    if (profile.calibration->max_turn_accel > 0) profile.robot.max_turn_accel = profile.calibration->max_turn_accel;
  }
  if (!profile.robot.camera) profile.camera.clear();
  if (profile.robot.camera && profile.camera.empty())
    profile.robot.camera.reset();  // a robot whose camera MBL does not use
  if (!profile.robot.camera || !profile.robot.camera->pan_servo) profile.joint_states.clear();
  // Every PSD of the robot gets its reading from a Range topic, or from the scan.
  for (const PsdSpec& psd : profile.robot.psds) {
    auto it = psd_topics.find(psd.name);
    if (it != psd_topics.end()) {
      profile.psd_topics.push_back(it->second.first);
      psd_topics.erase(it);
    } else if (profile.scan.empty()) {
      p.Fail(has_psds ? psds_node : root, "no topic for the robot's " + psd.name + " (under 'psds:', or give 'scan:')");
    }
  }
  if (!psd_topics.empty()) {
    p.Fail(psd_topics.begin()->second.second,
           "the robot has no PSD '" + psd_topics.begin()->first + "' (its file: " + profile.robot.source + ")");
  }
  if (!profile.psd_topics.empty() && !profile.scan.empty() && profile.psd_topics.size() != profile.robot.psds.size()) {
    p.Fail(psds_node, "give every PSD a Range topic, or none (then the scan stands for all)");
  }
  if (!profile.scan.empty() && !profile.psd_topics.empty()) profile.scan.clear();
  return profile;
}

Ros2Profile LoadRos2Profile(const std::string& path) {
  if (path.starts_with(kBuiltinPrefix)) {
    const auto text = BuiltinFileNamed(path);
    if (!text) throw InputError({"--robot", 0, 0}, "no built-in robot profile '" + path + "'");
    return ParseRos2Profile(std::string(*text), path);
  }
  return ParseRos2Profile(ReadInputFile(path, "robot profile"), path);
}

}  // namespace mbl::ros2
