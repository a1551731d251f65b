#pragma once
// LearningDriver: Q-learning while driving (dissertation 3.2). A goal-module sets random learning
// goals (the navigation module's LEARN action, with tables/learning.mbt: src/app/sim_training.h);
// this driver drives each with the learner's exploratory actions and learns from what odometry
// says each action did. It sees only the driving contract (robot/driving.h).
#include <cstdint>

#include "learn/qlearner.h"
#include "robot/driving.h"

namespace mbl::learn {

/// Drives each point goal that `learn_action` set with `learner`'s exploratory actions, each held for the action grid's
/// duration (rounded to control ticks), and feeds every step to the learner. An episode the
/// learner ends without arriving (the goal left the grid, or too many steps) makes the driver
/// give up the goal, so LEARN picks the next.
class LearningDriver final : public Driver {
 public:
  /// `learn_action`: the id of the action whose goals are learning goals (others are not driven).
  LearningDriver(QLearner& learner, int learn_action) : learner_(learner), learn_action_(learn_action) {}
  Command Drive(const DriveInput& input, const RobotSpec& robot) override;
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
  int learn_action_;
  bool have_goal_ = false;  // an episode is open for this goal
  Vec2 goal_point_;         // m, odometry frame
  double goal_set_time_ = 0;
  bool acting_ = false;  // an action is being held
  int s_ = 0, a_ = 0;
  double action_start_ = 0;  // s
  Vec2 last_local_;          // the goal relative to the robot on the last tick, m
  bool gave_up_ = false;
  int64_t cancelled_ = 0;
};

}  // namespace mbl::learn
