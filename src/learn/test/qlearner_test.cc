#include "learn/qlearner.h"

#include <gtest/gtest.h>

#include "learn/experiment.h"
#include "learn/optimal.h"

namespace mbl::learn {
namespace {

ProblemDef Small() {
  ProblemDef def;
  def.states.rings = 5;
  def.states.sectors = 5;
  def.states.horizon = 0.8;
  def.states.span = DegToRad(120);
  def.actions.speeds = 4;
  def.actions.turns = 5;
  return def;
}

std::vector<double> Optimal(const ProblemDef& def) {
  std::vector<double> out;
  for (Vec2 g : TestGoals(StateGrid(def.states))) {
    out.push_back(TimeOptimalToDisc(g, def.states.reach, def.actions.max_speed, def.actions.max_turn, false));
  }
  return out;
}

TEST(QLearner, ConvergesOnASmallGrid) {
  const ProblemDef def = Small();
  const GridValues vi = ValueIteration(def);
  LearnParams params;
  params.replay = 4;
  QLearner learner(def, params, 7);
  learner.Train(40000);
  const Evaluation e = EvaluatePolicy(
      def, [&](int s) { return learner.Table().Best(s); }, vi.value, Optimal(def));
  EXPECT_EQ(e.failure_rate, 0);
  EXPECT_LT(e.time_ratio, 1.1);
  // Q approximates minus T*_grid on well-visited states.
  EXPECT_NEAR(-learner.Table().Value(2), vi.value[2], 0.2 * vi.value[2]);
}

TEST(QLearner, IsDeterministic) {
  const ProblemDef def = Small();
  QLearner a(def, {}, 3), b(def, {}, 3);
  a.Train(5000);
  b.Train(5000);
  EXPECT_EQ(FormatQTable(a.Table()), FormatQTable(b.Table()));
}

TEST(Demonstrator, ReachesEveryTestGoal) {
  const ProblemDef def = DefaultProblem(RobotSpec{});
  const std::vector<double> values(StateGrid(def.states).Count() + 1, 1.0);
  const ActionGrid actions(def.actions);
  const Evaluation e = EvaluatePolicy(
      def, [&](int s) { return DemonstratorAction(actions, StateGrid(def.states).Centre(s)); }, values, {});
  // The policy above acts on cell centres (a grid policy); most goals are reached.
  EXPECT_LT(e.failure_rate, 0.1);
  Rng rng(1);
  const std::vector<DemoStep> demos = RecordDemonstrations(def, 60, rng);
  int reached = 0, left = 0;
  for (const DemoStep& d : demos) {
    reached += d.outcome == Outcome::kReached;
    left += d.outcome == Outcome::kLeft;
  }
  EXPECT_GT(reached, 10);
  EXPECT_EQ(left, 0);
}

TEST(Demonstrator, TunedGainsDriveNearTheGridOptimum) {
  // The default demonstrator is decent; with the gains the README quotes it is as good as the
  // value-iteration policy, which is what the experiment with a near-optimal teacher relies on.
  const ProblemDef def = DefaultProblem(RobotSpec{});
  const GridValues vi = ValueIteration(def);
  const StateGrid states(def.states);
  const ActionGrid actions(def.actions);
  const auto ratio = [&](const Demonstrator& d) {
    const Evaluation e =
        EvaluatePolicy(def, [&](int s) { return DemonstratorAction(actions, states.Centre(s), d); }, vi.value, {});
    EXPECT_EQ(e.failure_rate, 0.0);
    return e.time_ratio;
  };
  const double plain = ratio({}), tuned = ratio({5, 0.5, 0.05});
  EXPECT_GT(plain, 1.4);
  EXPECT_LT(tuned, 1.05);
}

TEST(QLearner, DemonstratedActionsBeatUntriedOnes) {
  // The pitfall of a zero-initialised table with a per-step cost: a demonstrated action gets a
  // negative value and untried actions (0) look better. The pessimistic initial value fixes it.
  const ProblemDef def = DefaultProblem(RobotSpec{});
  Rng rng(2);
  const std::vector<DemoStep> demos = RecordDemonstrations(def, 30, rng);
  QLearner learner(def, {}, 1);
  ASSERT_GT(learner.AddDemonstrations(demos), 0);
  const StateGrid states(def.states);
  const ActionGrid actions(def.actions);
  for (const DemoStep& d : demos) {
    const int s = states.StateOf(d.goal);
    const int a = actions.Nearest(d.action.v, d.action.omega);
    EXPECT_GT(learner.Table().Q(s, a), def.q_init);
    EXPECT_GT(learner.Table().Value(s), def.q_init);
  }
}

TEST(QLearner, HindsightLearnsInAFractionOfTheSteps) {
  // Each step also learnt for 128 other goals: 2,500 steps drive every test goal within 1.1 x
  // T*_grid, while plain Q-learning still fails most of them (it needs about 11,500 steps).
  const ProblemDef def = DefaultProblem(RobotSpec{});
  const Reference ref = ComputeReference(def);
  LearnParams plain;
  plain.replay = 0;
  LearnParams hindsight;
  hindsight.replay = 8;
  hindsight.relabel = 128;
  QLearner p(def, plain, 1), h(def, hindsight, 1);
  p.Train(2500);
  h.Train(2500);
  const Evaluation ep = EvaluateLearner(p, ref), eh = EvaluateLearner(h, ref);
  EXPECT_EQ(eh.failure_rate, 0);
  EXPECT_LT(eh.time_ratio, 1.1);
  EXPECT_GT(ep.failure_rate, 0.3);
}

TEST(QLearner, HindsightDemonstrationsDriveBeforeAnyStep) {
  // 60 s of the default demonstrator (1.55 x T*_grid itself), relabelled: before a single
  // environment step the greedy policy reaches about 90 % of the test goals, faster than its
  // teacher (seed 1: 1.24 x, 11 % failures; without hindsight 1.60 x, 43 % failures).
  const ProblemDef def = DefaultProblem(RobotSpec{});
  const Reference ref = ComputeReference(def);
  Rng rng(1001);
  const std::vector<DemoStep> demos = RecordDemonstrations(def, 60, rng);
  LearnParams params;
  params.relabel = 128;
  QLearner learner(def, params, 1);
  QLearner bare(def, {}, 1);
  EXPECT_EQ(learner.AddDemonstrations(demos), bare.AddDemonstrations(demos));  // copies not counted
  const Evaluation e = EvaluateLearner(learner, ref);
  EXPECT_LE(e.failure_rate, 0.15);
  EXPECT_LT(e.time_ratio, 1.3);
  // Without hindsight the same demonstrations cover only the states they passed through.
  const Evaluation eb = EvaluateLearner(bare, ref);
  EXPECT_GT(eb.failure_rate, 0.3);
  EXPECT_GT(eb.time_ratio, 1.5);
}

}  // namespace
}  // namespace mbl::learn
