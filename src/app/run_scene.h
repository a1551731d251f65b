#pragma once
// A run in a scene: the run's one random generator, the simulated robot, and the navigation
// goal-module (or a baseline controller, or a plan of goal-modules), ticked by the Runner. What
// `mbl run`, `eval`, `plan`, `replay` and the console share. Ground truth only scores the run.
#include <functional>
#include <iosfwd>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/rule.h"
#include "learn/qtable.h"
#include "nav/explore_map.h"
#include "nav/nav_config.h"
#include "nav/navigation_module.h"
#include "plan/planner.h"
#include "plan/registry.h"
#include "run/runner.h"
#include "sim/sim_robot.h"
#include "sim/world.h"

namespace mbl::ros2 {
class Ros2Robot;
}

namespace mbl::app {

struct RunOptions {
  std::string rules;   ///< .mbt file; "" = the module type's own (navigation: the shipped tables/navigation.mbt)
  std::string config;  ///< the module's settings; "" = its own (navigation: the shipped tables/navigation.yaml)
  uint64_t seed = 1;
  double time_limit = 900;                                 ///< s, simulated
  double speed = std::numeric_limits<double>::infinity();  ///< sim seconds per wall second
  bool progress = false;                                   ///< a progress line on stderr
  std::string controller = "rules";                        ///< rules | wall-follower | random-walk
  std::string driver = "learned";    ///< trajectory driver of the rules controller: learned | cautious
  std::string qtable;                ///< qtable.q file of the learned driver; "" = the shipped tables/driver.q
  double camera_latency = 0;         ///< s from taking a camera frame to its arrival (SimRobotOptions)
  std::string noise = "realistic";   ///< sensor and actuator profile (sim/noise.h): ideal | realistic | harsh
  double noise_scale = 1;            ///< every figure of the profile times this
  std::string module = "find_goal";  ///< the registered goal-module type a run without a recipe runs
  std::string recipe;                ///< plan recipe (.yaml) of goal-modules; "" = one `module`
  std::string map_in;                ///< world memory to start with (map_server .yaml; "" = none)
  std::string map_out;               ///< where to save the world memory at the end ("" = nowhere)
  bool share_memory = true;          ///< a plan's steps start with what the steps before knew
  /// The robot: "" = the simulator in the scene; "ros2[:PROFILE]" = a ROS 2 robot over DDS
  /// (src/ros2; PROFILE a robot profile .yaml, default the shipped S4Y one).
  std::string robot;
  uint32_t dds_domain = 0;    ///< DDS domain (ROS_DOMAIN_ID) of a ROS 2 robot
  std::string dds_interface;  ///< network interface for DDS; "" = loopback (or CYCLONEDDS_URI's)
  /// Overrides the navigation config's correct_drift (a replay of a recording made before the
  /// Localizer existed runs without it).
  std::optional<bool> correct_drift;
};

/// The simulated robot of a run: its seed, camera latency and noise (InputError for an unknown
/// noise profile or a bad scale).
SimRobotOptions SimOptions(const RunOptions& options, const WorldModel& world);
/// The sensor and actuator model of `profile` times `scale` (InputError naming `where`).
/// The noise model of a profile name at a scale; `realistic`: the world's own figures (a noise file).
NoiseModel RunNoise(const std::string& profile, double scale, const std::optional<NoiseModel>& realistic = {},
                    const std::string& where = "--noise");

/// m: find_goal's success is the robot truly this near a red goal can.
inline constexpr double kGoalRadius = 0.5;

struct RunResult {
  ModuleStatus status = ModuleStatus::kRunning;
  FailReason reason = FailReason::kNone;
  std::string reason_text;  ///< GoalModule::ReasonText (a module's own reasons too)
  double sim_time = 0;      ///< s
  double wall_time = 0;     ///< s
  double path_length = 0;   ///< m, true path
  int64_t collisions = 0;
  int64_t decisions = 0;  ///< ticks on which a rule other than "-" was chosen
  uint64_t seed = 0;
  double goal_distance = -1;        ///< m, true distance from the robot to the nearest goal (-1: none)
  double box_target_distance = -1;  ///< m, true distance from the push box's centre to the target's (-1: none)
  /// What the ground truth says of the module's goal (its type's SuccessTruth): reached or not;
  /// nullopt when the module has no such test or the scene lacks what it needs.
  std::optional<bool> truly_done;
  double odometry_error = -1;  ///< m from the odometry's position to the true one at the end
  double belief_error = -1;    ///< m, the same for the position the controller believes
};

/// The named options a run's goal-modules get (ModuleContext::options): driver, qtable,
/// correct_drift ("" when not overridden).
std::map<std::string, std::string> ModuleOptions(const RunOptions& options);
/// The goal-module type a run runs: its recipe's first step's, or --module's (InputError).
const ModuleType& RunModuleType(const RunOptions& options);
/// A module type's table: `path`, or the type's own (a file or builtin:...), validated against
/// its vocabulary (InputError; also when neither is given).
RuleTable LoadModuleTable(const ModuleType& type, const std::string& path);
/// The navigation settings in `path` ("" = the shipped tables/navigation.yaml), validated
/// (InputError on bad input).
NavConfig LoadNavigationConfig(const std::string& path);

/// The Q-table file of the learned driver: `options.qtable`, or the shipped "builtin:tables/driver.q".
std::string DriverTableName(const RunOptions& options);
/// The learned driver's Q-table from `path`; "" = the shipped one (InputError when bad).
learn::QTable LoadDriverTable(const std::string& path);
/// The trajectory driver `options` ask for (nullptr: the goal-module's own, the cautious one).
/// InputError for an unknown driver or a bad Q-table.
std::unique_ptr<Driver> MakeDriver(const RunOptions& options);
std::unique_ptr<Driver> MakeDriver(const std::string& driver, const std::string& qtable);

/// The true path of a run as SVG polyline points ("x,y x,y ...", m), one every 0.1 s.
class PathTrace {
 public:
  FrameObserver Observer() {
    return [this](const record::Frame& f) { Add(f.time, f.true_pose); };
  }
  void Add(double time, Pose2 pose);
  const std::string& Points() const { return points_; }
  void Clear() {
    points_.clear();
    next_ = 0;
  }

 private:
  std::string points_;
  double next_ = 0;
};

/// Writes every decision's trace line (record::TraceLine) to `out`.
FrameObserver TraceTo(std::ostream& out);

/// Writes the world with a driven path (SVG polyline points "x,y x,y ...", metres) to an SVG
/// file (`mbl run --svg`, the console's write_path). InputError when it cannot be written.
/// `grid`, when given, is the explorer's map drawn translucent under the path: odometry starts at
/// the true pose, so where it parts from the true walls the robot's belief or its odometry is wrong.
void WritePathSvg(const WorldModel& world, const std::string& points, const std::string& file,
                  const ExploreMap::Image* grid = nullptr);

/// The ROS 2 robot `options.robot` names ("ros2" or "ros2:PROFILE"), joined to its DDS domain
/// (InputError for a bad name, profile or network; it has not yet waited for the topics).
std::unique_ptr<ros2::Ros2Robot> MakeRos2Robot(const RunOptions& options);
/// True when `options.robot` names a ROS 2 robot.
inline bool OnRos2(const RunOptions& options) { return !options.robot.empty() && options.robot != "sim"; }

/// A run ready to tick. InputError on bad options or files.
class SceneRun {
 public:
  SceneRun(const WorldModel& world, const RunOptions& options);
  SceneRun(const SceneRun&) = delete;
  SceneRun& operator=(const SceneRun&) = delete;

  ~SceneRun();
  Runner& GetRunner() { return *runner_; }
  /// The simulated robot (nullptr when the run drives a ROS 2 robot).
  SimRobot* Sim() { return sim_; }
  /// The ROS 2 robot (nullptr in the simulator).
  ros2::Ros2Robot* Ros2() { return ros2_; }
  /// The robot the modules are built for: the scene's, or the ROS 2 profile's.
  const RobotSpec& Spec() const { return *spec_; }
  GoalModule& Module() { return *module_; }
  /// The navigation module in control: the run's, or the plan's current one (nullptr for the
  /// baselines, and before a plan's first tick).
  const NavigationModule* Nav() const;
  NavigationModule* Nav();
  /// The plan, when the options name a recipe.
  const Planner* Plan() const { return plan_; }
  /// The vocabularies of a plan's steps other than the first step's (their tables are their
  /// types' own); empty outside a plan or when all steps share one.
  std::vector<std::string> OtherVocabularies() const;

  /// Ticks to the end (with a progress line on a terminal when asked), saves the world memory
  /// (--map-out) and scores the run.
  RunResult Run();
  /// What the run's modules know of the world now (over --map-in's).
  WorldMemory Memory() const;
  /// The result so far, scored against the world's ground truth.
  RunResult Result() const;

 private:
  std::unique_ptr<GoalModule> MakeModule(const ModuleType& type, const std::string& name,
                                         std::optional<double> time_limit, const PlanMemory* plan);
  /// The table a module of `type` runs: --rules for the run's own vocabulary, else the type's own.
  const RuleTable& TableFor(const ModuleType& type);

  const WorldModel& world_;
  RunOptions options_;
  Rng rng_;
  const ModuleType* type_;
  RuleTable table_;
  std::map<std::string, RuleTable> other_tables_;  // a plan's steps in other vocabularies: their types' own
  WorldMemory map_in_;
  std::map<std::string, std::string> module_options_;
  std::unique_ptr<Robot> robot_;
  SimRobot* sim_ = nullptr;
  ros2::Ros2Robot* ros2_ = nullptr;
  const RobotSpec* spec_ = nullptr;
  std::unique_ptr<GoalModule> module_;
  NavigationModule* nav_ = nullptr;
  Planner* plan_ = nullptr;
  std::unique_ptr<Runner> runner_;
};

/// Runs a scene to the end; `observers` get every tick's frame.
RunResult RunScene(const WorldModel& world, const RunOptions& options,
                   const std::vector<FrameObserver>& observers = {});

}  // namespace mbl::app
