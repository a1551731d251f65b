// `mbl serve [SCENE] --ros2`: the simulator as a ROS 2 robot over DDS (src/ros2/sim_server.h).
// Runs until Ctrl-C or --duration; exit 0, or 2 on bad input.
#include <iostream>
#include <limits>

#include "app/commands.h"
#include "app/run_scene.h"
#include "app/scene_args.h"
#include "core/error.h"
#include "ros2/ros2_robot.h"
#include "ros2/sim_server.h"
#include "run/pacer.h"

namespace mbl::app {

void AddServeCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "serve",
      "Serve the simulator in a scene as a ROS 2 robot over DDS: odom, camera, PSD ranges, joint_states, "
      "clock and ground_truth/odom out; cmd_vel and camera_pan/command in (docs/ros2.md)");
  auto scene = AddSceneArgs(*cmd);
  auto o = std::make_shared<RunOptions>();
  auto ros2 = std::make_shared<bool>(false);
  auto speed = std::make_shared<std::string>("1");
  auto profile = std::make_shared<std::string>(ros2::kDefaultProfile);
  auto serve = std::make_shared<ros2::ServeOptions>();
  cmd->add_flag("--ros2", *ros2, "Speak ROS 2 (over Cyclone DDS, as rmw_cyclonedds does)")->required();
  cmd->add_option("--speed", *speed, "Simulated seconds per wall second: a number (the clock topic follows it)")
      ->capture_default_str();
  cmd->add_option("--profile", *profile,
                  "Robot profile naming the topics (.yaml); its calibration, when it has one, sets the dynamics")
      ->capture_default_str();
  cmd->add_option("--duration", serve->duration, "Simulated seconds to serve (default: until Ctrl-C)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--seed", o->seed, "Seed of the simulator's noise")->capture_default_str();
  cmd->add_option("--camera-latency", o->camera_latency, "Seconds from taking a camera frame to its arrival")
      ->check(CLI::Range(0.0, 0.09));
  AddNoiseOptions(*cmd, o->noise, o->noise_scale);
  AddDdsOptions(*cmd, o->dds_domain, o->dds_interface);
  // Every option's storage is captured, --ros2's too: CLI11 writes to it after this returns.
  cmd->callback([cmd, scene, o, ros2, speed, profile, serve] {
    serve->speed = ParseSpeed(*speed);
    if (!(serve->speed < std::numeric_limits<double>::infinity()))
      throw InputError({"--speed", 0, 0}, "a served robot keeps to a clock: give a number, not max");
    WorldModel world = LoadScene(*scene);
    const ros2::Ros2Profile p = ros2::LoadRos2Profile(*profile);
    SimRobotOptions sim = SimOptions(*o, world);
    if (p.calibration) {  // the robot's measured dynamics (mbl calibrate)
      const ros2::Calibration& c = *p.calibration;
      if (c.max_accel > 0) world.robot.max_accel = c.max_accel;
      if (c.max_turn_accel > 0) world.robot.max_turn_accel = c.max_turn_accel;
      sim.physics.wheels.motor_lag = c.motor_lag;
      sim.physics.wheels.deadband = c.deadband;
      if (cmd->count("--camera-latency") == 0) sim.camera_latency = c.camera_latency;
      std::cerr << "serve: dynamics of " << p.source << "'s calibration\n";
    }
    ros2::DdsOptions dds;
    dds.domain = DomainFromEnvironment(*cmd, o->dds_domain);
    dds.interface = o->dds_interface;
    ros2::StopOnSignals();
    std::unique_ptr<ros2::SimServer> server;
    try {
      server = std::make_unique<ros2::SimServer>(world, sim, p, dds, std::cerr);
    } catch (const InputError&) {
      throw;
    } catch (const std::runtime_error& e) {
      throw InputError({"--ros2", 0, 0}, std::string("DDS: ") + e.what());
    }
    std::cerr << "serve: " << world.name << " as a ROS 2 robot on DDS domain " << dds.domain
              << (dds.interface.empty() ? " (loopback)" : " (" + dds.interface + ")") << " at " << serve->speed
              << "x real time; Ctrl-C ends\n";
    const ros2::ServeStats s = server->Run(*serve);
    std::cerr << "serve: " << s.ticks << " ticks, " << s.sim_time << " s simulated in " << s.wall_time << " s ("
              << s.cpu_time << " s CPU, " << s.publish_cpu << " s of it publishing), " << s.commands << " commands ("
              << s.rejected << " not numbers, dropped), " << s.late_ticks << " ticks late, " << s.command_timeouts
              << " cmd_vel timeouts\n";
  });
}

}  // namespace mbl::app
