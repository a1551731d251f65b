#include "app/run_scene.h"

#include "app/builtins.h"
#include "plan/map_file.h"

#include <unistd.h>

#include <utility>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <ostream>

#include "core/file.h"
#include "core/png.h"
#include "learn/learned_driver.h"
#include "nav/baselines.h"
#include "record/frame.h"
#include "record/trace.h"
#include "ros2/ros2_robot.h"
#include "run/pacer.h"
#include "sim/builtin_files.h"
#include "sim/world_svg.h"

namespace mbl::app {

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
  return learn::ParseQTable(*BuiltinFile(kShippedDriverTable),
                            std::string(kBuiltinPrefix) + std::string(kShippedDriverTable));
}

std::unique_ptr<Driver> MakeDriver(const RunOptions& options) { return MakeDriver(options.driver, options.qtable); }

std::unique_ptr<Driver> MakeDriver(const std::string& driver, const std::string& qtable) {
  if (driver == "cautious") {
    if (!qtable.empty())
      throw InputError({"--qtable", 0, 0}, "the cautious driver uses no Q-table: give --driver learned");
    return nullptr;  // the module's default
  }
  if (driver != "learned") throw InputError({"--driver", 0, 0}, "expected learned or cautious, got '" + driver + "'");
  return std::make_unique<learn::LearnedDriver>(LoadDriverTable(qtable));
}

std::map<std::string, std::string> ModuleOptions(const RunOptions& options) {
  return {{"driver", options.driver},
          {"qtable", options.qtable},
          {"correct_drift", options.correct_drift ? (*options.correct_drift ? "true" : "false") : ""}};
}

const ModuleType& RunModuleType(const RunOptions& options) {
  if (options.recipe.empty()) return FindModuleType(options.module);
  const Recipe recipe = LoadRecipe(options.recipe);
  if (recipe.steps.empty()) throw InputError({options.recipe, 0, 0}, "the recipe has no steps");
  const RecipeStep& first = recipe.steps.front();
  return FindModuleType(first.module,
                        options.recipe + ":" + std::to_string(first.line) + ":" + std::to_string(first.column));
}

RuleTable LoadModuleTable(const ModuleType& type, const std::string& path) {
  const Vocabulary vocabulary = CurrentRegistry().FindVocabulary(type.vocabulary)->vocabulary;
  const std::string& file = path.empty() ? type.rules : path;
  if (file.empty()) {
    throw InputError({"--rules", 0, 0}, "goal-module '" + type.name + "' has no table of its own: give --rules FILE");
  }
  if (file.starts_with(kBuiltinPrefix)) {
    const auto text = BuiltinFileNamed(file);
    if (!text) throw InputError({file, 0, 0}, "no such built-in file");
    return RuleTable::Parse(*text, file, vocabulary);
  }
  return RuleTable::Load(file, vocabulary);
}

FrameObserver TraceTo(std::ostream& out) {
  return [&out](const record::Frame& f) {
    if (const std::string line = record::TraceLine(f); !line.empty()) out << line << "\n";
  };
}

void PathTrace::Add(double time, Pose2 p) {
  if (time < next_) return;
  next_ = time + 0.1;
  points_ += std::to_string(p.x) + "," + std::to_string(p.y) + " ";
}

void WritePathSvg(const WorldModel& world, const std::string& points, const std::string& file,
                  const ExploreMap::Image* grid) {
  SvgOptions options;
  if (grid && grid->width > 0) {
    // The group is y-up; the picture's rows run top down, so it is flipped back about its top.
    const std::string png = EncodePng({grid->rgba.data(), grid->width, grid->height, 4, 0});
    options.overlay =
        "<image opacity='0.75' image-rendering='pixelated' preserveAspectRatio='none' transform='translate(" +
        std::to_string(grid->origin.x) + " " + std::to_string(grid->origin.y + grid->size_y) +
        ") scale(1 -1)' width='" + std::to_string(grid->size_x) + "' height='" + std::to_string(grid->size_y) +
        "' href='data:image/png;base64," + record::Base64(png) + "'/>";
  }
  options.overlay += "<polyline fill='none' stroke='#1e90ff' stroke-width='0.02' points='" + points + "'/>";
  WriteFileAtomically(file, WorldToSvg(world, options), "SVG");  // the console's reader never sees half
}

NoiseModel RunNoise(const std::string& profile, double scale, const std::optional<NoiseModel>& realistic,
                    const std::string& where) {
  const std::optional<NoiseModel> noise = NoiseProfile(profile, realistic);
  if (!noise) {
    std::string names;
    for (const std::string& n : NoiseProfileNames()) names += (names.empty() ? "" : " | ") + n;
    throw InputError({where, 0, 0}, "unknown noise profile '" + profile + "' (expected " + names + ")");
  }
  if (!(scale >= 0 && scale <= 100)) {
    throw InputError({where, 0, 0}, "noise scale " + std::to_string(scale) + " is not within 0..100");
  }
  return noise->Scaled(scale);
}

SimRobotOptions SimOptions(const RunOptions& options, const WorldModel& world) {
  SimRobotOptions sim;
  sim.seed = options.seed;
  sim.camera_latency = options.camera_latency;
  sim.SetNoise(RunNoise(options.noise, options.noise_scale, world.noise));
  return sim;
}

std::unique_ptr<ros2::Ros2Robot> MakeRos2Robot(const RunOptions& options) {
  std::string profile = ros2::kDefaultProfile;
  if (options.robot.starts_with("ros2:")) {
    profile = options.robot.substr(5);
  } else if (options.robot != "ros2") {
    throw InputError({"--robot", 0, 0}, "expected sim, ros2 or ros2:PROFILE, got '" + options.robot + "'");
  }
  if (profile.empty()) throw InputError({"--robot", 0, 0}, "ros2: needs a robot profile after the colon");
  const ros2::Ros2Profile loaded = ros2::LoadRos2Profile(profile);
  ros2::DdsOptions dds;
  dds.domain = options.dds_domain;
  dds.interface = options.dds_interface;
  try {
    return std::make_unique<ros2::Ros2Robot>(loaded, dds, std::cerr);
  } catch (const std::runtime_error& e) {  // DDS could not start (a bad interface, no network)
    throw InputError({"--robot", 0, 0}, std::string("ros2: ") + e.what());
  }
}

SceneRun::SceneRun(const WorldModel& world, const RunOptions& options)
    : world_(world),
      options_(options),
      rng_(options.seed),
      type_(&RunModuleType(options)),
      table_(LoadModuleTable(*type_, options.rules)),
      module_options_(ModuleOptions(options)) {
  if (!OnRos2(options)) {
    auto sim = std::make_unique<SimRobot>(world, SimOptions(options, world), rng_);
    sim_ = sim.get();
    spec_ = &world.robot;
    robot_ = std::move(sim);
  } else {
    auto robot = MakeRos2Robot(options);
    ros2_ = robot.get();
    spec_ = &robot->Spec();
    robot_ = std::move(robot);
  }
  if (!options.map_in.empty()) map_in_ = LoadWorldMemory(options.map_in);
  if (!options.recipe.empty()) {
    if (options.controller != "rules")
      throw InputError({"--controller", 0, 0}, "a plan runs the rules controller's goal-modules");
    Recipe recipe = LoadRecipe(options.recipe);
    for (const RecipeStep& step : recipe.steps) {
      if (const ModuleType* type = CurrentRegistry().FindModule(step.module)) TableFor(*type);  // bad tables fail now
    }
    auto plan = std::make_unique<Planner>(
        std::move(recipe),
        [this](const RecipeStep& step, const PlanMemory& memory) -> std::unique_ptr<GoalModule> {
          const ModuleType* type = CurrentRegistry().FindModule(step.module);
          if (!type) return nullptr;
          return MakeModule(*type, step.module, step.time_limit, &memory);
        },
        map_in_, options.share_memory);
    plan_ = plan.get();
    module_ = std::move(plan);
  } else if (options.controller == "rules") {
    module_ = MakeModule(*type_, type_->name, options.time_limit, nullptr);
    nav_ = dynamic_cast<NavigationModule*>(module_.get());
  } else {
    NavConfig config = LoadNavigationConfig(options.config);
    if (options.correct_drift) config.correct_drift = *options.correct_drift;
    config.time_limit = options.time_limit;
    module_ = MakeBaseline(options.controller, *spec_, config, rng_);
    if (!module_)
      throw InputError({"--controller", 0, 0},
                       "expected rules, wall-follower or random-walk, got '" + options.controller + "'");
  }
  if (ros2_) ros2_->WaitForTopics();
  runner_ = std::make_unique<Runner>(*robot_, *module_, options.speed);
}

SceneRun::~SceneRun() = default;

std::unique_ptr<GoalModule> SceneRun::MakeModule(const ModuleType& type, const std::string& name,
                                                 std::optional<double> time_limit, const PlanMemory* plan) {
  const WorldMemory* memory = plan ? &plan->world : map_in_.empty() ? nullptr : &map_in_;
  const ModuleContext context{name, *spec_, TableFor(type),  rng_,           time_limit,
                              plan, memory, options_.config, module_options_};
  std::unique_ptr<GoalModule> module = type.make(context);
  if (!module) throw std::logic_error("goal-module type '" + type.name + "' made no module");
  return module;
}

const RuleTable& SceneRun::TableFor(const ModuleType& type) {
  if (type.vocabulary == type_->vocabulary) return table_;
  auto it = other_tables_.find(type.vocabulary);
  if (it == other_tables_.end()) it = other_tables_.emplace(type.vocabulary, LoadModuleTable(type, "")).first;
  return it->second;
}

std::vector<std::string> SceneRun::OtherVocabularies() const {
  std::vector<std::string> names;
  for (const auto& [name, table] : other_tables_) names.push_back(name);
  return names;
}

WorldMemory SceneRun::Memory() const {
  WorldMemory memory = map_in_;
  module_->Remember(memory);
  return memory;
}

const NavigationModule* SceneRun::Nav() const {
  if (plan_) return dynamic_cast<const NavigationModule*>(plan_->Current());
  return nav_;
}

NavigationModule* SceneRun::Nav() { return const_cast<NavigationModule*>(std::as_const(*this).Nav()); }

RunResult SceneRun::Run() {
  const bool progress = options_.progress && isatty(STDERR_FILENO);
  if (progress) {
    runner_->AddObserver([this, next = 0.0](const record::Frame& f) mutable {
      if (f.time < next) return;
      std::fprintf(stderr, "\r  t = %7.1f s  path %6.1f m", f.time, runner_->Summary().path_length);
      next = f.time + 5;
    });
  }
  runner_->Run();
  if (progress) std::fprintf(stderr, "\r%60s\r", "");
  if (!options_.map_out.empty()) SaveWorldMemory(Memory(), options_.map_out);
  return Result();
}

RunResult SceneRun::Result() const {
  const RunSummary s = runner_->Summary();
  RunResult result;
  result.status = s.status;
  result.reason = s.reason;
  result.reason_text = s.reason_text;
  result.sim_time = s.sim_time;
  result.wall_time = s.wall_time;
  result.path_length = s.path_length;
  result.collisions = s.collisions;
  result.odometry_error = s.odometry_error;
  result.belief_error = s.belief_error;
  result.seed = options_.seed;
  result.decisions = module_->Decisions();
  const std::optional<GroundTruth>& truth_now = runner_->Truth();  // as of the last sense
  for (const Vec2& goal : world_.goals) {
    if (!truth_now) break;
    const double d = Norm(goal - truth_now->pose.Position());
    if (result.goal_distance < 0 || d < result.goal_distance) result.goal_distance = d;
  }
  if (const int box = PushBoxIndex(world_);
      box >= 0 && world_.target && truth_now && static_cast<size_t>(box) < truth_now->objects.size()) {
    result.box_target_distance = Norm(truth_now->objects[box].Position() - world_.target->centre);
  }
  const SuccessTruth truth = options_.controller == "rules" ? type_->truth : SuccessTruth::kRobotAtGoal;
  if (truth == SuccessTruth::kRobotAtGoal && result.goal_distance >= 0) {
    result.truly_done = result.goal_distance <= kGoalRadius;
  } else if (truth == SuccessTruth::kBoxAtTarget && result.box_target_distance >= 0) {
    result.truly_done = result.box_target_distance <= world_.target->radius;
  }
  return result;
}

RunResult RunScene(const WorldModel& world, const RunOptions& options, const std::vector<FrameObserver>& observers) {
  SceneRun run(world, options);
  for (const FrameObserver& o : observers) run.GetRunner().AddObserver(o);
  return run.Run();
}

}  // namespace mbl::app
