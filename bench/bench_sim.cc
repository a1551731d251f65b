// Simulator speed in the 16 x 16 maze japan-1982.maz: the real-time factor (simulated seconds
// per wall-clock second, counter "rtf") of physics + PSDs, and of physics + PSDs + the 160 x 120
// camera at 10 Hz, with a robot wandering the maze under a simple PSD reflex. Also the parts.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

#include "sim/camera.h"
#include "sim/noise.h"
#include "sim/scene_loader.h"
#include "sim/sim_robot.h"

namespace mbl {
namespace {

const WorldModel& Maze() {
  static const WorldModel world = LoadScene(std::string(MBL_THIRD_PARTY_DIR) + "/eyesim/japan-1982.maz");
  return world;
}

// A corridor-following wander: keep centred between the side walls; in front of a wall, turn
// towards the more open side until the way ahead is clear; when stuck on a corner (odometry says
// no progress), back off.
struct Wander {
  double turning = 0;  // rad/s while turning away from a wall
  int backing = 0;     // ticks left to back off
  int stalled = 0;     // ticks without progress
  Pose2 last;
  Command operator()(const SensorData& s) {
    auto range = [&](size_t k) { return std::min(s.psd[k].distance, 0.3); };
    const double moved = Norm(s.odometry.Position() - last.Position()) + std::abs(s.odometry.theta - last.theta);
    last = s.odometry;
    stalled = moved < 1e-3 ? stalled + 1 : 0;
    if (stalled > 10) backing = 15;
    if (backing > 0) {
      --backing;
      return {-0.2, 1.5, std::nullopt};
    }
    if (turning != 0 && s.psd[0].distance > 0.3) turning = 0;
    if (turning == 0 && s.psd[0].distance < 0.15) turning = range(1) >= range(2) ? 2.5 : -2.5;
    if (turning != 0) return {0.0, turning, std::nullopt};
    return {0.5, std::clamp(6.0 * (range(1) - range(2)), -2.0, 2.0), std::nullopt};
  }
};

void RunRobot(benchmark::State& state, bool camera) {
  SimRobotOptions opt;
  opt.render_camera = camera;
  SimRobot robot(Maze(), opt);
  SensorData s = robot.Sense();
  Wander wander;
  const double control = opt.control_period;
  double simulated = 0;
  for (auto _ : state) {
    for (int k = 0; k < 50; ++k) {  // 1 s of simulated time
      robot.Act(wander(s));
      s = robot.Sense();
      benchmark::DoNotOptimize(s);
    }
    simulated += 50 * control;
  }
  state.counters["rtf"] = benchmark::Counter(simulated, benchmark::Counter::kIsRate);
  state.counters["collisions"] = static_cast<double>(robot.Sim().Collisions().Total());
  state.counters["box2d_share"] =
      static_cast<double>(robot.Sim().Box2dSteps()) / static_cast<double>(robot.Sim().Steps());
}

void BM_SimPhysicsPsd(benchmark::State& state) { RunRobot(state, false); }
void BM_SimPhysicsPsdCamera(benchmark::State& state) { RunRobot(state, true); }
BENCHMARK(BM_SimPhysicsPsd)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_SimPhysicsPsdCamera)->Unit(benchmark::kMicrosecond);

void BM_PhysicsStep(benchmark::State& state) {
  Simulation sim(Maze(), 0);
  sim.SetDrive(0.3, 0.5);
  for (auto _ : state) sim.Step();
}
BENCHMARK(BM_PhysicsStep);

void BM_PsdRay(benchmark::State& state) {
  const WorldModel& w = Maze();
  const RayCaster caster(w.walls);
  double a = 0;
  for (auto _ : state) {
    a += 0.37;
    benchmark::DoNotOptimize(caster.Distance(w.start.Position(), {std::cos(a), std::sin(a)}, 2.0, 0.05, {}));
  }
}
BENCHMARK(BM_PsdRay);

void BM_CameraFrame(benchmark::State& state, bool lit) {
  const WorldModel& w = Maze();
  const RayCaster caster(w.walls);
  const CameraSpec cam = w.robot.camera.value_or(CameraSpec{});
  CameraRenderer renderer(cam);
  if (lit) renderer.SetLighting(RealisticNoise().camera.lighting, RealisticNoise().camera.light_spacing);
  Image im;
  double a = 0;
  for (auto _ : state) {
    a += 0.37;
    renderer.Render(caster, w.objects, ViewFromRobot(cam, {w.start.x, w.start.y, a}, 0, cam.tilt), w.floor_colour, im);
    benchmark::DoNotOptimize(im.rgb.data());
  }
}
BENCHMARK_CAPTURE(BM_CameraFrame, even_light, false)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_CameraFrame, realistic_light, true)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace mbl
