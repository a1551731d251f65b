#pragma once
// Q-learning in the simulator (dissertation 3.2): the navigation goal-module runs
// tables/learning.mbt in an empty world; its LEARN rule sets a random point in the camera's
// field of view whenever the robot has no interim goal, and the LearningDriver drives there with
// the learner's exploratory actions, learning from what odometry says each action did. Slower
// than the kinematic mode (`mbl learn`), but it learns the robot as simulated: acceleration
// limits, wheel slip, encoder odometry, the 20 ms control tick.
#include <cstdint>
#include <functional>

#include "core/rule.h"
#include "learn/qlearner.h"
#include "nav/nav_config.h"
#include "nav/driver.h"
#include "sim/world.h"

namespace mbl::learn {

/// Drives each LEARN goal with `learner`'s exploratory actions, each held for the action grid's
/// duration (rounded to control ticks), and feeds every step to the learner. An episode the
/// learner ends without arriving (the goal left the grid, or too many steps) makes the driver
/// give up the goal, so LEARN picks the next.
class LearningDriver final : public Driver {
 public:
  explicit LearningDriver(QLearner& learner) : learner_(learner) {}
  Command Drive(const NavState& state, const RobotSpec& robot, const SpatialMap* map) override;
  bool GaveUp() const override { return gave_up_; }

  int64_t GoalsCancelled() const { return cancelled_; }  ///< goals the goal-module dropped first

  /// What it is doing now (the console's Q window): the state the held action was chosen in,
  /// that action, and where the goal lies relative to the robot (m). active false: no goal.
  struct Current {
    bool active = false;
    int state = 0;
    int action = 0;
    Vec2 goal;
  };
  Current Now() const { return {have_goal_ && acting_, s_, a_, last_local_}; }

 private:
  void Finish(const StepResult& r);

  QLearner& learner_;
  bool have_goal_ = false;   // an episode is open for this goal
  Vec2 goal_point_;          // m, odometry frame
  double goal_set_time_ = 0;
  bool acting_ = false;      // an action is being held
  int s_ = 0, a_ = 0;
  double action_start_ = 0;  // s
  Vec2 last_local_;          // the goal relative to the robot on the last tick, m
  bool gave_up_ = false;
  int64_t cancelled_ = 0;
};

struct SimTrainingResult {
  int64_t steps = 0;
  int64_t episodes = 0;
  double sim_seconds = 0;     ///< s simulated (including time between goals)
  int64_t goals_cancelled = 0;///< goals the goal-module dropped before the learner finished them
  int64_t collisions = 0;
};

/// The learning setup: an empty world for `robot`, tables/learning.mbt and tables/learning.yaml
/// (built in).
WorldModel LearningWorld(const RobotSpec& robot);
RuleTable LearningTable();
NavConfig LearningConfig();

/// Trains `learner` for `sim_seconds` of simulated time with `robot` in an empty world.
/// `on_tick` (optional) is called every control tick with the learner (progress, curves).
SimTrainingResult TrainInSimulator(QLearner& learner, const RobotSpec& robot, double sim_seconds, uint64_t seed,
                                   const std::function<void(const QLearner&, double sim_time)>& on_tick = {});

}  // namespace mbl::learn
