// The dissertation's overnight training (8 hours of simulated driving) in the kinematic mode.
// Issue target: <= 2 s of wall time on one core. Run:
//   build/release/bench/mbl_bench_learn --benchmark_repetitions=5
// Counters: steps (environment steps in 8 h), steps_per_s. The hindsight configuration (relabel
// 128) is here for its cost per step: it reaches 1.1 x T*_grid in about 1,100 steps (5 minutes
// simulated), so 8 hours of it are never needed.
#include <benchmark/benchmark.h>

#include "learn/qlearner.h"
#include "robot/robot_spec.h"

namespace mbl::learn {
namespace {

void BM_Learn8SimHours(benchmark::State& state) {
  const ProblemDef def = DefaultProblem(RobotSpec{});
  LearnParams params;
  params.replay = static_cast<int>(state.range(0));
  params.dyna = static_cast<int>(state.range(1));
  params.relabel = static_cast<int>(state.range(2));
  int64_t steps = 0;
  for (auto _ : state) {
    QLearner learner(def, params, 1);
    learner.LimitSimSeconds(8 * 3600);
    learner.Train(1'000'000'000);
    steps = learner.Steps();
    benchmark::DoNotOptimize(learner.Table().Q(0, 0));
  }
  state.counters["steps"] = static_cast<double>(steps);
  state.counters["steps_per_s"] =
      benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kIsIterationInvariantRate);
}
// Args: replayed transitions per step, Dyna updates per step, hindsight goals per step.
BENCHMARK(BM_Learn8SimHours)
    ->Args({0, 0, 0})
    ->Args({8, 0, 0})
    ->Args({8, 8, 0})
    ->Args({8, 0, 128})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace
}  // namespace mbl::learn
