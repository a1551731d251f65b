#include "learn/learning_driver.h"

#include "learn/kinematics.h"

namespace mbl::learn {

void LearningDriver::Finish(const StepResult& r) {
  acting_ = false;
  if (learner_.Experience(s_, a_, r)) {
    have_goal_ = false;
    gave_up_ = true;  // over: drop the goal (after an arrival the goal-module would drop it too)
  }
}

Command LearningDriver::Drive(const DriveInput& s, const RobotSpec& /*robot*/) {
  gave_up_ = false;
  const StateGrid& states = learner_.States();
  const double reach = states.Def().reach;
  const bool learn_goal = s.goal.kind == GoalKind::kPoint && s.goal.action == learn_action_;
  const bool same = learn_goal && have_goal_ && s.goal.point == goal_point_ && s.goal.set_time == goal_set_time_;
  if (have_goal_ && !same) {
    // The goal-module ended the goal first: arrived (point_tolerance), or cancelled it as no
    // longer accessible. An arrival is the end of the step; a cancellation is not the action's
    // doing, so that step is not learnt from.
    have_goal_ = false;
    const Vec2 local = s.odometry.ToLocal(goal_point_);
    if (acting_ && Norm(local) <= reach + 1e-9) {
      StepResult r;
      r.outcome = Outcome::kReached;
      r.time = s.time - action_start_;
      r.next = states.Terminal();
      learner_.Experience(s_, a_, r);
    } else {
      ++cancelled_;
    }
    acting_ = false;
  }
  if (!learn_goal) return Command{};
  if (!have_goal_) {
    learner_.BeginEpisode();
    have_goal_ = true;
    goal_point_ = s.goal.point;
    goal_set_time_ = s.goal.set_time;
    acting_ = false;
  }

  const Vec2 local = s.odometry.ToLocal(goal_point_);
  last_local_ = local;
  if (acting_) {
    const double held = s.time - action_start_;
    const bool arrived = Norm(local) <= reach;
    // Actions last whole control ticks: the step ends on the first tick at or past the duration.
    if (arrived || held >= learner_.Actions().Def().duration - 1e-9) {
      StepResult r;
      r.time = held;
      r.goal = local;
      r.next = arrived ? states.Terminal() : states.StateOf(local);
      r.outcome = r.next == states.Terminal()     ? Outcome::kReached
                  : r.next == StateGrid::kOutside ? Outcome::kLeft
                                                  : Outcome::kContinue;
      Finish(r);
      if (!have_goal_) return Command{};
    }
  }
  if (!acting_) {
    s_ = states.StateOf(local);
    if (s_ == StateGrid::kOutside || s_ == states.Terminal()) {  // LEARN put it off the grid
      have_goal_ = false;
      gave_up_ = true;
      return Command{};
    }
    a_ = learner_.Explore(s_);
    action_start_ = s.time;
    acting_ = true;
  }
  const Action act = learner_.Actions().Get(a_);
  Command command;
  command.v = act.v;
  command.omega = act.omega;
  return command;
}

}  // namespace mbl::learn
