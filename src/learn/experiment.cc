#include "learn/experiment.h"

namespace mbl::learn {

Reference ComputeReference(const ProblemDef& def) {
  Reference ref;
  ref.grid = ValueIteration(def);
  for (Vec2 g : TestGoals(StateGrid(def.states))) {
    ref.optimal.push_back(
        TimeOptimalToDisc(g, def.states.reach, def.actions.max_speed, def.actions.max_turn, def.actions.reverse));
  }
  ref.grid_policy = EvaluatePolicy(
      def, [&](int s) { return ref.grid.policy[s]; }, ref.grid.value, ref.optimal);
  return ref;
}

Evaluation EvaluateLearner(const QLearner& learner, const Reference& ref) {
  const QTable& t = learner.Table();
  return EvaluatePolicy(
      t.Def(), [&](int s) { return t.Best(s); }, ref.grid.value, ref.optimal);
}

std::vector<CurvePoint> TrainWithCurve(QLearner& learner, const Reference& ref, int64_t steps, int64_t every,
                                       const std::function<void(const QLearner&, const CurvePoint&)>& on_point) {
  std::vector<CurvePoint> curve;
  const auto point = [&](const QLearner& l) {
    const Evaluation e = EvaluateLearner(l, ref);
    curve.push_back({l.Steps(), l.SimSeconds() / 3600, e.time_ratio, e.failure_rate});
    if (on_point) on_point(l, curve.back());
  };
  point(learner);
  learner.Train(steps, every, point);
  if (curve.back().steps != learner.Steps()) point(learner);
  return curve;
}

int64_t StepsToReach(const std::vector<CurvePoint>& curve, double ratio, double max_failures) {
  for (const CurvePoint& p : curve) {
    if (p.failure_rate <= max_failures && p.time_ratio > 0 && p.time_ratio <= ratio) return p.steps;
  }
  return -1;
}

}  // namespace mbl::learn
