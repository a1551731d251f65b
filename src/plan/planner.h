#pragma once
// The planner runs a recipe: an ordered list of goal-modules, each with what to do when it
// fails (retry N times, skip, abort). Recipes are small YAML files:
//
//   steps:
//     - module: find_goal      # a goal-module the factory knows
//       on_failure: retry      # retry | skip | abort (default abort)
//       retries: 2             # for retry (default 1)
//       time_limit_s: 600      # optional, passed to the factory
//     - module: return_to_start
//
// It depends only on the abstract Robot and GoalModule: modules come from a factory.
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "plan/goal_module.h"

namespace mbl {

enum class OnFailure : uint8_t { kAbort, kSkip, kRetry };

struct RecipeStep {
  std::string module;              ///< name the factory resolves
  OnFailure on_failure = OnFailure::kAbort;
  int retries = 1;                 ///< extra attempts for kRetry
  std::optional<double> time_limit;///< s
  int line = 0;                    ///< of `module:`'s value in the recipe file, for messages
  int column = 0;
};

struct Recipe {
  std::vector<RecipeStep> steps;
  std::string source;  ///< file name
};

/// Parses a recipe; InputError with file:line for anything unexpected.
Recipe ParseRecipe(const std::string& text, const std::string& filename);
Recipe LoadRecipe(const std::string& path);

struct StepOutcome {
  std::string module;
  int attempt = 1;            ///< 1-based
  ModuleStatus status = ModuleStatus::kRunning;
  FailReason reason = FailReason::kNone;
  double start_time = 0;      ///< s, simulated
  double end_time = 0;        ///< s
};

struct PlanResult {
  bool succeeded = false;     ///< every step succeeded or was skipped after failing
  std::vector<StepOutcome> outcomes;
};

class Planner {
 public:
  /// Makes the module for a step; returns nullptr for an unknown module name.
  using Factory = std::function<std::unique_ptr<GoalModule>(const RecipeStep&)>;
  /// Called after every tick with the module in control (for recorders, displays, tests).
  using Observer = std::function<void(const GoalModule&, const SensorData&, const Command&)>;

  Planner(Recipe recipe, Factory factory) : recipe_(std::move(recipe)), factory_(std::move(factory)) {}
  void SetObserver(Observer observer) { observer_ = std::move(observer); }

  /// Runs the recipe to the end on `robot`. InputError when the factory knows no module of a
  /// step (reported before anything runs).
  PlanResult Run(Robot& robot);

 private:
  Recipe recipe_;
  Factory factory_;
  Observer observer_;
};

}  // namespace mbl
