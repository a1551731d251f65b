#include "sim/sim_robot.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <tuple>
#include <vector>

#include "robot/camera_model.h"
#include "run/pacer.h"
#include "sim/test/sim_test_util.h"

namespace mbl {
namespace {

TEST(SimRobot, PsdsMeasureAnalyticDistances) {
  // Facing the +x wall of a 2 m room (faces at +-0.99) from (x, y) at heading theta.
  const WorldModel world = test::Room(1);
  for (double deg : {0.0, 15.0, -30.0}) {
    SimRobotOptions opt;
    opt.start = Pose2{0.2, -0.1, DegToRad(deg)};
    opt.render_camera = false;
    SimRobot robot(world, opt);
    const SensorData s = robot.Sense();
    ASSERT_EQ(s.psd.size(), 3u);
    const double th = DegToRad(deg), c = std::cos(th), sn = std::sin(th);
    // Front sensor at 0.09 m ahead looking along theta: to the face x = 0.99.
    const double fx = 0.2 + 0.09 * c;
    EXPECT_NEAR(s.psd[0].distance, (0.99 - fx) / c, 1e-6) << deg;
    // Left sensor at 0.09 m to the left, looking to theta + 90: to y = 0.99 (or x = -0.99).
    const double lx = 0.2 - 0.09 * sn, ly = -0.1 + 0.09 * c;
    const double to_y = (0.99 - ly) / c, to_x = sn > 0 ? (lx + 0.99) / sn : 1e9;
    EXPECT_NEAR(s.psd[1].distance, std::min(to_y, to_x), 1e-6) << deg;
    EXPECT_EQ(s.psd[0].time, 0);
  }
}

TEST(SimRobot, PsdRangeLimits) {
  const WorldModel world = test::Room(3);
  SimRobotOptions opt;
  opt.render_camera = false;
  SimRobot robot(world, opt);
  const SensorData s = robot.Sense();
  EXPECT_TRUE(std::isinf(s.psd[0].distance));   // 2.9 m: beyond 2 m
  opt.start = Pose2{2.99 - 0.09 - 0.02, 0, 0};  // the sensor 2 cm from the face
  SimRobot close(world, opt);
  EXPECT_EQ(close.Sense().psd[0].distance, 0.05);  // nearer than min_range
}

// Sensors fire on simulated time; a frame comes `latency` after it was taken, with its own time.
void ExpectSensorsOnSimulatedTime(double latency, int expected_frames) {
  SimRobotOptions options;
  options.camera_latency = latency;
  SimRobot robot(test::Room(2), options);
  int frames = 0;
  for (int k = 0; k <= 50; ++k) {
    const SensorData s = robot.Sense();
    EXPECT_DOUBLE_EQ(s.time, 0.02 * k);
    EXPECT_DOUBLE_EQ(s.psd[0].time, s.time);
    if (s.camera) {
      EXPECT_NEAR(s.camera->time, 0.1 * frames, 1e-12);      // when it was taken ...
      EXPECT_NEAR(s.time, s.camera->time + latency, 1e-12);  // ... and when it arrived
      if (latency == 0) {
        EXPECT_EQ(s.camera->time, s.time);  // exactly: in the packet of the tick it was taken
      }
      EXPECT_EQ(s.camera->index, static_cast<uint64_t>(frames));
      EXPECT_EQ(s.camera->image.width, 160);
      ++frames;
    }
    robot.Act({0.2, 0.5, std::nullopt});
  }
  EXPECT_EQ(frames, expected_frames);
}

TEST(SimRobot, SensorsFireOnSimulatedTime) {
  ExpectSensorsOnSimulatedTime(0, 11);  // t = 0, 0.1, ..., 1.0
}

TEST(SimRobot, ALateFrameArrivesItsLatencyAfterItWasTaken) {
  ExpectSensorsOnSimulatedTime(0.04, 10);  // taken at t = 0, 0.1, ..., 0.9 (1.0's arrives at 1.04)
}

// Under camera noise each frame carries its noise-free render and draws (what a recording
// keeps): the noise applied to the render is the image, for frames held while later ones come
// (a held render is never drawn over) and for late frames; without noise there is no render.
TEST(SimRobot, ANoisyFrameCarriesItsRenderAndDraws) {
  for (const double latency : {0.0, 0.04}) {
    SimRobotOptions options;
    options.camera_latency = latency;
    options.SetNoise(RealisticNoise());
    SimRobot robot(test::Room(2), options);
    const CameraNoiseModel model(options.camera_noise, 160, 120, CameraModel::FocalLength(*robot.Spec().camera));
    std::vector<CameraFrame> held;
    for (int k = 0; k < 100; ++k) {
      SensorData s = robot.Sense();
      if (s.camera) held.push_back(*s.camera);
      robot.Recycle(std::move(s));
      robot.Act({0.1, k < 50 ? 2.0 : 0.0, std::nullopt});
    }
    ASSERT_GE(held.size(), 19u);
    for (const CameraFrame& f : held) {
      ASSERT_TRUE(f.render && f.noise);
      Image noisy;
      model.Apply(*f.noise, *f.render, noisy);
      EXPECT_EQ(noisy, f.image) << "frame " << f.index << ", latency " << latency;
    }
    EXPECT_GT(held[3].noise->smear, 0) << "turning: blurred";
  }
  SimRobot ideal(test::Room(2));
  const SensorData s = ideal.Sense();
  ASSERT_TRUE(s.camera);
  EXPECT_FALSE(s.camera->render || s.camera->noise);
}

// A late frame shows the world as it was when taken: the same frame a camera without latency
// took then, bit for bit, whether it rendered in the background or at arrival.
TEST(SimRobot, ALateFrameShowsTheMomentItWasTaken) {
  SimRobotOptions in_background, at_arrival;
  in_background.camera_latency = at_arrival.camera_latency = 0.04;
  at_arrival.render_in_background = false;
  SimRobot now(test::Room(2)), late(test::Room(2), in_background), late_here(test::Room(2), at_arrival);
  std::vector<CameraFrame> taken, arrived, arrived_here;
  uint64_t hash_late = 0, hash_here = 0;
  for (int k = 0; k < 60; ++k) {
    const Command turn{0.15, k < 30 ? 1.0 : -1.0, DegToRad(k < 30 ? 40 : -40)};
    for (auto [robot, frames, hash] :
         {std::tuple{&now, &taken, static_cast<uint64_t*>(nullptr)}, std::tuple{&late, &arrived, &hash_late},
          std::tuple{&late_here, &arrived_here, &hash_here}}) {
      const SensorData s = robot->Sense();
      if (s.camera) frames->push_back(*s.camera);
      if (hash) *hash = HashSensorData(s, *hash);
      robot->Act(turn);
    }
  }
  ASSERT_EQ(taken.size(), 12u);
  ASSERT_EQ(arrived.size(), 12u);  // 1.16 s: the frame of 1.1 s has arrived
  for (size_t i = 0; i < taken.size(); ++i) EXPECT_EQ(arrived[i], taken[i]) << "frame " << i;
  EXPECT_EQ(arrived_here, arrived);
  EXPECT_EQ(hash_here, hash_late);
  EXPECT_NE(taken[3].image, taken[9].image);  // the robot turned: the frames differ
}

TEST(SimRobot, PanServoMovesAtItsSpeed) {
  SimRobot robot(test::Room(2));
  robot.Sense();
  robot.Act({0, 0, DegToRad(90)});
  SensorData s;
  for (int k = 0; k < 12; ++k) s = robot.Sense();  // 0.24 s at 180 deg/s
  EXPECT_NEAR(RadToDeg(s.camera_pan), 43.2, 1e-6);
  for (int k = 0; k < 20; ++k) s = robot.Sense();
  EXPECT_NEAR(RadToDeg(s.camera_pan), 90, 1e-9);
}

TEST(SimRobot, OdometryTracksTruthWithoutNoise) {
  SimRobotOptions opt;
  opt.render_camera = false;
  SimRobot robot(test::Room(3), opt);
  SensorData s;
  for (int k = 0; k < 250; ++k) {  // 5 s of arcs
    s = robot.Sense();
    robot.Act({0.3, k < 125 ? 0.8 : -0.5, std::nullopt});
  }
  const Pose2 truth = robot.TruePose();
  EXPECT_NEAR(s.odometry.x, truth.x, 0.005);
  EXPECT_NEAR(s.odometry.y, truth.y, 0.005);
  EXPECT_NEAR(WrapAngle(s.odometry.theta - truth.theta), 0, DegToRad(0.5));
  EXPECT_GT(Norm(truth.Position()), 0.5);
}

// One run's hash: PSD noise and encoder noise on, camera on, a can to push.
uint64_t RunHash(uint64_t seed, double speed, double seconds) {
  WorldModel world = test::Room(1);
  world.objects = {test::MakeObject(ObjectKind::kCan, {0.5, 0.02, 0})};
  SimRobotOptions opt;
  opt.seed = seed;
  opt.psd_noise.sigma = 0.01;
  opt.physics.wheels.encoder_noise = 0.02;
  SimRobot robot(world, opt);
  Pacer pacer(speed);
  uint64_t h = 0xcbf29ce484222325ull;
  while (true) {
    const SensorData s = robot.Sense();
    h = HashSensorData(s, h);
    if (s.time >= seconds) break;
    pacer.WaitUntil(s.time);
    robot.Act({0.4, s.time < 0.5 ? 0.5 : -0.5, s.time});
  }
  return h;
}

// The run's one generator: handed to the robot, its noise draws from it, so a run seeded once
// is one stream of draws (and the robot's own generator, seeded alike, gives the same run).
TEST(SimRobot, NoiseDrawsFromTheRunsGenerator) {
  const WorldModel world = test::Room(1);
  SimRobotOptions opt;
  opt.seed = 7;
  opt.psd_noise.sigma = 0.01;
  opt.physics.wheels.encoder_noise = 0.02;
  opt.render_camera = false;
  Rng rng(7);
  SimRobot shared(world, opt, rng);
  SimRobot own(world, opt);
  Rng untouched(7);
  for (int i = 0; i < 50; ++i) {
    shared.Act({0.3, 0.2, {}});
    own.Act({0.3, 0.2, {}});
    EXPECT_EQ(shared.Sense(), own.Sense());
  }
  EXPECT_NE(rng.Next(), untouched.Next());  // the robot drew from the run's generator
}

// A recycled packet's image buffer is drawn over for a later frame: every pixel, so frames are
// the same as with fresh buffers (here the buffer handed back is filled with junk first).
TEST(SimRobot, RecycledImageBuffersGiveTheSameFrames) {
  WorldModel world = test::Room(1);
  world.objects = {test::MakeObject(ObjectKind::kCan, {0.5, 0.02, 0})};
  SimRobot fresh(world), recycling(world);
  int frames = 0;
  for (int k = 0; k < 50; ++k) {
    SensorData a = fresh.Sense(), b = recycling.Sense();
    ASSERT_EQ(a, b) << "tick " << k;
    frames += a.camera.has_value();
    if (b.camera) std::fill(b.camera->image.rgb.begin(), b.camera->image.rgb.end(), uint8_t{0xab});
    recycling.Recycle(std::move(b));
    const Command turn{0.2, 0.6, k * 0.02};
    fresh.Act(turn);
    recycling.Act(turn);
  }
  EXPECT_GE(frames, 4);
}

TEST(SimRobot, DeterministicForASeed) {
  EXPECT_EQ(RunHash(11, HUGE_VAL, 2), RunHash(11, HUGE_VAL, 2));
  EXPECT_NE(RunHash(11, HUGE_VAL, 2), RunHash(12, HUGE_VAL, 2));
}

TEST(SimRobot, SpeedDoesNotChangePerception) {
  const auto start = std::chrono::steady_clock::now();
  const uint64_t paced = RunHash(5, 2, 1);  // 1 s of simulated time at --speed 2
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_GE(wall, 0.45);
  EXPECT_EQ(paced, RunHash(5, ParseSpeed("max"), 1));
}

TEST(Pacer, ParseSpeed) {
  EXPECT_EQ(ParseSpeed("20"), 20);
  EXPECT_TRUE(std::isinf(ParseSpeed("max")));
  EXPECT_THROW(ParseSpeed("0"), std::exception);
  EXPECT_THROW(ParseSpeed("fast"), std::exception);
  EXPECT_THROW(ParseSpeed("2x"), std::exception);
}

}  // namespace
}  // namespace mbl
