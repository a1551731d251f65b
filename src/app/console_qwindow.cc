#include "app/console_qwindow.h"

#include <nlohmann/json.hpp>

#include "learn/grid.h"
#include "learn/kinematics.h"

namespace mbl::app {

nlohmann::json QWindowJson(const learn::QTable& table, const std::string& file, const learn::QLearner* learner,
                           const learn::LearningDriver::Current& now) {
  const learn::ProblemDef& def = table.Def();
  const learn::StateGrid grid(def.states);
  const learn::ActionGrid actions(def.actions);
  nlohmann::json states = nlohmann::json::array();
  for (int s = 0; s < grid.Count(); ++s) {
    const Vec2 c = grid.Centre(s);
    const int best = table.Best(s);
    const learn::Action a = actions.Get(best);
    const learn::StepResult step = learn::Step(grid, def.actions, c, a);
    states.push_back(
        {{"index", s},
         {"ring", grid.Ring(s)},
         {"sector", grid.Sector(s)},
         {"x", c.x},
         {"y", c.y},
         {"value", table.Value(s)},
         {"best_action", best},
         {"v", a.v},
         {"omega", a.omega},
         {"next", step.next >= 0 && step.next < grid.Count() ? nlohmann::json(step.next) : nlohmann::json(nullptr)},
         {"outcome", step.outcome == learn::Outcome::kReached ? "reached"
                     : step.outcome == learn::Outcome::kLeft  ? "left"
                                                              : "continue"}});
  }
  // While learning: where the robot is in the table now, the state its action should lead to,
  // and the trajectory the greedy policy expects from here (states, best action each).
  nlohmann::json current = nullptr;
  if (now.active) {
    const learn::StepResult to = learn::Step(grid, def.actions, now.goal, actions.Get(now.action));
    nlohmann::json path = nlohmann::json::array();
    Vec2 goal = now.goal;
    for (int k = 0; k < 40; ++k) {
      const int s = grid.StateOf(goal);
      if (s < 0 || s >= grid.Count()) break;
      path.push_back(s);
      const learn::StepResult r = learn::Step(grid, def.actions, goal, actions.Get(table.Best(s)));
      if (r.outcome != learn::Outcome::kContinue) break;
      goal = r.goal;
    }
    current = {{"from", now.state},
               {"to", to.next >= 0 && to.next < grid.Count() ? nlohmann::json(to.next) : nlohmann::json(nullptr)},
               {"action", now.action},
               {"goal", {now.goal.x, now.goal.y}},
               {"path", path}};
  }
  return {{"file", file},
          {"learning", learner != nullptr},
          {"steps", table.trained_steps},
          {"episodes", learner ? learner->Episodes() : 0},
          {"current", current},
          {"can_save", true},
          {"save_command", "qtable_save"},
          {"rings", def.states.rings},
          {"sectors", def.states.sectors},
          {"reach", def.states.reach},
          {"horizon", def.states.horizon},
          {"span", def.states.span},
          {"terminal", grid.Terminal()},
          {"duration", def.actions.duration},
          {"states", states}};
}

}  // namespace mbl::app
