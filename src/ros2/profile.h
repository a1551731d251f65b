#pragma once
// A robot profile (YAML): which robot it is (an EyeSim .robi: geometry, sensors, limits) and how
// it speaks ROS 2 (namespace, topic names, the pan joint, how long each stream may be silent).
// The same file names the simulator's topics in `mbl serve`.
#include <optional>
#include <string>
#include <vector>

#include "robot/robot_spec.h"

namespace mbl::ros2 {

/// What `mbl calibrate` fitted (section `calibration:`): the robot's dynamics as measured.
struct Calibration {
  double max_accel = 0;       ///< m/s^2 (also RobotSpec::max_accel)
  double max_turn_accel = 0;  ///< rad/s^2 (also RobotSpec::max_turn_accel)
  double motor_lag = 0;       ///< s, first-order time constant of the wheels' speed
  double deadband = 0;        ///< m/s, a wheel commanded slower does not turn
  double odometry_scale = 1;  ///< true distance per odometry distance (1: not measured)
  double camera_latency = 0;  ///< s from a frame's stamp to its arrival
};

struct Ros2Profile {
  std::string source;  ///< the file it was read from
  RobotSpec robot;     ///< from the profile's `robot:` .robi
  std::string ns;      ///< namespace of every relative topic ("" = none)
  std::string cmd_vel = "cmd_vel";
  std::string odom = "odom";
  std::string camera = "camera/image_raw";  ///< "" = no camera
  std::string joint_states = "joint_states";
  std::string pan_command = "camera_pan/command";
  std::string ground_truth = "ground_truth/odom";  ///< optional: when published, scores the run
  std::string clock = "clock";
  std::string pan_joint = "camera_pan";
  /// The robot's ROS 2 distribution's sensor_msgs/Range: true for Humble and before (no variance).
  bool range_without_variance = false;
  /// Range topic of each PSD, in robot.psds order (empty when `scan` stands for them).
  std::vector<std::string> psd_topics;
  /// A LaserScan topic whose rays within scan_sector/2 of each PSD's direction make its reading.
  std::string scan;
  double scan_sector = 0.1745;  ///< rad (10 degrees)
  double start_timeout = 10;    ///< s of wall time to wait at start for every topic
  double odom_timeout = 0.5;    ///< s of wall time without odometry (the control tick) before stopping
  double psd_timeout = 0.5;     ///< s of robot time a range stream may lag the odometry
  double camera_timeout = 1.0;  ///< s, the same for the camera
  double joint_timeout = 0.5;   ///< s, the same for joint_states (robots with a pan servo)
  double cmd_timeout = 0.5;     ///< s without cmd_vel after which `mbl serve` stops its robot
  /// The fitted dynamics, when the profile has them: the controller drives within its limits and
  /// scales odometry by it; `mbl serve --profile` simulates these dynamics.
  std::optional<Calibration> calibration;
};

/// Reads a profile; "builtin:robots/s4y-ros2.yaml" for the shipped one. InputError with
/// file:line:column on bad input (unknown keys, bad numbers, a PSD of the robot without a topic).
Ros2Profile LoadRos2Profile(const std::string& path);
Ros2Profile ParseRos2Profile(const std::string& text, const std::string& filename);

/// The profile `--robot ros2[:PROFILE]` means ("ros2" alone: the shipped S4Y profile).
inline constexpr const char* kDefaultProfile = "builtin:robots/s4y-ros2.yaml";

}  // namespace mbl::ros2
