// `mbl run [SCENE]`: the navigation goal-module finds the red goal in a scene it has never seen.
// Exit 0 when the goal-module succeeded, 1 when it failed, 2 on bad input.
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <limits>
#include <nlohmann/json.hpp>

#include "app/builtins.h"
#include "app/commands.h"
#include "app/record_run.h"
#include "app/run_scene.h"
#include "app/scene_args.h"
#include "core/png.h"
#include "ros2/ros2_robot.h"
#include "run/pacer.h"
#include "sim/noise.h"
#include "sim/world_svg.h"

namespace mbl::app {

CLI::Option* AddRunOptions(CLI::App& cmd, RunOptions& options) {
  CLI::Option* driver =
      cmd.add_option("--driver", options.driver,
                     "Trajectory driver: learned (follows a Q-table from mbl learn) | cautious (rotates to "
                     "face each point, then drives at cautious_speed_m_s)")
          ->capture_default_str();
  cmd.add_option("--qtable", options.qtable, "Q-table of the learned driver; default: the shipped tables/driver.q");
  cmd.add_option("--camera-latency", options.camera_latency,
                 "Seconds from taking a camera frame to its arrival, below the frame period (0.1 s); the simulator "
                 "renders on a second core meanwhile")
      ->check(CLI::Range(0.0, 0.09))
      ->capture_default_str();
  AddNoiseOptions(cmd, options.noise, options.noise_scale);
  return driver;
}

void AddNoiseOptions(CLI::App& cmd, std::string& profile, double& scale) {
  cmd.add_option("--noise", profile,
                 "Sensor and actuator model: ideal (exact sensors and odometry) | realistic (Sharp PSDs, wheel "
                 "calibration errors and slip, camera noise; docs/noise.md) | harsh (twice realistic)")
      ->check(CLI::IsMember(NoiseProfileNames()))
      ->capture_default_str();
  cmd.add_option("--noise-scale", scale, "Every figure of the noise profile times this")
      ->check(CLI::Range(0.0, 100.0))
      ->capture_default_str();
}

void AddDdsOptions(CLI::App& cmd, uint32_t& domain, std::string& interface) {
  cmd.add_option("--domain", domain, "DDS domain (ROS_DOMAIN_ID; default: that variable's value, else 0)")
      ->check(CLI::Range(0, 232));
  cmd.add_option("--dds-interface", interface,
                 "Network interface (name or address) for DDS; default: loopback only, unless CYCLONEDDS_URI "
                 "gives Cyclone's configuration");
}

void AddRobotOptions(CLI::App& cmd, RunOptions& options) {
  cmd.add_option("--robot", options.robot,
                 "The robot: sim (the scene's, simulated) | ros2[:PROFILE] (a ROS 2 robot over DDS, profile "
                 "default robots/s4y-ros2.yaml; the scene then only scores the run; docs/ros2.md)")
      ->default_str("sim");
  AddDdsOptions(cmd, options.dds_domain, options.dds_interface);
}

uint32_t DomainFromEnvironment(const CLI::App& cmd, uint32_t domain) {
  if (cmd.count("--domain") > 0) return domain;
  const char* env = std::getenv("ROS_DOMAIN_ID");
  if (!env || !*env) return domain;
  char* end = nullptr;
  const long id = std::strtol(env, &end, 10);
  if (*end != '\0' || id < 0 || id > 232)
    throw InputError({"ROS_DOMAIN_ID", 0, 0}, std::string("expected a domain 0..232, got '") + env + "'");
  return static_cast<uint32_t>(id);
}

WorldModel RobotRunWorld(const CLI::App& cmd, const SceneArgs& scene, RunOptions& options, const std::string& speed) {
  const bool ros2 = OnRos2(options);
  options.dds_domain = DomainFromEnvironment(cmd, options.dds_domain);
  if (ros2 && cmd.count("--speed") > 0) {
    throw InputError({"--speed", 0, 0}, "a ROS 2 robot runs in its own time (mbl serve --speed sets the simulator's)");
  }
  options.speed = ros2 ? std::numeric_limits<double>::infinity() : ParseSpeed(speed);
  if (ros2) ros2::StopOnSignals();  // Ctrl-C stops the robot, then the run
  // Over ROS 2 the scene only scores the run (its goals against ground_truth/odom): none unless named.
  return ros2 && scene.scene.empty() ? WorldModel{} : LoadScene(scene);
}

void ReportRos2(SceneRun& run, nlohmann::json* json) {
  ros2::Ros2Robot* robot = run.Ros2();
  if (!robot) return;
  robot->Stop();
  const ros2::LatencyStats latency = robot->Latency();
  std::cerr << "ros2: camera frame to cmd_vel: median " << latency.median_ms << " ms, p95 " << latency.p95_ms
            << " ms over " << latency.frames << " frames; " << robot->Rejected() << " messages dropped as invalid\n";
  if (json) {
    (*json)["ros2"] = {{"camera_to_cmd_vel_median_ms", latency.median_ms},
                       {"camera_to_cmd_vel_p95_ms", latency.p95_ms},
                       {"camera_frames", latency.frames},
                       {"rejected_messages", robot->Rejected()}};
  }
}

void AddRecordOptions(CLI::App& cmd, std::string& path, record::RecorderOptions& options) {
  cmd.add_option("--record", path,
                 "Record every tick (frames, map, camera) to this MCAP file (mbl why/path/replay read it)");
  cmd.add_option_function<std::string>(
         "--record-camera",
         [&options](const std::string& v) {
           options.camera = v == "raw"      ? record::CameraFormat::kRaw
                            : v == "jpeg"   ? record::CameraFormat::kJpeg
                            : v == "render" ? record::CameraFormat::kRender
                                            : record::CameraFormat::kView;
         },
         "How the recording keeps the camera: view (a simulated camera's true view and noise draws, from which "
         "readers render it again, exactly, nearly free; mbl export adds the images; a real robot's images as "
         "jpeg) | render (its noise-free render and noise draws, exact) | jpeg (the pixels as sensed, "
         "CompressedImage, quality 90) | raw (the pixels as sensed, Image; 10x the bytes of jpeg under noise)")
      ->check(CLI::IsMember({"view", "render", "jpeg", "raw"}))
      ->default_str("view");
}

nlohmann::json RunResultFields(const RunResult& r) {
  const auto metres = [](double m) { return m < 0 ? nlohmann::json(nullptr) : nlohmann::json(m); };  // (-1: none)
  return {{"status", StatusName(r.status)},
          {"reason", r.reason_text},
          {"seed", r.seed},
          {"sim_time_s", r.sim_time},
          {"wall_time_s", r.wall_time},
          {"path_length_m", r.path_length},
          {"collisions", r.collisions},
          {"decisions", r.decisions},
          {"odometry_error_m", metres(r.odometry_error)},
          {"belief_error_m", metres(r.belief_error)},
          {"ground_truth_goal_distance_m", metres(r.goal_distance)},
          {"ground_truth_box_target_distance_m", metres(r.box_target_distance)}};
}

namespace {

nlohmann::json RunResultJson(const RunResult& r) {
  nlohmann::json j = RunResultFields(r);
  j["real_time_factor"] = r.wall_time > 0 ? r.sim_time / r.wall_time : 0.0;
  j["ground_truth_success"] = r.truly_done ? nlohmann::json(*r.truly_done) : nlohmann::json(nullptr);
  return j;
}

}  // namespace

void AddRunCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "run", "Run a goal-module (default find_goal: navigation) in a scene until it succeeds or fails");
  auto scene = AddSceneArgs(*cmd);
  auto o = std::make_shared<RunOptions>();
  auto speed = std::make_shared<std::string>("max");
  auto json = std::make_shared<bool>(false);
  auto svg = std::make_shared<std::string>();
  auto record = std::make_shared<std::string>();
  auto record_options = std::make_shared<record::RecorderOptions>();
  AddRecordOptions(*cmd, *record, *record_options);
  auto trace = std::make_shared<bool>(false);
  auto explore_png = std::make_shared<std::string>();
  cmd->add_option(
      "--explore-map", *explore_png,
      "Write the explorer's remembered map (MX) at the end of the run to this PNG file (and under the path in --svg)");
  cmd->add_option("--svg", *svg, "Write the world with the true path driven to this SVG file");
  cmd->add_option("--map-in", o->map_in, "Start from this world memory (map_server .yaml: the explorer's map, places)");
  cmd->add_option("--map-out", o->map_out, "Save the world memory at the end (map_server .yaml and .pgm)");
  cmd->add_option("--module", o->module, "The goal-module to run: " + CurrentRegistry().ModuleNames())
      ->capture_default_str();
  cmd->add_option("--rules", o->rules, "Behaviour table (.mbt); default: the module's own (tables/navigation.mbt)");
  cmd->add_option("--config", o->config, "The module's settings (.yaml); default: its own (tables/navigation.yaml)");
  cmd->add_option("--seed", o->seed, "Seed of the run's random generator");
  cmd->add_option("--time-limit", o->time_limit, "Simulated seconds before the goal-module times out")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--speed", *speed, "Simulated seconds per wall second: a number or 'max'");
  cmd->add_option("--controller", o->controller, "rules | wall-follower | random-walk (baselines)");
  AddRunOptions(*cmd, *o);
  AddRobotOptions(*cmd, *o);
  cmd->add_flag("--json", *json, "Print the result as JSON");
  cmd->add_flag("--trace", *trace, "Print every decision (time, odometry pose, rule, action, interim goal) on stderr");
  cmd->callback([cmd, scene, o, speed, json, svg, record, record_options, trace, explore_png] {
    if (!explore_png->empty() && o->controller != "rules") {
      throw InputError({"--explore-map", 0, 0}, "the baselines keep no explorer's map: use it with --controller rules");
    }
    const WorldModel world = RobotRunWorld(*cmd, *scene, *o, *speed);
    o->progress = !*json;
    SceneRun run(world, *o);
    const std::unique_ptr<RunRecorder> recorder = RecordRun(run, *record, *scene, world, *o, *record_options);
    if (*trace) run.GetRunner().AddObserver(TraceTo(std::cerr));
    PathTrace path;
    if (!svg->empty()) run.GetRunner().AddObserver(path.Observer());
    const RunResult r = run.Run();
    if (recorder) recorder->Close();
    nlohmann::json j = RunResultJson(r);
    ReportRos2(run, *json ? &j : nullptr);
    ExploreMap::Image grid;  // the explorer's map at the end of the run
    if (!explore_png->empty() && run.Nav()) {
      grid = run.Nav()->State().explore.Picture();
      if (grid.width > 0) WritePngFile(*explore_png, {grid.rgba.data(), grid.width, grid.height, 4, 0});
    }
    if (!svg->empty()) WritePathSvg(world, path.Points(), *svg, &grid);
    if (*json) {
      std::cout << j.dump(2) << "\n";
    } else {
      std::cout << StatusName(r.status) << (r.reason_text.empty() ? "" : " (" + r.reason_text + ")") << " after "
                << r.sim_time << " s simulated (" << r.wall_time << " s wall), path " << r.path_length << " m, "
                << r.collisions << " collisions, " << r.decisions << " decisions";
      if (r.goal_distance >= 0) std::cout << ", true distance to goal " << r.goal_distance << " m";
      if (r.box_target_distance >= 0) std::cout << ", box " << r.box_target_distance << " m from the target";
      std::cout << "\n";
    }
    ExitCode() = r.status == ModuleStatus::kSucceeded ? 0 : 1;
  });
}

}  // namespace mbl::app
