#include "app/run_scene.h"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>

#include "core/file.h"
#include "core/png.h"
#include "learn/learned_driver.h"
#include "nav/baselines.h"
#include "record/frame.h"
#include "sim/builtin_files.h"
#include "sim/clock.h"
#include "sim/world_svg.h"

namespace mbl::app {

RuleTable LoadNavigationTable(const std::string& path) {
  if (!path.empty()) return RuleTable::Load(path, NavigationVocabulary());
  const std::string shipped = "tables/navigation.mbt";
  return RuleTable::Parse(*BuiltinFile(shipped), std::string(kBuiltinPrefix) + shipped, NavigationVocabulary());
}

NavConfig LoadNavigationConfig(const std::string& path) {
  if (!path.empty()) return LoadNavConfig(path);
  const std::string shipped = "tables/navigation.yaml";
  return ParseNavConfig(std::string(*BuiltinFile(shipped)), std::string(kBuiltinPrefix) + shipped);
}

namespace {
constexpr std::string_view kShippedDriverTable = "tables/driver.q";
}  // namespace

std::string DriverTableName(const RunOptions& options) {
  return options.qtable.empty() ? std::string(kBuiltinPrefix) + std::string(kShippedDriverTable) : options.qtable;
}

learn::QTable LoadDriverTable(const std::string& path) {
  if (!path.empty()) return learn::LoadQTable(path);
  return learn::ParseQTable(*BuiltinFile(kShippedDriverTable), std::string(kBuiltinPrefix) + std::string(kShippedDriverTable));
}

std::unique_ptr<Driver> MakeDriver(const RunOptions& options) {
  if (options.driver == "cautious") {
    if (!options.qtable.empty()) throw InputError({"--qtable", 0, 0}, "the cautious driver uses no Q-table: give --driver learned");
    return nullptr;  // the module's default
  }
  if (options.driver != "learned") throw InputError({"--driver", 0, 0}, "expected learned or cautious, got '" + options.driver + "'");
  return std::make_unique<learn::LearnedDriver>(LoadDriverTable(options.qtable));
}

void WritePathSvg(const WorldModel& world, const std::string& points, const std::string& file,
                  const ExploreMap::Image* grid) {
  SvgOptions options;
  if (grid && grid->width > 0) {
    // The group is y-up; the picture's rows run top down, so it is flipped back about its top.
    const std::string png = EncodePng({grid->rgba.data(), grid->width, grid->height, 4, 0});
    options.overlay = "<image opacity='0.75' image-rendering='pixelated' preserveAspectRatio='none' transform='translate(" +
                      std::to_string(grid->origin.x) + " " + std::to_string(grid->origin.y + grid->size_y) +
                      ") scale(1 -1)' width='" + std::to_string(grid->size_x) + "' height='" +
                      std::to_string(grid->size_y) + "' href='data:image/png;base64," + record::Base64(png) + "'/>";
  }
  options.overlay += "<polyline fill='none' stroke='#1e90ff' stroke-width='0.02' points='" + points + "'/>";
  WriteFileAtomically(file, WorldToSvg(world, options), "SVG");  // the console's reader never sees half
}

SimRobotOptions SimOptions(const RunOptions& options) {
  SimRobotOptions sim;
  sim.seed = options.seed;
  sim.camera_latency = options.camera_latency;
  return sim;
}

RunResult RunScene(const WorldModel& world, const RunOptions& options, const TickObserver& observer) {
  const RuleTable table = LoadNavigationTable(options.rules);
  NavConfig config = LoadNavigationConfig(options.config);
  config.time_limit = options.time_limit;
  Rng rng(options.seed);
  SimRobot robot(world, SimOptions(options));
  std::unique_ptr<GoalModule> module;
  NavigationModule* nav = nullptr;
  if (options.controller == "rules") {
    auto m = std::make_unique<NavigationModule>("find_goal", world.robot, table, config, NavGoal{}, rng, MakeDriver(options));
    nav = m.get();
    module = std::move(m);
  } else {
    module = MakeBaseline(options.controller, world.robot, config, rng);
    if (!module) throw InputError({"--controller", 0, 0}, "expected rules, wall-follower or random-walk, got '" + options.controller + "'");
  }

  RunResult result;
  result.seed = options.seed;
  Pacer pacer(options.speed);
  const auto wall_start = std::chrono::steady_clock::now();
  const bool progress = options.progress && isatty(STDERR_FILENO);
  double next_progress = 0;
  Pose2 last = robot.TruePose();
  SensorData data = robot.Sense();
  while (true) {
    const Command command = module->Tick(data);
    robot.Act(command);
    if (observer && nav) observer(robot, *nav, data, command);
    if (module->Status() != ModuleStatus::kRunning) break;
    pacer.WaitUntil(data.time);
    robot.Recycle(std::move(data));
    data = robot.Sense();
    const Pose2 now = robot.TruePose();
    result.path_length += Norm(now.Position() - last.Position());
    last = now;
    if (progress && data.time >= next_progress) {
      std::fprintf(stderr, "\r  t = %7.1f s  path %6.1f m", data.time, result.path_length);
      next_progress = data.time + 5;
    }
  }
  if (progress) std::fprintf(stderr, "\r%60s\r", "");
  result.status = module->Status();
  result.reason = module->Reason();
  result.sim_time = data.time;
  result.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  result.collisions = robot.Sim().Collisions().Total();
  result.decisions = nav ? nav->Decisions() : 0;
  for (const Vec2& goal : world.goals) {
    const double d = Norm(goal - robot.TruePose().Position());
    if (result.goal_distance < 0 || d < result.goal_distance) result.goal_distance = d;
  }
  return result;
}

}  // namespace mbl::app
