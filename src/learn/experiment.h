#pragma once
// Learning runs scored against the limits: the reference times (T*_grid by value iteration,
// T* continuous) over the fixed test goals, learning curves, and the steps a run needs to reach
// a target ratio. Used by `mbl learn` and `mbl learn experiment`.
#include <cstdint>
#include <vector>

#include "learn/optimal.h"
#include "learn/qlearner.h"

namespace mbl::learn {

struct Reference {
  GridValues grid;              ///< T*_grid per state
  std::vector<double> optimal;  ///< s, continuous T* (to the reach disc) per test goal
  Evaluation grid_policy;       ///< the value-iteration policy driven from the test goals
};
Reference ComputeReference(const ProblemDef& def);

struct CurvePoint {
  int64_t steps = 0;        ///< environment steps
  double sim_hours = 0;     ///< h of simulated driving
  double time_ratio = 0;    ///< greedy time / T*_grid over the reached test goals
  double failure_rate = 0;  ///< fraction of test goals not reached
};

/// Evaluates the learner's greedy policy.
Evaluation EvaluateLearner(const QLearner& learner, const Reference& ref);

/// Trains `learner` to `steps` (or its sim-time limit), evaluating every `every` steps (and at 0).
std::vector<CurvePoint> TrainWithCurve(QLearner& learner, const Reference& ref, int64_t steps, int64_t every,
                                       const std::function<void(const QLearner&, const CurvePoint&)>& on_point = {});

/// The steps of the first curve point at or below `ratio` with at most `max_failures` (a
/// fraction of the test goals; 0: none may fail); -1 when never.
int64_t StepsToReach(const std::vector<CurvePoint>& curve, double ratio, double max_failures = 0);

}  // namespace mbl::learn
