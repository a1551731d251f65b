// `mbl calibrate --robot ros2[:PROFILE] -o FILE.yaml`: drives a ROS 2 robot through a short,
// safe sequence and writes its profile with the fitted dynamics (src/ros2/calibrate.h).
// Exit 0 when written, 1 when the sequence stopped early (a PSD, the area, a fault), 2 on bad input.
#include <iostream>
#include <nlohmann/json.hpp>

#include "app/commands.h"
#include "app/run_scene.h"
#include "core/error.h"
#include "core/file.h"
#include "ros2/calibrate.h"
#include "ros2/ros2_robot.h"
#include "sim/builtin_files.h"

namespace mbl::app {

void AddCalibrateCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "calibrate", "Drive a ROS 2 robot through a short sequence of steps and fit its dynamics into its profile");
  auto robot = std::make_shared<std::string>("ros2");
  auto out = std::make_shared<std::string>();
  auto json = std::make_shared<bool>(false);
  auto options = std::make_shared<ros2::CalibrateOptions>();
  auto dds = std::make_shared<RunOptions>();
  cmd->add_option("--robot", *robot, "ros2[:PROFILE] (default profile robots/s4y-ros2.yaml)")->capture_default_str();
  cmd->add_option("-o,--output", *out, "Write the profile with its calibration here (.yaml)")->required();
  cmd->add_option("--area", options->area, "Metres the robot may move from where it starts")
      ->check(CLI::Range(0.2, 10.0))
      ->capture_default_str();
  cmd->add_option("--min-distance", options->min_distance, "A PSD nearer than this (m) ends the sequence")
      ->check(CLI::Range(0.0, 2.0))
      ->capture_default_str();
  cmd->add_option("--speed", options->speed, "m/s of the straight steps")
      ->check(CLI::Range(0.05, 2.0))
      ->capture_default_str();
  cmd->add_flag("--json", *json, "Print the fitted figures as JSON");
  AddDdsOptions(*cmd, dds->dds_domain, dds->dds_interface);
  cmd->callback([cmd, robot, out, json, options, dds] {
    if (!(*robot == "ros2" || robot->starts_with("ros2:")))
      throw InputError({"--robot", 0, 0}, "expected ros2 or ros2:PROFILE, got '" + *robot + "'");
    const std::string profile_file = *robot == "ros2" ? ros2::kDefaultProfile : robot->substr(5);
    const ros2::Ros2Profile profile = ros2::LoadRos2Profile(profile_file);
    const std::string text = profile_file.starts_with(kBuiltinPrefix) ? std::string(*BuiltinFileNamed(profile_file))
                                                                      : ReadInputFile(profile_file, "robot profile");
    ros2::DdsOptions d;
    d.domain = DomainFromEnvironment(*cmd, dds->dds_domain);
    d.interface = dds->dds_interface;
    ros2::StopOnSignals();
    ros2::Ros2Robot r(profile, d, std::cerr);
    r.WaitForTopics();
    ros2::Calibration c;
    try {
      c = ros2::Calibrate(r, profile.robot, *options, std::cerr);
    } catch (const InputError& e) {
      r.Stop();
      std::cerr << "error: " << e.what() << "\n";
      ExitCode() = 1;
      return;
    }
    r.Stop();
    WriteFileAtomically(*out, ros2::WithCalibration(text, profile, c), "robot profile");
    if (*json) {
      std::cout << nlohmann::json{{"max_accel_m_s2", c.max_accel},
                                  {"max_turn_accel_deg_s2", RadToDeg(c.max_turn_accel)},
                                  {"motor_lag_s", c.motor_lag},
                                  {"deadband_m_s", c.deadband},
                                  {"odometry_scale", c.odometry_scale},
                                  {"camera_latency_s", c.camera_latency}}
                       .dump(2)
                << "\n";
    } else {
      std::cout << "calibrated: acceleration " << c.max_accel << " m/s^2, turning " << RadToDeg(c.max_turn_accel)
                << " deg/s^2, motor lag " << c.motor_lag << " s, deadband " << c.deadband << " m/s, odometry scale "
                << c.odometry_scale << ", camera latency " << c.camera_latency << " s -> " << *out << "\n";
    }
  });
}

}  // namespace mbl::app
