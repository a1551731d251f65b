// The sensor and actuator model: the profiles, the PSDs' error statistics, drift of odometry,
// camera noise, the servo's settling error, and that noise is reproducible and ideal draws none.
#include "sim/noise.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "core/error.h"
#include "sim/sim_robot.h"
#include "sim/test/sim_test_util.h"
#include "sim/test/test_util.h"

namespace mbl {
namespace {

NoiseModel Realistic() { return *NoiseProfile("realistic"); }

TEST(Noise, ProfilesScaleAndZeroIsIdeal) {
  ASSERT_TRUE(NoiseProfile("ideal"));
  EXPECT_TRUE(NoiseProfile("ideal")->Ideal());
  EXPECT_FALSE(Realistic().Ideal());
  EXPECT_EQ(*NoiseProfile("harsh"), Realistic().Scaled(2));
  EXPECT_DOUBLE_EQ(NoiseProfile("harsh")->psd.sigma_at_1m, 2 * Realistic().psd.sigma_at_1m);
  EXPECT_EQ(NoiseProfile("harsh")->psd.period, Realistic().psd.period);  // a timing, not scaled
  EXPECT_TRUE(Realistic().Scaled(0).Ideal());
  EXPECT_LE(Realistic().Scaled(1000).psd.dropout, 0.5);
  EXPECT_FALSE(NoiseProfile("noisy"));
}

std::string ErrorText(const std::string& yaml) {
  return test::ErrorOf([&] { ParseNoiseFile(yaml, "r.noise.yaml"); });
}

TEST(Noise, ANoiseFileSetsFiguresOverTheRealisticOnesOrOverIdeal) {
  EXPECT_EQ(ParseNoiseFile("", "r.noise.yaml"), Realistic());
  EXPECT_EQ(ParseNoiseFile("# nothing but a comment\n", "r.noise.yaml"), Realistic());
  const NoiseModel m = ParseNoiseFile(
      "psd:\n  sigma_at_1m: 0.05\n  fold_back: false\nwheels:\n  diameter_error: -0.004\ncamera:\n"
      "  pixel_noise: 5\n",
      "r.noise.yaml");
  NoiseModel want = Realistic();
  want.psd.sigma_at_1m = 0.05;
  want.psd.fold_back = false;
  want.wheels.diameter_error = -0.004;
  want.camera.pixel_noise = 5;
  EXPECT_EQ(m, want);
  const NoiseModel only_wheels = ParseNoiseFile("base: ideal\nwheels: {slip: 0.02}\n", "r.noise.yaml");
  NoiseModel slip;
  slip.wheels.slip = 0.02;
  EXPECT_EQ(only_wheels, slip);
  // The profiles take the file's figures as realistic; harsh is twice them.
  EXPECT_EQ(*NoiseProfile("realistic", m), m);
  EXPECT_EQ(*NoiseProfile("harsh", m), m.Scaled(2));
  EXPECT_TRUE(NoiseProfile("ideal", m)->Ideal());
}

// The example in docs/noise.md parses, and says what it says.
TEST(Noise, TheDocumentedNoiseFileExampleParses) {
  std::ifstream in(std::string(MBL_SOURCE_DIR) + "/docs/noise.md");
  const std::string doc{std::istreambuf_iterator<char>(in), {}};
  const size_t start = doc.find("```yaml\n# robots/worn.noise.yaml");
  ASSERT_NE(start, std::string::npos);
  const size_t body = doc.find('\n', start) + 1;
  const NoiseModel m = ParseNoiseFile(doc.substr(body, doc.find("```", body) - body), "worn.noise.yaml");
  EXPECT_EQ(m.wheels.diameter_error, -0.004);
  EXPECT_EQ(m.wheels.stall_spin, 0.5);
  EXPECT_EQ(m.camera.pixel_noise, 4);
  EXPECT_EQ(m.psd, Realistic().psd);
  EXPECT_EQ(ErrorText("wheels:\n  diameter_error: 0.6\n"),
            "r.noise.yaml:2:19: expected a number from -0.5 to 0.5 for 'diameter_error'");
}

TEST(Noise, ABadNoiseFileNamesTheLineColumnAndWhatWasExpected) {
  EXPECT_EQ(ErrorText("psd:\n  sigma: fast\n"), "r.noise.yaml:2:10: expected a number for 'sigma'");
  EXPECT_EQ(ErrorText("psd:\n  sigma: 2\n"), "r.noise.yaml:2:10: expected a number from 0 to 1 for 'sigma'");
  EXPECT_EQ(ErrorText("psd:\n  sigma: .nan\n"), "r.noise.yaml:2:10: expected a number from 0 to 1 for 'sigma'");
  EXPECT_EQ(ErrorText("wheels:\n  slipp: 0.1\n"),
            "r.noise.yaml:2:3: unknown wheels figure 'slipp' (expected encoder_noise, diameter_error, base_error, "
            "slip, motor_lag, deadband, stall_spin)");
  EXPECT_EQ(ErrorText("lidar: {}\n"),
            "r.noise.yaml:1:1: unknown section 'lidar' (expected base, psd, wheels or camera)");
  EXPECT_EQ(ErrorText("base: harsh\n"), "r.noise.yaml:1:7: expected base: realistic or base: ideal");
  EXPECT_EQ(ErrorText("psd: 3\n"), "r.noise.yaml:1:6: expected a map of psd figures");
  EXPECT_EQ(ErrorText("psd:\n  fold_back: sometimes\n"), "r.noise.yaml:2:14: expected true or false for 'fold_back'");
  EXPECT_EQ(ErrorText("- 1\n"), "r.noise.yaml:1:1: expected a map with base, psd, wheels and camera");
  EXPECT_NE(ErrorText("psd: {sigma: 1\n").find("r.noise.yaml:"), std::string::npos);  // invalid YAML
}

struct Stats {
  double mean = 0, sd = 0, lost = 0;
};
Stats Sample(double d, const PsdNoise& noise, int n = 40000, double incidence = 0) {
  Rng rng(3);
  double sum = 0, sum2 = 0;
  int kept = 0, lost = 0;
  for (int i = 0; i < n; ++i) {
    const double r = NoisyPsd(d, 0.1, 0.8, noise, rng, incidence);
    if (!std::isfinite(r)) {
      ++lost;
      continue;
    }
    sum += r;
    sum2 += r * r;
    ++kept;
  }
  const double mean = sum / kept;
  return {mean, std::sqrt(sum2 / kept - mean * mean), static_cast<double>(lost) / n};
}

// A beam meeting a wall obliquely loses its echo more often the more it grazes: none below the
// grazing angle, half of the readings at 90 degrees (realistic).
TEST(Noise, PsdReadingsAreLostAtGrazingAngles) {
  PsdNoise only_grazing = Realistic().psd;
  only_grazing.dropout = only_grazing.spike = 0;
  const double g = only_grazing.grazing_angle;
  EXPECT_NEAR(g, 50 * kPi / 180, 1e-3);
  EXPECT_EQ(Sample(0.4, only_grazing, 20000, 0).lost, 0);
  EXPECT_EQ(Sample(0.4, only_grazing, 20000, g - 0.01).lost, 0);
  const double at_70 = 70 * kPi / 180, at_90 = kPi / 2;
  EXPECT_NEAR(Sample(0.4, only_grazing, 20000, at_70).lost, 0.5 * (at_70 - g) / (at_90 - g), 0.015);
  EXPECT_NEAR(Sample(0.4, only_grazing, 20000, at_90).lost, 0.5, 0.015);
  EXPECT_EQ(NoiseProfile("harsh")->psd.grazing_angle, g);                 // a geometry: not scaled
  EXPECT_DOUBLE_EQ(NoiseProfile("harsh")->psd.grazing_dropout, 1.0 / 2);  // a probability, at most 1/2
}

// Triangulation: the error grows with the distance squared; the sensor folds back below its
// minimum range, loses some readings and spikes nearer on some.
TEST(Noise, PsdErrorGrowsWithDistanceSquaredAndFoldsBackBelowTheMinimum) {
  PsdNoise gauss = Realistic().psd;
  gauss.dropout = gauss.spike = 0;
  for (const double d : {0.2, 0.4, 0.7}) {
    const Stats s = Sample(d, gauss);
    const double expected = gauss.sigma + gauss.sigma_at_1m * d * d;
    EXPECT_NEAR(s.mean, d, 0.001) << d;
    EXPECT_NEAR(s.sd, expected, 0.05 * expected) << d;
  }
  Rng rng(1);
  EXPECT_NEAR(NoisyPsd(0.05, 0.1, 0.8, gauss, rng), 0.2, 0.01);  // 5 cm reads as about 20 cm
  PsdNoise clamp;
  EXPECT_EQ(NoisyPsd(0.05, 0.1, 0.8, clamp, rng), 0.1);  // the ideal sensor clamps
  const Stats all = Sample(0.5, Realistic().psd);
  EXPECT_NEAR(all.lost, Realistic().psd.dropout, 0.002);
  EXPECT_LT(all.mean, 0.5);  // spikes read nearer
}

TEST(Noise, TheIdealModelDrawsNothingAndChangesNothing) {
  Rng rng(5), untouched(5);
  EXPECT_EQ(NoisyPsd(0.4321, 0.1, 0.8, PsdNoise{}, rng), 0.4321);
  EXPECT_EQ(rng.Next(), untouched.Next());
  // A robot with the ideal model is the robot without one, bit for bit.
  const WorldModel world = test::Room(1);
  SimRobotOptions plain, ideal;
  ideal.SetNoise(*NoiseProfile("ideal"));
  SimRobot a(world, plain), b(world, ideal);
  for (int i = 0; i < 100; ++i) {
    const Command c{0.3, i < 50 ? 0.5 : -0.5, i % 20 < 10 ? 0.5 : -0.5};
    a.Act(c);
    b.Act(c);
    ASSERT_EQ(HashSensorData(a.Sense()), HashSensorData(b.Sense())) << i;
  }
}

// The simulated PSDs in a corridor 0.6 m wide: the left one meets its wall head-on, the front
// one, turned 10 degrees to the left, meets the same wall 80 degrees from its normal.
double PsdLost(size_t psd, double heading) {
  WorldModel world;
  world.walls = {test::MakeWall({-3, -0.3}, {3, -0.3}), test::MakeWall({3, -0.3}, {3, 0.3}),
                 test::MakeWall({3, 0.3}, {-3, 0.3}), test::MakeWall({-3, 0.3}, {-3, -0.3})};
  world.robot = test::TestRobot();
  SimRobotOptions opt;
  opt.seed = 4;
  opt.render_camera = false;
  PsdNoise grazing = Realistic().psd;
  grazing.dropout = grazing.spike = grazing.sigma = grazing.sigma_at_1m = 0;
  opt.psd_noise = grazing;
  opt.start = Pose2{0, 0, heading};
  SimRobot robot(world, opt);
  int lost = 0, n = 0;
  for (; n < 2000; ++n) {
    robot.Act({0, 0, {}});
    lost += !std::isfinite(robot.Sense().psd[psd].distance);
  }
  return static_cast<double>(lost) / n;
}

TEST(Noise, TheSimulatedPsdsLoseEchoesFromWallsTheyMeetObliquely) {
  EXPECT_EQ(PsdLost(1, 0), 0);  // left, head-on
  EXPECT_NEAR(PsdLost(0, DegToRad(10)), 0.5 * (80.0 - 50) / 40, 0.04);
}

// Driving into a wall: the body stops, the wheels spin on and the encoders count some of it.
double OdometryAheadAfterPushingAWall(double stall_spin) {
  WorldModel world = test::Room(1);
  SimRobotOptions opt;
  opt.seed = 2;
  opt.render_camera = false;
  WheelNoise wheels;
  wheels.stall_spin = stall_spin;
  opt.physics.wheels = wheels;
  SimRobot robot(world, opt);
  SensorData s = robot.Sense();
  while (s.time < 10) {  // the wall is 0.9 m ahead: 4.5 s at 0.2 m/s, then 5.5 s of pushing
    robot.Act({0.2, 0, {}});
    s = robot.Sense();
  }
  EXPECT_NEAR(robot.TruePose().x, 1 - world.robot.diameter / 2 - 0.01, 0.02);
  return s.odometry.x - robot.TruePose().x;
}

TEST(Noise, WheelsSpinAgainstAWallAndTheEncodersCountIt) {
  EXPECT_NEAR(OdometryAheadAfterPushingAWall(0), 0, 0.005);
  EXPECT_NEAR(OdometryAheadAfterPushingAWall(Realistic().wheels.stall_spin), 0.3 * 0.2 * 5.5, 0.06);
}

// Odometry: where the robot believes it is after driving a 1 m square loop, against the truth.
double LoopOdometryError(const NoiseModel& noise, uint64_t seed) {
  WorldModel world = test::Room(3);
  SimRobotOptions opt;
  opt.seed = seed;
  opt.render_camera = false;
  opt.SetNoise(noise);
  SimRobot robot(world, opt);
  SensorData s = robot.Sense();
  for (int side = 0; side < 4; ++side) {
    const double t0 = s.time;
    while (s.time < t0 + 5) {  // 1 m at 0.2 m/s
      robot.Act({0.2, 0, {}});
      s = robot.Sense();
    }
    const double turn0 = s.time;
    while (s.time < turn0 + 2.5) {  // a quarter turn at pi/5 rad/s
      robot.Act({0, kPi / 5, {}});
      s = robot.Sense();
    }
  }
  return Norm(s.odometry.Position() - robot.TruePose().Position());
}

TEST(Noise, OdometryDriftsUnderTheRealisticModelAndNotUnderTheIdealOne) {
  const double ideal = LoopOdometryError(NoiseModel{}, 1);
  EXPECT_LT(ideal, 0.01);
  std::vector<double> errors;
  for (uint64_t seed = 1; seed <= 5; ++seed) errors.push_back(LoopOdometryError(Realistic(), seed));
  for (const double e : errors) {
    EXPECT_GT(e, ideal) << "no drift";
    EXPECT_LT(e, 0.5) << "more drift than a small robot has after 4 m";
  }
  EXPECT_NE(errors[0], errors[1]);  // seeded, not fixed
}

TEST(Noise, NoisyRunsAreReproducible) {
  WorldModel world = test::Room(1);
  world.objects = {test::MakeObject(ObjectKind::kCan, {0.5, 0.02, 0})};
  const auto run = [&](uint64_t seed) {
    SimRobotOptions opt;
    opt.seed = seed;
    opt.SetNoise(*NoiseProfile("harsh"));
    SimRobot robot(world, opt);
    uint64_t h = 0xcbf29ce484222325ull;
    for (int i = 0; i < 150; ++i) {
      robot.Act({0.3, i < 75 ? 0.6 : -0.6, i % 30 < 15 ? 0.6 : -0.6});
      h = HashSensorData(robot.Sense(), h);
    }
    return h;
  };
  EXPECT_EQ(run(4), run(4));
  EXPECT_NE(run(4), run(5));
}

// Applying the noise to a render into another image gives the pixels Apply gives in place (a
// recording keeps the render and makes the noisy pixels again), blur or none; the render stays.
TEST(Noise, TheNoiseAppliedToAKeptRenderIsTheNoiseAppliedInPlace) {
  const int w = 160, h = 120;
  const CameraNoiseModel model(Realistic().camera, w, h, 140);
  const auto make_render = [&] {
    Image r{w, h, std::vector<uint8_t>(3 * w * h)};
    for (size_t i = 0; i < r.rgb.size(); ++i) r.rgb[i] = static_cast<uint8_t>((i * 7919) >> 5);
    return r;
  };
  const Image render = make_render();
  Rng rng(3);
  for (const double turn_rate : {0.0, 0.0, 2.0, -5.0}) {
    const CameraNoiseModel::Draws d = model.Draw(rng, turn_rate);
    EXPECT_EQ(d.smear > 0, turn_rate != 0);
    Image in_place = make_render(), out;
    model.Apply(d, in_place);
    model.Apply(d, render, out);
    EXPECT_EQ(out, in_place) << turn_rate;
    EXPECT_EQ(render, make_render());
    EXPECT_NE(out, render);
  }
}

// The camera: vignetting darkens the corners, each pixel gets noise of the stated size.
TEST(Noise, CameraNoiseHasItsSizeAndVignettingDarkensTheCorners) {
  CameraNoise c = Realistic().camera;
  c.exposure_jitter = 0;
  const int w = 160, h = 120;
  CameraNoiseModel model(c, w, h);
  ASSERT_TRUE(model.Active());
  Image flat{w, h, std::vector<uint8_t>(3 * w * h, 128)};
  Rng rng(2);
  model.Apply(model.Draw(rng), flat);
  const auto at = [&](int x, int y) { return static_cast<double>(flat.rgb[3 * (y * w + x)]); };
  double centre = 0, corner = 0;
  for (int dy = 0; dy < 8; ++dy) {
    for (int dx = 0; dx < 8; ++dx) {
      centre += at(76 + dx, 56 + dy) / 64;
      corner += at(dx, dy) / 64;
    }
  }
  EXPECT_NEAR(centre, 128, 1.5);
  EXPECT_NEAR(corner / centre, 1 - c.vignetting, 0.03);
  // Noise: the spread of the centre's pixels about their mean.
  double sum2 = 0;
  for (int dy = 0; dy < 20; ++dy)
    for (int dx = 0; dx < 20; ++dx) sum2 += std::pow(at(70 + dx, 50 + dy) - 128, 2) / 400;
  EXPECT_NEAR(std::sqrt(sum2), c.pixel_noise, 0.4);
}

// The servo settles off its target; the robot believes the target (the frame says so), the
// image shows where the camera truly looks.
// Turning smears the image sideways by f * rate * exposure pixels: a sharp vertical edge spreads
// over that many pixels, the image's mean brightness stays, and a still camera stays sharp.
TEST(Noise, TurningBlursTheImageByTheTurnDuringTheExposure) {
  CameraNoise blur_only;
  blur_only.exposure_time = 0.01;
  const CameraNoiseModel model(blur_only, 40, 2, 140);
  ASSERT_TRUE(model.Active());
  Rng rng(1);
  EXPECT_EQ(model.Draw(rng, 0).smear, 0);
  const CameraNoiseModel::Draws d = model.Draw(rng, -3.0);  // 3 rad/s: 4.2 px
  EXPECT_NEAR(d.smear, 140 * 3.0 * 0.01, 1e-5);
  Image edge;
  edge.width = 40;
  edge.height = 2;
  edge.rgb.resize(40 * 2 * 3);
  for (int y = 0; y < 2; ++y)
    for (int x = 0; x < 40; ++x)
      for (int c = 0; c < 3; ++c) edge.rgb[static_cast<size_t>((y * 40 + x) * 3 + c)] = x < 20 ? 0 : 200;
  Image sharp = edge;
  model.Apply({}, sharp);
  EXPECT_EQ(sharp.rgb, edge.rgb);
  Image blurred = edge;
  model.Apply(d, blurred);
  const auto at = [&](int x) { return int{blurred.rgb[static_cast<size_t>(x * 3)]}; };
  EXPECT_EQ(at(16), 0);  // more than half the smear from the edge: untouched
  EXPECT_EQ(at(23), 200);
  EXPECT_NEAR(at(19), 200 * (0.5 * 4.2 - 0.5) / 4.2, 1);  // the box over pixel 19 reaches 1.6 px past the edge
  EXPECT_NEAR(at(20), 200 * (0.5 * 4.2 + 0.5) / 4.2, 1);
  long sum_in = 0, sum_out = 0;
  for (size_t i = 0; i < edge.rgb.size(); ++i) sum_in += edge.rgb[i], sum_out += blurred.rgb[i];
  EXPECT_NEAR(static_cast<double>(sum_out), static_cast<double>(sum_in), 0.01 * static_cast<double>(sum_in));
}

TEST(Noise, ThePanServoSettlesOffItsTargetAndTheRobotDoesNotKnow) {
  WorldModel world = test::Room(1);
  world.objects = {test::MakeObject(ObjectKind::kCan, {0.5, 0.1, 0})};
  const auto frame_at = [&](const NoiseModel& noise) {
    SimRobotOptions opt;
    opt.seed = 3;
    CameraNoise servo_only;
    servo_only.pan_error = noise.camera.pan_error;
    opt.camera_noise = servo_only;
    SimRobot robot(world, opt);
    std::optional<CameraFrame> last;
    for (int i = 0; i < 100; ++i) {
      robot.Act({0, 0, 0.3});
      SensorData s = robot.Sense();
      if (s.camera) last = std::move(s.camera);
    }
    EXPECT_NEAR(robot.CameraPan(), 0.3, 1e-12);
    return *last;
  };
  const CameraFrame exact = frame_at(NoiseModel{}), off = frame_at(Realistic().Scaled(3));
  EXPECT_EQ(exact.pan, off.pan);
  EXPECT_NE(exact.image.rgb, off.image.rgb);
}

}  // namespace
}  // namespace mbl
