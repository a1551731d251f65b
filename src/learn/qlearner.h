#pragma once
// QLearner: tabular Q-learning of point-to-point driving in the kinematic mode (dissertation
// 2.4.8 and 3.2). The LEARN action picks a random state as the interim goal and the robot drives
// until it reaches it, loses it or runs out of steps. Reward: minus the time of each step, minus
// a penalty for leaving the grid; undiscounted, so -Q is the expected time to the goal.
// Exploration (3.2.1): with probability epsilon (decaying) one of, each with probability 1/3:
// an action next to the current best; the best action of the best neighbouring state; a
// uniformly random action. Experience replay, Dyna-style planning and demonstrations (kept in
// their own replay buffer, never evicted) speed it up, and so does hindsight relabelling: the
// robot's motion does not depend on where the goal is, so each step it drives (or is shown) is
// also learnt as the step it would have been for `relabel` other goals, one per random cell
// (hindsight experience replay, Andrychowicz et al. 2017). Deterministic: one seeded Rng, no clock.
#include <cstdint>
#include <functional>
#include <vector>

#include "core/rng.h"
#include "learn/demo.h"
#include "learn/grid.h"
#include "learn/qtable.h"

namespace mbl::learn {

struct LearnParams {
  double alpha_min = 0.1;              ///< learning rate floor; alpha = max(alpha_min, 1 / visits)
  double epsilon_start = 1.0;          ///< exploration probability at step 0 (LEARN: maximal)
  double epsilon_min = 0.1;            ///< ... decaying as epsilon_start / (1 + steps / epsilon_steps)
  double epsilon_steps = 20000;        ///< steps
  bool intensive = true;               ///< 3.2.1 three-way exploration (false: uniform random only)
  bool progressive = false;            ///< LEARN goals from the inner rings first, all by progressive_steps
  int64_t progressive_steps = 100000;  ///< steps
  int max_episode_steps = 60;          ///< steps per goal before LEARN picks a new one
  int replay = 0;                      ///< replayed transitions per environment step
  int replay_capacity = 200000;        ///< transitions
  double demo_fraction = 0.25;         ///< share of replayed transitions drawn from demonstrations
  int demo_passes = 20;                ///< backward sweeps over the demonstrations before learning
  int dyna = 0;                        ///< Dyna planning updates per step (last observed outcome)
  bool replay_backwards = true;        ///< with replay: also sweep each finished episode once, last step first
  int relabel = 0;                     ///< hindsight goals per full-length step, own and demonstrated (0: none)
};

/// One transition in grid terms.
struct Transition {
  int32_t s = 0, a = 0, next = 0;  ///< next: a state, terminal, or -1 when the goal left
  float cost = 0;                  ///< s, time (+ leave penalty)
  bool done = false;               ///< terminal or left: no bootstrap
};

struct Evaluation {
  double time_ratio = 0;     ///< sum of greedy times / sum of T*_grid over the reached test goals
  double failure_rate = 0;   ///< test goals not reached (left, or no arrival within the step cap)
  double mean_time = 0;      ///< s, over the reached test goals
  double mean_optimal = 0;   ///< s, continuous T* (to the reach disc) over the same goals
  double mean_rotation = 0;  ///< rad, total |heading change| per reached goal (unwanted turning)
};

/// The fixed test goals: the centre of every cell.
std::vector<Vec2> TestGoals(const StateGrid& states);

/// Drives `policy` (state -> action) from each test goal; `grid_values` (T*_grid per state) and
/// `optimal` (T* per test goal) give the ratios.
Evaluation EvaluatePolicy(const ProblemDef& def, const std::function<int(int)>& policy,
                          const std::vector<double>& grid_values, const std::vector<double>& optimal);

class QLearner {
 public:
  QLearner(const ProblemDef& def, const LearnParams& params, uint64_t seed);
  /// Adds demonstrations (to the demo buffer, with their hindsight copies when params.relabel > 0)
  /// and runs params.demo_passes sweeps over them. Returns the number of demonstrated transitions
  /// used (steps outside the grid are dropped; hindsight copies are not counted).
  int AddDemonstrations(const std::vector<DemoStep>& demos);
  /// Runs environment steps until `steps` in total; `every` > 0 calls `on_progress` every that
  /// many steps.
  void Train(int64_t steps, int64_t every = 0, const std::function<void(const QLearner&)>& on_progress = {});
  /// Learning from steps taken elsewhere (the simulator, dissertation 3.2): BeginEpisode when a
  /// new goal is set, Explore for the action to take in state `s`, Experience once the action's
  /// duration is over (or the goal was reached). Experience learns exactly as Train does and
  /// returns true when the episode is over (reached, left, or max_episode_steps).
  void BeginEpisode();
  int Explore(int s) { return Select(s); }
  bool Experience(int s, int a, const StepResult& r);
  const StateGrid& States() const { return states_; }
  const ActionGrid& Actions() const { return actions_; }
  const ProblemDef& Def() const { return def_; }

  /// Also stop once this much simulated driving (s) is done.
  void LimitSimSeconds(double seconds) { sim_limit_ = seconds; }
  const QTable& Table() const { return table_; }
  QTable& Table() { return table_; }
  int64_t Steps() const { return steps_; }
  double SimSeconds() const { return sim_seconds_; }
  int64_t Episodes() const { return episodes_; }
  double Epsilon() const;

 private:
  void StartEpisode();
  int Select(int s);
  void Update(const Transition& t);
  Transition ToTransition(int s, int a, const StepResult& r) const;
  /// Learns params.relabel hindsight copies of a step of action `a` that moved the robot to
  /// `motion`, and appends them to `into`.
  void Relabel(int a, const Pose2& motion, std::vector<Transition>& into);
  void Remember(const Transition& t);  // into the own-experience ring

  ProblemDef def_;
  LearnParams params_;
  StateGrid states_;
  ActionGrid actions_;
  QTable table_;
  std::vector<uint32_t> visits_;  // per (s, a)
  Rng rng_;
  // Replay buffers: own experience (ring) and demonstrations (kept).
  std::vector<Transition> replay_;
  size_t replay_head_ = 0;
  std::vector<Transition> demos_;
  std::vector<Transition> episode_;    // the episode in progress (backward sweep at its end)
  std::vector<Transition> hindsight_;  // scratch: the latest step's relabelled copies
  // Dyna model: the last observed outcome per (s, a), and which pairs were observed.
  std::vector<Transition> model_;
  std::vector<int32_t> observed_;
  // The episode in progress.
  bool active_ = false;
  Vec2 goal_;
  int episode_steps_ = 0;
  int64_t steps_ = 0;
  int64_t episodes_ = 0;
  double sim_seconds_ = 0;
  double sim_limit_ = 1e300;
};

}  // namespace mbl::learn
