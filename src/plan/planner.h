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
// It depends only on the GoalModule interface: modules come from a factory.
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "robot/geometry.h"
#include "run/goal_module.h"

namespace mbl {

enum class OnFailure : uint8_t { kAbort, kSkip, kRetry };

struct RecipeStep {
  std::string module;  ///< name the factory resolves
  OnFailure on_failure = OnFailure::kAbort;
  int retries = 1;                   ///< extra attempts for kRetry
  std::optional<double> time_limit;  ///< s
  int line = 0;                      ///< of `module:`'s value in the recipe file, for messages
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
  int attempt = 1;  ///< 1-based
  ModuleStatus status = ModuleStatus::kRunning;
  FailReason reason = FailReason::kNone;
  std::string reason_text;  ///< GoalModule::ReasonText
  double start_time = 0;    ///< s, simulated
  double end_time = 0;      ///< s
};

struct PlanResult {
  bool succeeded = false;  ///< every step succeeded or was skipped after failing
  std::vector<StepOutcome> outcomes;
};

/// What the plan's goal-modules share: where the plan started, and what the steps before knew.
struct PlanMemory {
  Pose2 start;            ///< odometry pose at the plan's first tick
  double start_time = 0;  ///< s
  WorldMemory world;      ///< what the steps that ended knew (GoalModule::Remember), over `--map-in`'s
};

/// The planner is a goal-module: it runs its recipe's modules one after the other, each from
/// the tick after the previous one ended (handing over at rest), and succeeds when every step
/// succeeded or was skipped. A Runner runs it like any other goal-module.
class Planner final : public GoalModule {
 public:
  /// Makes the module for a step; returns nullptr for an unknown module name.
  using Factory = std::function<std::unique_ptr<GoalModule>(const RecipeStep&, const PlanMemory&)>;

  /// InputError when the factory knows no module of a step (reported before anything runs).
  /// `memory`: what the first step starts with (a loaded map); `share`: false makes every step
  /// start with just that (each explores afresh: for comparison).
  Planner(Recipe recipe, Factory factory, WorldMemory memory = {}, bool share = true);

  const std::string& Name() const override { return name_; }
  Command Tick(const SensorData& data) override;
  ModuleStatus Status() const override { return status_; }
  FailReason Reason() const override { return reason_; }
  /// The failing step's own reason.
  std::string ReasonText() const override { return reason_text_; }
  void Abort() override;
  /// The frame as the module in control describes it.
  void Describe(record::Frame& frame) const override;
  std::optional<Pose2> Belief() const override { return current_ ? current_->Belief() : std::nullopt; }
  /// The decisions of every module the plan ran.
  int64_t Decisions() const override { return decisions_ + (current_ ? current_->Decisions() : 0); }

  /// What the plan's steps knew at their ends (whether or not they shared it).
  void Remember(WorldMemory& memory) const override { memory = known_; }

  const PlanResult& Result() const { return result_; }
  /// The module in control (on the tick a module ends: that module); nullptr before the first tick.
  const GoalModule* Current() const { return current_ ? current_.get() : last_.get(); }

 private:
  void EndAttempt(const GoalModule& module, double time);

  std::string name_ = "plan";
  Recipe recipe_;
  Factory factory_;
  PlanMemory memory_;
  WorldMemory known_;  // what the steps that ended knew
  bool share_ = true;
  bool started_ = false;
  size_t step_ = 0;
  int attempt_ = 1;
  StepOutcome outcome_;
  std::unique_ptr<GoalModule> current_, last_;
  ModuleStatus status_ = ModuleStatus::kRunning;
  FailReason reason_ = FailReason::kNone;
  std::string reason_text_;
  PlanResult result_;
  int64_t decisions_ = 0;  // of the modules that ended
};

}  // namespace mbl
