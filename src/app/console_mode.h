#pragma once
// The live console's run mode, one state machine:
//
//   live ⇄ paused, live ⇄ manual, paused → manual, manual → paused   (how the robot is driven)
//   any of those → frozen → back to it                               (the simulation stops)
//   any of those → finished (the goal-module ended) → reset → back to it
//
// live: the rules drive; paused: the rules are evaluated and shown, not executed (step executes
// one decision); manual: the operator drives or performs actions; frozen: nothing ticks;
// finished: nothing ticks until a reset. A transition that is not allowed throws
// std::invalid_argument with the reason, which the console echoes.
#include <cstdint>
#include <stdexcept>

namespace mbl::app {

enum class RunMode : uint8_t { kLive, kPaused, kManual, kFrozen, kFinished };

inline const char* RunModeName(RunMode m) {
  switch (m) {
    case RunMode::kLive: return "live";
    case RunMode::kPaused: return "paused";
    case RunMode::kManual: return "manual";
    case RunMode::kFrozen: return "frozen";
    case RunMode::kFinished: return "finished";
  }
  return "?";
}

class ModeMachine {
 public:
  RunMode Mode() const { return mode_; }
  /// How the robot is driven (live, paused or manual), also while frozen or finished.
  RunMode Driving() const { return driving_; }
  bool Ticks() const { return mode_ != RunMode::kFrozen && mode_ != RunMode::kFinished; }
  /// The rules' actions are executed (otherwise only evaluated and shown).
  bool Executes() const { return driving_ == RunMode::kLive; }
  bool Manual() const { return driving_ == RunMode::kManual; }
  bool Paused() const { return driving_ == RunMode::kPaused; }
  bool Frozen() const { return mode_ == RunMode::kFrozen; }
  bool Finished() const { return mode_ == RunMode::kFinished; }

  void SetManual(bool on) { Drive(on ? RunMode::kManual : (driving_ == RunMode::kManual ? RunMode::kLive : driving_)); }
  void SetPaused(bool on) { Drive(on ? RunMode::kPaused : (driving_ == RunMode::kPaused ? RunMode::kLive : driving_)); }
  void SetFrozen(bool on) {
    if (mode_ == RunMode::kFinished) throw std::invalid_argument("the run has finished: reset to run again");
    mode_ = on ? RunMode::kFrozen : driving_;
  }
  /// A step executes one decision while paused.
  void CheckStep() const {
    if (mode_ == RunMode::kFrozen) throw std::invalid_argument("frozen: freeze off first");
    if (mode_ == RunMode::kFinished) throw std::invalid_argument("the run has finished: reset to run again");
    if (driving_ != RunMode::kPaused) throw std::invalid_argument("step works while paused (pause on first)");
  }
  void Finish() { mode_ = RunMode::kFinished; }
  /// A new run: as it was driven before; a frozen console stays frozen.
  void Reset() {
    if (mode_ == RunMode::kFinished) mode_ = driving_;
  }

 private:
  void Drive(RunMode driving) {
    driving_ = driving;
    if (Ticks()) mode_ = driving;
  }

  RunMode mode_ = RunMode::kLive;
  RunMode driving_ = RunMode::kLive;
};

}  // namespace mbl::app
