// The navigation goal-module's wall time for 15 simulated minutes at --speed max: the whole
// control loop (physics, PSDs, camera rendering at 10 Hz, vision, the map, monitors, rule
// selection, driver) at 50 Hz, in the 16 x 16 micromouse maze 50.txt with its can taken away,
// so the robot explores for the full time whatever it does (with the can, whether seed 1 finds
// it within 900 s changes with the table: it did in 594 s for a while). Counter "rtf": simulated
// seconds per wall second. (Process start-up, about 0.02 s, comes on top for `mbl run`.)
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "app/record_run.h"
#include "app/run_scene.h"
#include "sim/scene_loader.h"

namespace mbl {
namespace {

WorldModel NoGoal50() {
  WorldModel world = LoadScene(std::string(MBL_THIRD_PARTY_DIR) + "/micromouse/50.txt");
  std::erase_if(world.objects, [](const WorldObject& o) { return o.kind == ObjectKind::kCan; });
  world.goals.clear();
  return world;
}

void BM_NavigationRun15Min(benchmark::State& state, const char* driver, double camera_latency,
                           const char* noise = "ideal", bool correct_drift = true) {
  const WorldModel world = NoGoal50();
  app::RunOptions options;
  options.seed = 1;
  options.driver = driver;
  options.camera_latency = camera_latency;
  options.noise = noise;
  options.correct_drift = correct_drift;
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
BENCHMARK_CAPTURE(BM_NavigationRun15Min, learned, "learned", 0.0)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_NavigationRun15Min, cautious, "cautious", 0.0)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1)
    ->UseRealTime();
// What the sensor and actuator model costs (camera noise on every frame, PSD and wheel draws), and
// what the Localizer does (_uncorrected: without it).
BENCHMARK_CAPTURE(BM_NavigationRun15Min, learned_realistic, "learned", 0.0, "realistic")
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_NavigationRun15Min, learned_realistic_uncorrected, "learned", 0.0, "realistic", false)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_NavigationRun15Min, learned_uncorrected, "learned", 0.0, "ideal", false)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_NavigationRun15Min, learned_latency_20ms, "learned", 0.02)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_NavigationRun15Min, learned_latency_40ms, "learned", 0.04)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_NavigationRun15Min, learned_latency_80ms, "learned", 0.08)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1)
    ->UseRealTime();

// What --record costs: the same run plain and recorded (every tick's frame and map, the camera
// and edge images), with the other core free or busy (a spinning thread, as when two runs share
// the machine: then the writer thread's work adds to the wall time). Process CPU time is
// reported as well (the writer thread's included).
void BM_RecordCost15Min(benchmark::State& state, bool record, bool busy,
                        record::CameraFormat camera = record::CameraFormat::kView, bool observed = false) {
  const WorldModel world = NoGoal50();
  app::RunOptions options;
  options.seed = 1;
  options.time_limit = 900;
  std::atomic<bool> stop{false};
  std::thread spinner;
  if (busy) {
    spinner = std::thread([&stop] {
      volatile uint64_t n = 0;
      while (!stop.load(std::memory_order_relaxed)) n = n + 1;
    });
  }
  const std::string path =
      (std::filesystem::temp_directory_path() / ("mbl-bench-" + std::to_string(getpid()) + ".mcap")).string();
  uint64_t bytes = 0;
  for (auto _ : state) {
    std::unique_ptr<app::RunRecorder> recorder;
    std::vector<FrameObserver> observers;
    if (record) {
      record::RecorderOptions recorder_options;
      recorder_options.camera = camera;
      recorder = std::make_unique<app::RunRecorder>(path, app::SceneArgs{}, world, options, recorder_options);
      observers.push_back(recorder->Observer());
    }
    if (observed) observers.push_back([](const record::Frame& f) { benchmark::DoNotOptimize(&f); });
    const app::RunResult result = app::RunScene(world, options, observers);
    if (recorder) recorder->Close();
    if (result.sim_time < 900) state.SkipWithError("the run ended before 900 s");
    if (record) bytes = std::filesystem::file_size(path);
  }
  stop = true;
  if (spinner.joinable()) spinner.join();
  std::filesystem::remove(path);
  state.counters["MB"] = static_cast<double>(bytes) / 1e6;
}
BENCHMARK_CAPTURE(BM_RecordCost15Min, plain, false, false)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1)
    ->UseRealTime()
    ->MeasureProcessCPUTime();
// The tick's capture alone (Runner::Capture, the goal-module's Describe), which any observer
// costs: a run with an observer that does nothing.
BENCHMARK_CAPTURE(BM_RecordCost15Min, observed, false, false, record::CameraFormat::kView, true)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1)
    ->UseRealTime()
    ->MeasureProcessCPUTime();
BENCHMARK_CAPTURE(BM_RecordCost15Min, recorded, true, false)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1)
    ->UseRealTime()
    ->MeasureProcessCPUTime();
BENCHMARK_CAPTURE(BM_RecordCost15Min, plain_busy, false, true)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1)
    ->UseRealTime()
    ->MeasureProcessCPUTime();
BENCHMARK_CAPTURE(BM_RecordCost15Min, recorded_busy, true, true)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1)
    ->UseRealTime()
    ->MeasureProcessCPUTime();
BENCHMARK_CAPTURE(BM_RecordCost15Min, recorded_render_camera, true, false, record::CameraFormat::kRender)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1)
    ->UseRealTime()
    ->MeasureProcessCPUTime();
BENCHMARK_CAPTURE(BM_RecordCost15Min, recorded_render_camera_busy, true, true, record::CameraFormat::kRender)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1)
    ->UseRealTime()
    ->MeasureProcessCPUTime();
BENCHMARK_CAPTURE(BM_RecordCost15Min, recorded_jpeg_camera, true, false, record::CameraFormat::kJpeg)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1)
    ->UseRealTime()
    ->MeasureProcessCPUTime();
BENCHMARK_CAPTURE(BM_RecordCost15Min, recorded_jpeg_camera_busy, true, true, record::CameraFormat::kJpeg)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1)
    ->UseRealTime()
    ->MeasureProcessCPUTime();
BENCHMARK_CAPTURE(BM_RecordCost15Min, recorded_raw_camera, true, false, record::CameraFormat::kRaw)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1)
    ->UseRealTime()
    ->MeasureProcessCPUTime();
BENCHMARK_CAPTURE(BM_RecordCost15Min, recorded_raw_camera_busy, true, true, record::CameraFormat::kRaw)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1)
    ->UseRealTime()
    ->MeasureProcessCPUTime();

}  // namespace
}  // namespace mbl
