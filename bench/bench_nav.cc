// The navigation goal-module's wall time for 15 simulated minutes at --speed max: the whole
// control loop (physics, PSDs, camera rendering at 10 Hz, vision, the map, monitors, rule
// selection, driver) at 50 Hz, in the 16 x 16 micromouse maze 50.txt with its can taken away,
// so the robot explores for the full time whatever it does (with the can, whether seed 1 finds
// it within 900 s changes with the table: it did in 594 s for a while). Counter "rtf": simulated
// seconds per wall second. (Process start-up, about 0.02 s, comes on top for `mbl run`.)
#include <benchmark/benchmark.h>

#include <string>
#include <vector>

#include "app/run_scene.h"
#include "sim/scene_loader.h"

namespace mbl {
namespace {

void BM_NavigationRun15Min(benchmark::State& state, const char* driver, double camera_latency) {
  WorldModel world = LoadScene(std::string(MBL_THIRD_PARTY_DIR) + "/micromouse/50.txt");
  std::erase_if(world.objects, [](const WorldObject& o) { return o.kind == ObjectKind::kCan; });
  world.goals.clear();
  app::RunOptions options;
  options.seed = 1;
  options.driver = driver;
  options.camera_latency = camera_latency;
  options.time_limit = 900;
  double sim_time = 0;
  for (auto _ : state) {
    const app::RunResult result = app::RunScene(world, options);
    sim_time += result.sim_time;
    if (result.sim_time < 900) state.SkipWithError("the run ended before 900 s");
    benchmark::DoNotOptimize(result.path_length);
  }
  state.counters["rtf"] = benchmark::Counter(sim_time, benchmark::Counter::kIsRate);
}
// learned: the default driver (tables/driver.q); cautious: rotate, then go. latency_Nms: camera
// frames arrive N ms after they were taken (--camera-latency), so each renders on a second core.
BENCHMARK_CAPTURE(BM_NavigationRun15Min, learned, "learned", 0.0)->Unit(benchmark::kMillisecond)->Iterations(1)->UseRealTime();
BENCHMARK_CAPTURE(BM_NavigationRun15Min, cautious, "cautious", 0.0)->Unit(benchmark::kMillisecond)->Iterations(1)->UseRealTime();
BENCHMARK_CAPTURE(BM_NavigationRun15Min, learned_latency_20ms, "learned", 0.02)
    ->Unit(benchmark::kMillisecond)->Iterations(1)->UseRealTime();
BENCHMARK_CAPTURE(BM_NavigationRun15Min, learned_latency_40ms, "learned", 0.04)
    ->Unit(benchmark::kMillisecond)->Iterations(1)->UseRealTime();
BENCHMARK_CAPTURE(BM_NavigationRun15Min, learned_latency_80ms, "learned", 0.08)
    ->Unit(benchmark::kMillisecond)->Iterations(1)->UseRealTime();

}  // namespace
}  // namespace mbl
