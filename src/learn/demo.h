#pragma once
// Demonstrations: transitions recorded while someone drives towards a goal (the console's action
// pad later; here a scripted demonstrator), stored independent of any grid so a file can teach
// tables of other sizes.
//
// Demonstration file, version 1 (text, '#' comments, blank lines ignored):
//   mbl-demos 1
//   GX GY V OMEGA T NX NY OUTCOME
// one line per action: the goal relative to the robot before (GX, GY, m; x forward, y left),
// the command held (V m/s, OMEGA rad/s) for T s, the goal relative to the robot afterwards
// (NX, NY, m) and OUTCOME: `go` (still driving), `reached` (within reach; T is the time it took),
// `left` (the goal left the field of view) or `end` (the demonstration stopped there).
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "core/rng.h"
#include "learn/grid.h"
#include "learn/kinematics.h"

namespace mbl::learn {

struct DemoStep {
  Vec2 goal;        ///< m, robot frame, before the action
  Action action;    ///< the command held
  double time = 0;  ///< s
  Vec2 next;        ///< m, robot frame, after the action
  Outcome outcome = Outcome::kContinue;
  bool end = false;  ///< the demonstration stopped after this step (not terminal)
};

/// The scripted demonstrator: a proportional controller snapped to the action grid. It turns at
/// omega = gain * bearing and drives at v = max_speed * cos(bearing)^facing_power (0 when the
/// goal is behind), slowing in proportion within slow_distance of the goal. Decent, not optimal:
/// the defaults drive the test goals at 1.55 x T*_grid; tuned (gain 5, facing power 0.5, slow
/// distance 0.05 m) it reaches 1.02 x, as good as the value-iteration policy.
struct Demonstrator {
  double gain = 3;  ///< 1/s
  double facing_power = 2;
  double slow_distance = 0.4;  ///< m
};
int DemonstratorAction(const ActionGrid& actions, Vec2 goal, const Demonstrator& demonstrator = {});

/// Drives the demonstrator to random goals (uniform over the cells, then uniform in the cell)
/// for at least `seconds` of simulated time.
std::vector<DemoStep> RecordDemonstrations(const ProblemDef& def, double seconds, Rng& rng,
                                           const Demonstrator& demonstrator = {});

/// Turns an operator's driving into demonstration steps: one step per command held (at most the
/// problem's action duration), while driving towards a point goal. Call Observe every control
/// tick; a tick without a goal ends the open step (and the demonstration).
class DemoRecorder {
 public:
  explicit DemoRecorder(const ProblemDef& def) : def_(def), grid_(def.states) {}
  /// `goal`: the goal relative to the robot (m) while the operator drives towards one, else nullopt.
  void Observe(double time, std::optional<Vec2> goal, Action command);
  const std::vector<DemoStep>& Steps() const { return steps_; }
  /// The steps so far, handed over (the open step stays open).
  std::vector<DemoStep> Take() { return std::exchange(steps_, {}); }
  /// Drops the open step and the steps so far.
  void Clear() {
    open_.reset();
    steps_.clear();
  }

 private:
  struct Open {
    Vec2 goal;
    Action action;
    double start = 0;
  };
  ProblemDef def_;
  StateGrid grid_;
  std::optional<Open> open_;
  std::vector<DemoStep> steps_;
};

std::string FormatDemos(const std::vector<DemoStep>& steps);
/// InputError with file:line:column and what was expected.
std::vector<DemoStep> ParseDemos(std::string_view text, const std::string& filename);
std::vector<DemoStep> LoadDemos(const std::string& path);
void SaveDemos(const std::vector<DemoStep>& steps, const std::string& path);

}  // namespace mbl::learn
