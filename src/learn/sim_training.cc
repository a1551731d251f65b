#include "learn/sim_training.h"

#include <memory>
#include <string>

#include "core/rng.h"
#include "core/rule.h"
#include "learn/kinematics.h"
#include "nav/nav_config.h"
#include "nav/navigation_module.h"
#include "sim/builtin_files.h"
#include "sim/sim_robot.h"

namespace mbl::learn {

void LearningDriver::Finish(const StepResult& r) {
  acting_ = false;
  if (learner_.Experience(s_, a_, r)) {
    have_goal_ = false;
    gave_up_ = true;  // over: drop the goal (after an arrival the goal-module would drop it too)
  }
}

Command LearningDriver::Drive(const NavState& s, const RobotSpec& /*robot*/, const SpatialMap* /*map*/) {
  gave_up_ = false;
  const StateGrid& states = learner_.States();
  const double reach = states.Def().reach;
  const bool learn_goal = s.goal.kind == GoalKind::kPoint && s.goal.action == "LEARN";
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
      r.outcome = r.next == states.Terminal()    ? Outcome::kReached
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

WorldModel LearningWorld(const RobotSpec& robot) {
  WorldModel world;  // empty: nothing to hit, free floor all round
  world.name = "empty";
  world.robot = robot;
  world.width = world.height = 10;
  return world;
}

RuleTable LearningTable() {
  const std::string path = "tables/learning.mbt";
  return RuleTable::Parse(*BuiltinFile(path), std::string(kBuiltinPrefix) + path, NavigationVocabulary());
}

NavConfig LearningConfig() {
  const std::string path = "tables/learning.yaml";
  return ParseNavConfig(std::string(*BuiltinFile(path)), std::string(kBuiltinPrefix) + path);
}

SimTrainingResult TrainInSimulator(QLearner& learner, const RobotSpec& robot, double sim_seconds, uint64_t seed,
                                   const std::function<void(const QLearner&, double)>& on_tick) {
  const RuleTable table = LearningTable();
  NavConfig config = LearningConfig();
  config.time_limit = sim_seconds;
  const WorldModel world = LearningWorld(robot);
  SimRobotOptions options;
  options.seed = seed;
  SimRobot sim(world, options);
  Rng rng(seed);
  auto owned = std::make_unique<LearningDriver>(learner);
  LearningDriver* driver = owned.get();
  NavigationModule nav("learn", robot, table, config, NavGoal{}, rng, std::move(owned));

  const int64_t steps0 = learner.Steps(), episodes0 = learner.Episodes();
  SensorData data = sim.Sense();
  while (nav.Status() == ModuleStatus::kRunning && data.time < sim_seconds) {
    sim.Act(nav.Tick(data));
    if (on_tick) on_tick(learner, data.time);
    data = sim.Sense();
  }
  SimTrainingResult result;
  result.steps = learner.Steps() - steps0;
  result.episodes = learner.Episodes() - episodes0;
  result.sim_seconds = data.time;
  result.goals_cancelled = driver->GoalsCancelled();
  result.collisions = sim.Sim().Collisions().Total();
  return result;
}

}  // namespace mbl::learn
