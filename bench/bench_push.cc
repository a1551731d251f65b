// A2's goal-module at --speed max (issue target: a 10-minute push run in under 2 s of wall time).
// naive_room: the naive table in the open room never gets the box in and runs the full 600 s,
// pushing and chasing the box all along (contacts every step: the dearest physics);
// push_scenes: push.mbt on each of the eight push scenes (seed 1) to its end; rtf tells what ten
// simulated minutes of such running cost.
#include <benchmark/benchmark.h>

#include <filesystem>

#include "app/run_scene.h"
#include "app/scene_args.h"

namespace mbl {
namespace {

WorldModel Scene(const std::string& name) {
  app::SceneArgs args;
  args.scene = std::string(MBL_SOURCE_DIR) + "/worlds/push/" + name;
  return app::LoadScene(args);
}

void BM_PushRun10MinNaive(benchmark::State& state) {
  const WorldModel world = Scene("room-open.sim");
  app::RunOptions options;
  options.module = "push_box";
  options.rules = std::string(MBL_SOURCE_DIR) + "/tables/push-naive.mbt";
  options.time_limit = 600;
  double sim_time = 0;
  for (auto _ : state) {
    const app::RunResult r = app::RunScene(world, options);
    if (r.sim_time < 599) state.SkipWithError("the run ended before 600 s");
    sim_time += r.sim_time;
  }
  state.counters["rtf"] = benchmark::Counter(sim_time, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_PushRun10MinNaive)
    ->Name("BM_PushRun10Min/naive_room")
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1)
    ->UseRealTime();

void BM_PushScenes(benchmark::State& state) {
  std::vector<WorldModel> worlds;
  for (const auto& entry : std::filesystem::directory_iterator(std::string(MBL_SOURCE_DIR) + "/worlds/push"))
    if (entry.path().extension() == ".sim") worlds.push_back(Scene(entry.path().filename().string()));
  app::RunOptions options;
  options.module = "push_box";
  options.time_limit = 600;
  double sim_time = 0;
  for (auto _ : state) {
    for (const WorldModel& w : worlds) sim_time += app::RunScene(w, options).sim_time;
  }
  state.counters["rtf"] = benchmark::Counter(sim_time, benchmark::Counter::kIsRate);
  state.counters["sim_s"] = sim_time / static_cast<double>(state.iterations());
}
BENCHMARK(BM_PushScenes)
    ->Name("BM_PushRun10Min/push_scenes")
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1)
    ->UseRealTime();

}  // namespace
}  // namespace mbl
