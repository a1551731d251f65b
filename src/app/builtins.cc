#include "app/builtins.h"

#include "app/run_scene.h"
#include "core/error.h"
#include "core/example_vocabulary.h"
#include "nav/navigation_module.h"
#include "push/push.h"

namespace mbl {
namespace {

// The navigation module, for the red goal (find_goal) or the plan's start (return_to_start).
std::unique_ptr<GoalModule> MakeNavigation(const ModuleContext& c, NavGoal::Kind kind) {
  NavConfig config = app::LoadNavigationConfig(c.settings);
  if (const auto it = c.options.find("correct_drift"); it != c.options.end() && !it->second.empty()) {
    config.correct_drift = it->second == "true";
  }
  if (c.time_limit) config.time_limit = *c.time_limit;
  NavGoal goal;
  goal.kind = kind;
  if (kind == NavGoal::Kind::kPoint) {
    if (!c.plan) throw InputError({"--module", 0, 0}, c.name + " returns to where a plan started: run it in a plan");
    goal.point = c.plan->start.Position();
  }
  auto option = [&](const char* key) {
    const auto it = c.options.find(key);
    return it == c.options.end() ? std::string() : it->second;
  };
  return std::make_unique<NavigationModule>(c.name, c.robot, c.table, config, goal, c.rng,
                                            app::MakeDriver(option("driver"), option("qtable")), c.memory);
}

}  // namespace

void RegisterNavigation(Registry& registry) {
  registry.AddVocabulary(
      {"navigation", "the navigation goal-module's monitors and actions (A1)", NavigationVocabulary()});
  registry.AddModule({"find_goal", "find the red goal in a maze never seen before, by vision (A1)", "navigation",
                      "builtin:tables/navigation.mbt",
                      [](const ModuleContext& c) { return MakeNavigation(c, NavGoal::Kind::kRedGoal); },
                      SuccessTruth::kRobotAtGoal});
  registry.AddModule({"return_to_start", "drive back to where the plan started, by odometry and the explorer's map",
                      "navigation", "builtin:tables/navigation.mbt",
                      [](const ModuleContext& c) { return MakeNavigation(c, NavGoal::Kind::kPoint); }});
}

Registry Builtins() {
  Registry registry;
  RegisterNavigation(registry);
  push::Register(registry);  // A2, on the public SDK like any extension
  registry.AddVocabulary({"example", "tables/example.mbt's hand-set situation (select, check)", ExampleVocabulary()});
  return registry;
}

}  // namespace mbl
