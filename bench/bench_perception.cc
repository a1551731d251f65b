// One perception update per 160x120 frame: edges + boundary, goal mask, map update (memory moved
// by odometry, camera and PSD fusion) and the derived arrays. Target: <= 100 us on one core.
#include <benchmark/benchmark.h>

#include <opencv2/core.hpp>

#include "perception/perception.h"
#include "perception/test/synthetic_camera.h"

namespace mbl {
namespace {

// A corridor with a side opening on the left, a red can ahead.
test::SynthScene Corridor() {
  test::SynthScene scene;
  scene.walls = {{{0.2, -0.3}, {3.0, -0.3}}, {{0.2, 0.3}, {0.9, 0.3}}, {{1.4, 0.3}, {3.0, 0.3}},
                 {{0.9, 0.3}, {0.9, 1.5}},   {{1.4, 0.3}, {1.4, 1.5}}, {{3.0, -0.3}, {3.0, 0.3}}};
  scene.cans = {{{1.6, -0.1}}};
  return scene;
}

// Odometry alternating between two nearby poses, so every update moves the memory.
Pose2 Odometry(int64_t k) { return {0.01 * static_cast<double>(k % 2), 0, DegToRad(static_cast<double>(k % 2))}; }

void BM_PerceptionUpdate(benchmark::State& state) {
  cv::setNumThreads(1);
  const RobotSpec spec = test::TestRobot();
  SensorData data = test::Sense(Corridor(), spec, {});
  Perception perception(spec);
  int64_t k = 0;
  for (auto _ : state) {
    data.odometry = Odometry(k++);
    perception.Update(data);
    benchmark::DoNotOptimize(perception.Map().AccessibleMm().data());
  }
}
BENCHMARK(BM_PerceptionUpdate)->Unit(benchmark::kMicrosecond);

void BM_Vision(benchmark::State& state) {
  cv::setNumThreads(1);
  const RobotSpec spec = test::TestRobot();
  const SensorData data = test::Sense(Corridor(), spec, {});
  Vision vision(*spec.camera);
  for (auto _ : state) {
    vision.Process(*data.camera);
    benchmark::DoNotOptimize(vision.Rays().data());
  }
}
BENCHMARK(BM_Vision)->Unit(benchmark::kMicrosecond);

void BM_MapUpdate(benchmark::State& state) {
  const RobotSpec spec = test::TestRobot();
  const SensorData data = test::Sense(Corridor(), spec, {});
  Vision vision(*spec.camera);
  vision.Process(*data.camera);
  const std::vector<FloorRay> rays(vision.Rays().begin(), vision.Rays().end());
  const PsdRay psd[] = {{{0.06, 0.02}, 0, 2.0, 2.0},
                        {{0.056, 0.045}, DegToRad(90), 0.25, 2.0},
                        {{0.056, -0.045}, DegToRad(-90), 0.25, 2.0}};
  SpatialMap map;
  int64_t k = 0;
  for (auto _ : state) {
    map.Update(Odometry(k++), rays, psd);
    benchmark::DoNotOptimize(map.AccessibleMm().data());
  }
}
BENCHMARK(BM_MapUpdate)->Unit(benchmark::kMicrosecond);

// Memory only (no new frame): what the map costs on the ticks between camera frames.
void BM_MapMoveOnly(benchmark::State& state) {
  const RobotSpec spec = test::TestRobot();
  const SensorData data = test::Sense(Corridor(), spec, {});
  Vision vision(*spec.camera);
  vision.Process(*data.camera);
  SpatialMap map;
  map.Update({}, vision.Rays(), {});
  int64_t k = 0;
  for (auto _ : state) {
    map.Update(Odometry(k++), {}, {});
    benchmark::DoNotOptimize(map.AccessibleMm().data());
  }
}
BENCHMARK(BM_MapMoveOnly)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace mbl
