#include "sim/physics.h"

#include <gtest/gtest.h>

#include <cmath>

#include "sim/scene_build.h"
#include "sim/test/sim_test_util.h"

namespace mbl {
namespace {

void Advance(Simulation& sim, double seconds) {
  const auto steps = std::llround(seconds / sim.StepSize());
  for (long long k = 0; k < steps; ++k) sim.Step();
}

TEST(Physics, SpeedReachedWithinAccelerationLimit) {
  const WorldModel world = test::Room(5);
  Simulation sim(world, 1);
  sim.SetDrive(0.3, 0);
  const double a = world.robot.max_accel;
  // Accelerating: never faster than the limit allows.
  for (int k = 1; k <= 40; ++k) {
    sim.Step();
    EXPECT_LE(sim.RobotSpeed(), std::min(0.3, a * sim.Time()) + 1e-5) << sim.Time();
  }
  EXPECT_NEAR(sim.RobotSpeed(), a * 0.2, 1e-4);
  Advance(sim, 0.3);
  EXPECT_NEAR(sim.RobotSpeed(), 0.3, 1e-5);
  EXPECT_NEAR(sim.RobotPose().y, 0, 1e-6);
  // Beyond the robot's top speed: clipped.
  sim.SetDrive(5, 0);
  Advance(sim, 1);
  EXPECT_NEAR(sim.RobotSpeed(), world.robot.max_speed, 1e-5);
}

TEST(Physics, TurnRateReachedWithinLimits) {
  const WorldModel world = test::Room(5);
  Simulation sim(world, 1);
  sim.SetDrive(0, 100);
  sim.Step();
  EXPECT_NEAR(sim.RobotTurnRate(), world.robot.max_turn_accel * sim.StepSize(), 1e-4);
  Advance(sim, 1);
  EXPECT_NEAR(sim.RobotTurnRate(), world.robot.max_turn, 1e-4);
  EXPECT_NEAR(sim.RobotPose().x, 0, 1e-5);  // turns on the spot
  // Stopping is acceleration-limited too.
  sim.SetDrive(0, 0);
  sim.Step();
  EXPECT_NEAR(sim.RobotTurnRate(), world.robot.max_turn - world.robot.max_turn_accel * sim.StepSize(), 1e-4);
}

TEST(Physics, DrivingIntoAWallStopsAndCountsOneCollision) {
  const WorldModel world = test::Room(1);  // face at x = 0.99
  Simulation sim(world, 1);
  sim.SetDrive(0.4, 0);
  Advance(sim, 5);
  EXPECT_EQ(sim.Collisions().walls, 1);
  EXPECT_EQ(sim.Collisions().objects, 0);
  EXPECT_NEAR(sim.RobotPose().x, 0.99 - 0.093, 0.003);
  EXPECT_NEAR(sim.RobotSpeed(), 0, 1e-3);
  // Backing off and driving in again is a second collision.
  sim.SetDrive(-0.3, 0);
  Advance(sim, 1);
  sim.SetDrive(0.3, 0);
  Advance(sim, 3);
  EXPECT_EQ(sim.Collisions().walls, 2);
}

TEST(Physics, EncodersFollowTheWheels) {
  const WorldModel world = test::Room(5);
  Simulation sim(world, 1);
  sim.SetDrive(0.2, 0);
  Advance(sim, 2);
  const double travelled = sim.RobotPose().x;
  const WheelSpec& w = world.robot.wheel;
  const double ticks = travelled / (kPi * w.diameter) * w.ticks_per_rev;
  EXPECT_NEAR(static_cast<double>(sim.TicksLeft()), ticks, 1.0);
  EXPECT_NEAR(static_cast<double>(sim.TicksRight()), ticks, 1.0);
  sim.SetDrive(0, 1);
  Advance(sim, 1);
  EXPECT_LT(sim.TicksLeft(), sim.TicksRight());
}

TEST(Physics, BoxIsPushedAndStopsByFriction) {
  WorldModel world = test::Room(3);
  world.objects = {test::MakeObject(ObjectKind::kBox, {0.4, 0, 0}, 0.05, 0.3)};
  Simulation sim(world, 1);
  sim.SetDrive(0.3, 0);
  Advance(sim, 2);
  EXPECT_EQ(sim.Collisions().objects, 1);
  const double pushed = sim.Objects()[0].pose.x;
  EXPECT_GT(pushed, 0.65);  // moved with the robot (contact at x = 0.257, then 0.3 m/s)
  EXPECT_NEAR(pushed - sim.RobotPose().x, 0.093 + 0.05, 0.01);  // in front of the robot
  EXPECT_NEAR(sim.Objects()[0].pose.y, 0, 0.01);
  sim.SetDrive(0, 0);
  Advance(sim, 0.5);
  const Pose2 stopped = sim.Objects()[0].pose;
  EXPECT_LT(stopped.x - pushed, 0.05);  // slid a little and stopped
  Advance(sim, 1);
  EXPECT_EQ(sim.Objects()[0].pose, stopped);
}

TEST(Physics, APostStandsFixedAndStopsTheRobot) {
  WorldModel world = test::Room(3);
  world.objects = {MakePost({0.4, 0}, {30, 180, 50})};
  Simulation sim(world, 1);
  sim.SetDrive(0.3, 0);
  Advance(sim, 2);
  EXPECT_EQ(sim.Objects()[0].pose, world.objects[0].pose);
  EXPECT_EQ(sim.Collisions().objects, 1);
  EXPECT_LT(sim.RobotPose().x, 0.4 - 0.03 - 0.093 + 0.003);
}

TEST(Physics, HeavyBoxStallsTheRobot) {
  WorldModel world = test::Room(3);
  world.objects = {test::MakeObject(ObjectKind::kBox, {0.4, 0, 0}, 0.1, 20.0)};  // 20 kg
  Simulation sim(world, 1);
  sim.SetDrive(0.3, 0);
  Advance(sim, 2);
  EXPECT_LT(sim.Objects()[0].pose.x, 0.41);
  EXPECT_LT(sim.RobotPose().x, 0.4 - 0.1 - 0.093 + 0.003);
}

// Pushing (A2) against the analytic cases of quasi-static pushing (Mason's voting theorem): a push
// whose line passes through the box's centre of friction translates it without turning; a push
// along a line off the centre turns it, the way the line passes the centre says. The robot here is
// a disc pushing a 15 cm box along +x.
Pose2 PushBox(double offset, double distance) {
  WorldModel world = test::Room(4);
  world.objects = {test::MakeObject(ObjectKind::kBox, {0.4, offset, 0}, 0.075, 0.3)};
  Simulation sim(world, 1);
  sim.SetDrive(0.2, 0);
  while (sim.RobotPose().x < distance && sim.Time() < 20) sim.Step();
  return sim.Objects()[0].pose;
}

TEST(Physics, APushAtTheCentreOfAFaceGoesStraight) {
  const Pose2 box = PushBox(0, 0.8);
  EXPECT_GT(box.x, 0.8 + 0.093 + 0.075 - 0.01);  // in front of the robot all the way
  EXPECT_NEAR(box.y, 0, 0.003);
  EXPECT_NEAR(box.theta, 0, DegToRad(1));
}

TEST(Physics, APushOffTheCentreTurnsTheBoxTheWayTheTheoremSays) {
  // Box centre 4 cm to the robot's left: the contact is below the centre, the push line passes to
  // the right of it, the torque about the centre is anticlockwise: the box turns left, and the
  // further off centre the faster.
  const Pose2 near = PushBox(0.02, 0.5), far = PushBox(0.04, 0.5);
  EXPECT_GT(near.theta, DegToRad(3));
  EXPECT_GT(far.theta, near.theta);
  EXPECT_GT(far.y, 0.04);  // turned away, it slides off to the side it was on
  const Pose2 mirrored = PushBox(-0.04, 0.5);
  EXPECT_NEAR(mirrored.theta, -far.theta, DegToRad(0.5));
  EXPECT_NEAR(mirrored.y, -far.y, 0.002);
}

TEST(Physics, TheRobotPushesWhatItsTractionCanMoveAndStallsBeyond) {
  // Ground friction mu m g against the wheels' traction grip M g: the box moves while mu m < grip M.
  const auto pushed = [](double mass) {
    WorldModel world = test::Room(4);
    world.objects = {test::MakeObject(ObjectKind::kBox, {0.4, 0, 0}, 0.075, mass)};
    const double limit = PhysicsOptions{}.wheel_grip * world.robot.mass / world.objects[0].friction;
    world.objects[0].mass = mass * limit;
    Simulation sim(world, 1);
    sim.SetDrive(0.2, 0);
    Advance(sim, 3);
    return sim.Objects()[0].pose.x - 0.4;
  };
  EXPECT_GT(pushed(0.6), 0.2);
  EXPECT_LT(pushed(1.3), 0.01);
}

TEST(Physics, AFrictionlessBoxSlidesOn) {
  // (Sharing out no friction once divided by zero and Box2D aborted on the NaN: found by fuzz_sim.)
  WorldModel world = test::Room(4);
  world.objects = {test::MakeObject(ObjectKind::kBox, {0.4, 0, 0}, 0.075, 0.3)};
  world.objects[0].friction = 0;
  Simulation sim(world, 1);
  sim.SetDrive(0.2, 0);
  Advance(sim, 2);
  sim.SetDrive(0, 0);
  Advance(sim, 1);
  const double x = sim.Objects()[0].pose.x;
  Advance(sim, 1);
  EXPECT_GT(sim.Objects()[0].pose.x, x + 0.05);  // nothing holds it
}

TEST(Physics, SameSeedSameRun) {
  WorldModel world = test::Room(1);
  world.objects = {test::MakeObject(ObjectKind::kCan, {0.5, 0.05, 0})};
  PhysicsOptions noisy;
  noisy.wheels.encoder_noise = 0.05;
  auto run = [&](uint64_t seed) {
    Simulation sim(world, seed, noisy);
    sim.SetDrive(0.5, 0.7);
    Advance(sim, 4);
    return std::tuple{sim.RobotPose(), sim.TicksLeft(), sim.TicksRight(), sim.Objects()[0].pose};
  };
  EXPECT_EQ(run(3), run(3));
  EXPECT_NE(std::get<1>(run(3)), std::get<1>(run(4)));
}

}  // namespace
}  // namespace mbl
