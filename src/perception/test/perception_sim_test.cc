// End to end: the simulator's SimRobot (physics, PSDs, the exact camera renderer) feeding
// Perception, in scenes built in code. Only SensorData is used — never the true pose.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "perception/perception.h"
#include "sim/scene_loader.h"
#include "sim/sim_robot.h"

namespace mbl {
namespace {

Wall MakeWall(Vec2 a, Vec2 b) {
  Wall w;
  w.a = a;
  w.b = b;
  w.thickness = 0.02;
  w.height = 0.3;
  return w;
}

WorldModel Scene(std::vector<Wall> walls, Pose2 start = {}) {
  WorldModel w;
  w.name = "test";
  w.walls = std::move(walls);
  w.robot = *BuiltinRobot("S4Y");
  w.start = start;
  return w;
}

WorldObject RedCan(Vec2 at) {
  WorldObject can;
  can.kind = ObjectKind::kCan;
  can.pose = {at.x, at.y, 0};
  return can;
}

// A wall 4 m long whose nearest point is `distance` away at `bearing` from the origin. The wall's
// face towards the robot (thickness/2 nearer than its centre line) is at `distance`.
Wall WallFacing(double distance, double bearing) {
  const double d = distance + 0.01;
  const Vec2 n{std::cos(bearing), std::sin(bearing)}, t{-n.y, n.x};
  return MakeWall(d * n - 2.0 * t, d * n + 2.0 * t);
}

SimRobotOptions WithLatency(double camera_latency) {
  SimRobotOptions options;
  options.camera_latency = camera_latency;
  return options;
}

struct SimRun {
  explicit SimRun(const WorldModel& model, double camera_latency = 0)
      : robot(model, WithLatency(camera_latency)), perception(model.robot) {
    for (int i = 0; i < 10 && !Tick(); ++i) {  // until the first camera frame has arrived
    }
  }
  bool Tick(Command command = {}) {  // true when a camera frame arrived
    robot.Act(command);
    const SensorData data = robot.Sense();
    perception.Update(data);
    return data.camera.has_value();
  }
  // Turns on the spot until the odometry heading has changed by `angle` (rad).
  void Turn(double angle) {
    const double target = perception.Odometry().theta + angle;
    for (int i = 0; i < 2000; ++i) {
      const double error = WrapAngle(target - perception.Odometry().theta);
      if (std::abs(error) < DegToRad(0.5)) break;
      Tick({0, std::clamp(4.0 * error, -1.5, 1.5), {}});
    }
    for (int i = 0; i < 10; ++i) Tick();  // settle
  }
  // Drives straight ahead until the odometry has moved `distance` (m).
  void Drive(double distance) {
    const Vec2 from = perception.Odometry().Position();
    for (int i = 0; i < 2000 && Norm(perception.Odometry().Position() - from) < distance; ++i) {
      Tick({0.3, 0, {}});
    }
    for (int i = 0; i < 10; ++i) Tick();
  }
  SimRobot robot;
  Perception perception;
};

// The camera's range resolution is one image row: with S4Y's camera (72 mm up, tilted 5 degrees
// down, 160x120, 60 degree fov) a row is ~10 cm at 1 m but ~40 cm at 2 m, so at 2 m the +-10 cm
// comes from the PSD where it looks, and the camera is held to half a row.
TEST(PerceptionSim, WallAtKnownDistanceAndBearing) {
  for (double distance : {1.0, 2.0}) {
    for (double bearing_deg : {0.0, 15.0, -20.0}) {
      SimRun run(Scene({WallFacing(distance, DegToRad(bearing_deg))}));
      const SpatialMap& map = run.perception.Map();
      const std::string what = std::to_string(distance) + " m at " + std::to_string(bearing_deg) + " deg";
      int camera_bins = 0;
      for (int off = -10; off <= 10; ++off) {
        const double deg = bearing_deg + off;
        if (std::abs(deg) > 26) continue;  // the image's edge
        const auto b = static_cast<size_t>(BinOf(DegToRad(deg)));
        const double expected = distance / std::cos(DegToRad(off));
        if (map.Sources()[b] == Source::kPsd) {
          EXPECT_NEAR(map.RangeMm()[b] / 1000.0, expected, distance <= 1 ? 0.05 : 0.10) << what;
          continue;
        }
        ++camera_bins;
        if (distance <= 1.0) {
          ASSERT_EQ(map.Sources()[b], Source::kCamera) << what << " + " << off;
          EXPECT_NEAR(map.RangeMm()[b] / 1000.0, expected, 0.05) << what << " + " << off;
        } else if (map.Sources()[b] == Source::kCamera) {
          EXPECT_NEAR(map.RangeMm()[b] / 1000.0, expected, 0.25) << what << " + " << off;
        } else {  // its base estimated just beyond the horizon: free up to it
          EXPECT_EQ(map.Sources()[b], Source::kCameraFree) << what << " + " << off;
          EXPECT_GT(expected, 1.75) << what << " + " << off;
        }
      }
      EXPECT_GE(camera_bins, 10) << what;
    }
  }
  // Straight ahead the front PSD (20 mm left of the centre line) sees the 2 m wall.
  SimRun run(Scene({WallFacing(2.0, 0)}));
  const int psd_bin = BinOf(std::atan2(0.02, 2.0));
  EXPECT_EQ(run.perception.Map().Sources()[static_cast<size_t>(psd_bin)], Source::kPsd);
  EXPECT_NEAR(run.perception.Map().BoundaryMm(psd_bin) / 1000.0, 2.0, 0.10);
}

TEST(PerceptionSim, CameraAloneAtOneMetre) {
  // No PSDs: the camera's boundary at 1 m must be within 5 cm by itself.
  WorldModel model = Scene({WallFacing(1.0, DegToRad(10))});
  model.robot.psds.clear();
  SimRun run(model);
  const SpatialMap& map = run.perception.Map();
  for (int deg = -5; deg <= 25; ++deg) {
    const int32_t mm = map.BoundaryMm(BinOf(DegToRad(deg)));
    ASSERT_NE(mm, kNothingMm) << deg;
    EXPECT_NEAR(mm / 1000.0 * std::cos(DegToRad(deg - 10)), 1.0, 0.05) << deg;
  }
}

// A corridor 0.6 m wide along +x; the left wall has an opening from x = 0.8 to 1.3 into a side
// corridor; the end wall is at x = 3 (beyond the horizon ahead).
std::vector<Wall> CorridorWithOpening() {
  return {MakeWall({-0.5, -0.3}, {3.0, -0.3}), MakeWall({-0.5, 0.3}, {0.8, 0.3}), MakeWall({1.3, 0.3}, {3.0, 0.3}),
          MakeWall({0.8, 0.3}, {0.8, 2.0}),    MakeWall({1.3, 0.3}, {1.3, 2.0}),  MakeWall({3.0, -0.3}, {3.0, 0.3}),
          MakeWall({-0.5, -0.3}, {-0.5, 0.3})};
}

TEST(PerceptionSim, CorridorOpeningGivesAreaOfInterest) {
  SimRun run(Scene(CorridorWithOpening()));
  const auto left = run.perception.Map().Interest(Side::kLeft);
  ASSERT_TRUE(left);
  // The opening spans bearings atan(0.3/1.3) = 13 .. atan(0.3/0.8) = 20.6 degrees.
  EXPECT_GT(RadToDeg(left->bearing), 10);
  EXPECT_LT(RadToDeg(left->bearing), 24);
  EXPECT_GT(left->distance, 0.3);
  EXPECT_LT(left->distance, 1.4);
  EXPECT_FALSE(run.perception.Map().Interest(Side::kRight));
  EXPECT_TRUE(run.perception.Trail().Recent(0).interest);
}

TEST(PerceptionSim, DeadEndCorridorHasNoAreaOfInterest) {
  SimRun run(Scene({MakeWall({-0.5, -0.3}, {1.2, -0.3}), MakeWall({-0.5, 0.3}, {1.2, 0.3}),
                    MakeWall({1.2, -0.3}, {1.2, 0.3}), MakeWall({-0.5, -0.3}, {-0.5, 0.3})}));
  EXPECT_FALSE(run.perception.Map().AnyInterest());
  EXPECT_FALSE(run.perception.Trail().Recent(0).interest);
  // The end wall is there, straight ahead.
  EXPECT_NEAR(run.perception.Map().BoundaryMm(0) / 1000.0, 1.19, 0.05);
}

TEST(PerceptionSim, PsdFillsBinsTheCameraCannotSee) {
  SimRun run(Scene(CorridorWithOpening()));
  const SpatialMap& map = run.perception.Map();
  const RobotSpec& spec = run.perception.Spec();
  for (const PsdSpec& psd : spec.psds) {
    if (psd.angle == 0) continue;  // the front one is in the camera's view
    // PSD_LEFT / PSD_RIGHT hit the corridor walls at |y| = 0.29 (the wall faces).
    const Vec2 hit{psd.position.x, std::copysign(0.29, psd.angle)};
    const int bin = BinOf(std::atan2(hit.y, hit.x));
    EXPECT_EQ(map.Sources()[static_cast<size_t>(bin)], Source::kPsd) << psd.name;
    EXPECT_NEAR(map.BoundaryMm(bin) / 1000.0, Norm(hit), 0.02) << psd.name;
    EXPECT_EQ(map.UnknownBins()[static_cast<size_t>(bin)], 0);
  }
  // Between the camera's view and the side PSDs nothing is known yet.
  EXPECT_EQ(map.UnknownBins()[60], 1);
}

TEST(PerceptionSim, TurnKeepsEarlierPointsRotated) {
  // A wall 1 m ahead; after turning 90 degrees left it is on the right (bins around 270).
  SimRun run(Scene({WallFacing(1.0, 0)}));
  run.Turn(DegToRad(90));
  const SpatialMap& map = run.perception.Map();
  int checked = 0;
  for (int off = -25; off <= 25; ++off) {
    const int b = BinOf(DegToRad(-90 + off));
    if (map.BoundaryMm(b) == kNothingMm) continue;
    ++checked;
    EXPECT_NEAR(map.BoundaryMm(b) / 1000.0 * std::cos(DegToRad(off)), 1.0, 0.08) << off;
  }
  EXPECT_GE(checked, 40);
  EXPECT_GT(map.AgeMm()[270], 0);
  // Straight ahead now (the old left) the camera saw open floor.
  EXPECT_EQ(map.BoundaryMm(0), kNothingMm);
}

TEST(PerceptionSim, DrivingAgesAndExpiresPoints) {
  // A wall 0.8 m ahead; turn around and drive away from it.
  SimRun run(Scene({WallFacing(0.8, 0)}));
  run.Turn(DegToRad(180));
  const SpatialMap& map = run.perception.Map();
  ASSERT_NE(map.BoundaryMm(180), kNothingMm);
  const int32_t age_after_turn = map.AgeMm()[180];
  EXPECT_GT(age_after_turn, 500);
  run.Drive(0.4);
  ASSERT_NE(map.BoundaryMm(180), kNothingMm);
  EXPECT_NEAR(map.BoundaryMm(180) / 1000.0, 1.2, 0.06);  // moved with the odometry
  EXPECT_GT(map.AgeMm()[180], age_after_turn + 350);
  EXPECT_EQ(map.UnknownBins()[180], 1);  // stale: to be sensed again before going there
  run.Drive(0.5);
  for (int off = -20; off <= 20; ++off) EXPECT_EQ(map.BoundaryMm(180 + off), kNothingMm) << off;
}

TEST(PerceptionSim, GoalDetectedAtTheRightBearingAndSide) {
  struct Case {
    Vec2 at;
    Side side;
  };
  for (const Case& c :
       {Case{{1.0, 0.35}, Side::kLeft}, Case{{0.9, 0.02}, Side::kAhead}, Case{{1.3, -0.45}, Side::kRight}}) {
    WorldModel model = Scene({});
    model.objects.push_back(RedCan(c.at));
    SimRun run(model);
    const GoalObservation& goal = run.perception.Goal();
    ASSERT_TRUE(goal.visible) << c.at.x << "," << c.at.y;
    EXPECT_EQ(goal.side, c.side);
    EXPECT_NEAR(goal.bearing, std::atan2(c.at.y, c.at.x), DegToRad(2));
    ASSERT_TRUE(goal.distance);
    EXPECT_NEAR(*goal.distance, Norm(c.at) - 0.033, 0.08);
  }
}

// A frame that arrives 80 ms after it was taken, while the robot turns at 1.5 rad/s: what it saw
// is moved to the robot frame of its arrival (without that the can would be 7 degrees off).
TEST(PerceptionSim, ALateFrameIsSeenFromWhereTheRobotIsNow) {
  WorldModel model = Scene({});
  const Vec2 can{1.2, 0.1};
  model.objects.push_back(RedCan(can));
  SimRun run(model, 0.08);
  int checked = 0;
  for (int i = 0; i < 15; ++i) {
    if (!run.Tick({0, i < 8 ? 1.5 : -1.5, {}})) continue;
    const GoalObservation& goal = run.perception.Goal();
    ASSERT_TRUE(goal.visible) << i;
    ASSERT_NE(goal.time, run.robot.Time());
    const Vec2 local = run.perception.Odometry().ToLocal(can);
    EXPECT_NEAR(goal.bearing, std::atan2(local.y, local.x), DegToRad(2)) << i;
    ASSERT_TRUE(goal.distance);
    EXPECT_NEAR(*goal.distance, Norm(local) - 0.033, 0.1) << i;
    ++checked;
  }
  EXPECT_EQ(checked, 3);
}

// A real maze's wall facing the camera head-on renders only 18 grey levels above the floor. With
// Canny's high threshold at 90 such a wall had no edge, and its columns said "free floor up to
// the horizon" straight through it. In the shared 50.txt maze, from (1.59, 5.24) facing north,
// the outer wall is 0.52-0.6 m away across the whole view.
TEST(PerceptionSim, ALowContrastWallFacingTheCameraIsSeen) {
  WorldModel world = LoadScene(std::string(MBL_THIRD_PARTY_DIR) + "/micromouse/50.txt");
  world.start = {1.59, 5.24, DegToRad(90)};
  SimRun run(world);
  for (int i = 0; i < 10; ++i) run.Tick();  // a camera frame
  const SpatialMap& map = run.perception.Map();
  int seen = 0;
  for (int deg = -25; deg <= 25; ++deg) {
    const auto b = static_cast<size_t>(BinOf(DegToRad(deg)));
    EXPECT_TRUE(IsObstacle(map.Sources()[b])) << deg << " deg: " << SourceName(map.Sources()[b]);
    if (!IsObstacle(map.Sources()[b])) continue;
    ++seen;
    const double expected = (5.76 - 0.005 - 5.24) / std::cos(DegToRad(deg));
    EXPECT_NEAR(map.RangeMm()[b] / 1000.0, expected, 0.06) << deg << " deg";
  }
  EXPECT_EQ(seen, 51);
}

}  // namespace
}  // namespace mbl
