#include "app/run_scene.h"

#include <unistd.h>

#include <utility>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <ostream>

#include "core/file.h"
#include "core/png.h"
#include "learn/learned_driver.h"
#include "nav/baselines.h"
#include "record/frame.h"
#include "record/trace.h"
#include "run/pacer.h"
#include "sim/builtin_files.h"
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
  return learn::ParseQTable(*BuiltinFile(kShippedDriverTable),
                            std::string(kBuiltinPrefix) + std::string(kShippedDriverTable));
}

std::unique_ptr<Driver> MakeDriver(const RunOptions& options) {
  if (options.driver == "cautious") {
    if (!options.qtable.empty())
      throw InputError({"--qtable", 0, 0}, "the cautious driver uses no Q-table: give --driver learned");
    return nullptr;  // the module's default
  }
  if (options.driver != "learned")
    throw InputError({"--driver", 0, 0}, "expected learned or cautious, got '" + options.driver + "'");
  return std::make_unique<learn::LearnedDriver>(LoadDriverTable(options.qtable));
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

std::unique_ptr<GoalModule> MakePlanModule(const RecipeStep& step, const PlanMemory& memory, const RobotSpec& robot,
                                           const RuleTable& table, const NavConfig& config, Rng& rng,
                                           const RunOptions& options) {
  NavConfig c = config;
  if (step.time_limit) c.time_limit = *step.time_limit;
  NavGoal goal;
  if (step.module == "return_to_start") {
    goal.kind = NavGoal::Kind::kPoint;
    goal.point = memory.start.Position();
  } else if (step.module != "find_goal") {
    return nullptr;
  }
  return std::make_unique<NavigationModule>(step.module, robot, table, c, goal, rng, MakeDriver(options));
}

SceneRun::SceneRun(const WorldModel& world, const RunOptions& options)
    : world_(world),
      options_(options),
      rng_(options.seed),
      table_(LoadNavigationTable(options.rules)),
      config_(LoadNavigationConfig(options.config)) {
  if (options.correct_drift) config_.correct_drift = *options.correct_drift;
  robot_ = std::make_unique<SimRobot>(world, SimOptions(options, world), rng_);
  if (!options.recipe.empty()) {
    if (options.controller != "rules")
      throw InputError({"--controller", 0, 0}, "a plan runs the rules controller's goal-modules");
    MakeDriver(options);  // validates --driver / --qtable before the plan starts
    auto plan =
        std::make_unique<Planner>(LoadRecipe(options.recipe), [this](const RecipeStep& step, const PlanMemory& memory) {
          return MakePlanModule(step, memory, world_.robot, table_, config_, rng_, options_);
        });
    plan_ = plan.get();
    module_ = std::move(plan);
  } else if (options.controller == "rules") {
    NavConfig config = config_;
    config.time_limit = options.time_limit;
    auto m = std::make_unique<NavigationModule>("find_goal", world.robot, table_, config, NavGoal{}, rng_,
                                                MakeDriver(options));
    nav_ = m.get();
    module_ = std::move(m);
  } else {
    NavConfig config = config_;
    config.time_limit = options.time_limit;
    module_ = MakeBaseline(options.controller, world.robot, config, rng_);
    if (!module_)
      throw InputError({"--controller", 0, 0},
                       "expected rules, wall-follower or random-walk, got '" + options.controller + "'");
  }
  runner_ = std::make_unique<Runner>(*robot_, *module_, options.speed);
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
  return Result();
}

RunResult SceneRun::Result() const {
  const RunSummary s = runner_->Summary();
  RunResult result;
  result.status = s.status;
  result.reason = s.reason;
  result.sim_time = s.sim_time;
  result.wall_time = s.wall_time;
  result.path_length = s.path_length;
  result.collisions = s.collisions;
  result.odometry_error = s.odometry_error;
  result.belief_error = s.belief_error;
  result.seed = options_.seed;
  result.decisions = module_->Decisions();
  for (const Vec2& goal : world_.goals) {
    const double d = Norm(goal - robot_->TruePose().Position());
    if (result.goal_distance < 0 || d < result.goal_distance) result.goal_distance = d;
  }
  return result;
}

RunResult RunScene(const WorldModel& world, const RunOptions& options, const std::vector<FrameObserver>& observers) {
  SceneRun run(world, options);
  for (const FrameObserver& o : observers) run.GetRunner().AddObserver(o);
  return run.Run();
}

}  // namespace mbl::app
