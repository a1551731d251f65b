#pragma once
// Running the navigation goal-module on a simulated robot in a scene: what `mbl run`, `mbl eval`
// and `mbl plan` share. Ground truth is used only to score the run, never by the robot.
#include <functional>
#include <limits>
#include <memory>
#include <string>

#include "core/rule.h"
#include "learn/qtable.h"
#include "nav/explore_map.h"
#include "nav/nav_config.h"
#include "nav/navigation_module.h"
#include "sim/sim_robot.h"
#include "sim/world.h"

namespace mbl::app {

struct RunOptions {
  std::string rules;          ///< .mbt file; "" = the shipped tables/navigation.mbt
  std::string config;         ///< navigation .yaml; "" = the shipped tables/navigation.yaml
  uint64_t seed = 1;
  double time_limit = 900;    ///< s, simulated
  double speed = std::numeric_limits<double>::infinity();  ///< sim seconds per wall second
  bool progress = false;      ///< a progress line on stderr
  std::string controller = "rules";  ///< rules | wall-follower | random-walk
  std::string driver = "learned";    ///< trajectory driver of the rules controller: learned | cautious
  std::string qtable;                ///< qtable.q file of the learned driver; "" = the shipped tables/driver.q
  double camera_latency = 0;         ///< s from taking a camera frame to its arrival (SimRobotOptions)
};

/// The simulated robot of a run: its seed and camera latency.
SimRobotOptions SimOptions(const RunOptions& options);

struct RunResult {
  ModuleStatus status = ModuleStatus::kRunning;
  FailReason reason = FailReason::kNone;
  double sim_time = 0;        ///< s
  double wall_time = 0;       ///< s
  double path_length = 0;     ///< m, true path
  int64_t collisions = 0;
  int64_t decisions = 0;      ///< ticks on which a rule other than "-" was chosen
  uint64_t seed = 0;
  double goal_distance = -1;  ///< m, true distance from the robot to the nearest goal (-1: none)
};

/// The rule table and navigation config of `options`, validated (InputError on bad input).
RuleTable LoadNavigationTable(const std::string& path);
NavConfig LoadNavigationConfig(const std::string& path);

/// The Q-table file of the learned driver: `options.qtable`, or the shipped "builtin:tables/driver.q".
std::string DriverTableName(const RunOptions& options);
/// The learned driver's Q-table from `path`; "" = the shipped one (InputError when bad).
learn::QTable LoadDriverTable(const std::string& path);
/// The trajectory driver `options` ask for (nullptr: the goal-module's own, the cautious one).
/// InputError for an unknown driver or a bad Q-table.
std::unique_ptr<Driver> MakeDriver(const RunOptions& options);

/// Called after every control tick (recorders, displays, tests).
using TickObserver = std::function<void(const SimRobot&, const NavigationModule&, const SensorData&, const Command&)>;

/// Writes the world with a driven path (SVG polyline points "x,y x,y ...", metres) to an SVG
/// file (`mbl run --svg`, the console's write_path). InputError when it cannot be written.
/// `grid`, when given, is the explorer's map drawn translucent under the path: odometry starts at
/// the true pose, so where it parts from the true walls the robot's belief or its odometry is wrong.
void WritePathSvg(const WorldModel& world, const std::string& points, const std::string& file,
                  const ExploreMap::Image* grid = nullptr);

/// Runs the goal-module (or a baseline controller) until it succeeds, fails or the time limit.
RunResult RunScene(const WorldModel& world, const RunOptions& options, const TickObserver& observer = {});

}  // namespace mbl::app
