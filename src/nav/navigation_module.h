#pragma once
// NavigationModule: the navigation goal-module (application A1). Each tick: perception ->
// monitors -> selection -> action -> driver, and a status for the planner. Success comes from
// the robot's own perception (GOAL_REACHED), never from ground truth.
#include <iosfwd>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "core/rng.h"
#include "core/rule.h"
#include "core/selector.h"
#include "nav/driver.h"
#include "nav/localizer.h"
#include "nav/nav_actions.h"
#include "nav/nav_config.h"
#include "nav/nav_monitors.h"
#include "nav/nav_state.h"
#include "nav/progress_watch.h"
#include "perception/perception.h"
#include "run/goal_module.h"
#include "run/rule_engine.h"

namespace mbl {

/// What the module looks for.
struct NavGoal {
  enum class Kind : uint8_t {
    kRedGoal,  ///< the red goal object, found by vision
    kPoint,    ///< a point in the odometry frame (e.g. the start), known from odometry
  };
  Kind kind = Kind::kRedGoal;
  Vec2 point;          ///< m, odometry frame (kPoint)
  double reach = 0.3;  ///< m, a point goal is reached within this
};

/// The navigation vocabulary: NavigationMonitors() and NavigationActions().
Vocabulary NavigationVocabulary();

/// Updates what the robot knows of its end goal (NavState::goal_seen_*, end_goal_reached) from
/// its own perception (the red goal) or odometry (a point goal). Every controller uses this.
void UpdateEndGoal(NavState& state, const Perception& perception, const NavGoal& goal, const NavConfig& config,
                   bool new_frame);

class NavigationModule final : public GoalModule {
 public:
  /// `table` must have been validated against NavigationVocabulary() (the monitors it defines
  /// itself are evaluated after the built-in ones). `rng` is the run's one
  /// generator (selection and random actions); it must outlive the module.
  /// `memory`: what modules before it knew (the explorer's map, the belief's correction); it
  /// starts from there.
  NavigationModule(std::string name, const RobotSpec& robot, const RuleTable& table, const NavConfig& config,
                   NavGoal goal, Rng& rng, std::unique_ptr<Driver> driver = nullptr,
                   const WorldMemory* memory = nullptr);

  const std::string& Name() const override { return name_; }
  Command Tick(const SensorData& data) override;
  ModuleStatus Status() const override { return status_; }
  FailReason Reason() const override { return reason_; }
  void Abort() override;
  void Describe(record::Frame& frame) const override;
  /// The explorer's map and the belief's correction.
  void Remember(WorldMemory& memory) const override;

  const NavState& State() const { return state_; }
  const Decision& LastDecision() const { return engine_.LastDecision(); }
  const Selector& GetSelector() const { return engine_.GetSelector(); }
  int64_t Decisions() const override { return decisions_; }
  std::optional<Pose2> Belief() const override { return state_.odometry; }
  const Localizer& Localization() const { return localizer_; }

  // Live control (the operator console). None of these is used by a plain run.
  /// Replaces the rule table (validated against NavigationVocabulary()); the next tick selects
  /// with it. The last decision is cleared (its rule indices belonged to the old table).
  bool SetTable(const RuleTable& table) override;
  /// false: rules are evaluated and shown (LastDecision) but their actions are not executed
  /// (pause, manual mode); the driver keeps pursuing the current interim goal. Default true.
  void SetExecute(bool execute) { execute_ = execute; }
  bool Executes() const { return execute_; }
  /// While not executing: the next tick executes its decision once (the console's step).
  void ExecuteNextDecision() { execute_once_ = true; }
  /// Performs an action (a NavAction id) now, as a rule that fired would (interim goal /
  /// camera command). Returns whether it took effect.
  bool PerformAction(int action);
  /// Manual driving: when set, Tick returns this (v, omega) instead of the driver's command and
  /// the progress watch is off; the camera command stays the module's. nullopt: the driver.
  void SetManualCommand(std::optional<Command> command) { manual_ = command; }

 private:
  void UpdateState(const SensorData& data);

  std::string name_;
  NavConfig config_;
  NavGoal goal_;
  Rng& rng_;
  Perception perception_;
  Localizer localizer_;
  RuleEngine<NavContext> engine_;  // monitors, the table's own, selection: as any module's
  std::unique_ptr<Driver> driver_;
  NavState state_;
  ModuleStatus status_ = ModuleStatus::kRunning;
  FailReason reason_ = FailReason::kNone;
  ProgressWatch progress_;
  bool started_ = false;
  bool action_effect_ = false;
  int64_t decisions_ = 0;
  bool execute_ = true;
  bool execute_once_ = false;
  std::optional<Command> manual_;
};

}  // namespace mbl
