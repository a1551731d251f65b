// The push application's eyes against the simulator's camera: where it puts the box and the
// target's post, with ideal and with realistic sensors.
#include "push/sight.h"

#include <gtest/gtest.h>

#include <cmath>

#include "push/push.h"
#include "sim/noise.h"
#include "sim/scene_build.h"
#include "sim/sim_robot.h"
#include "sim/test/sim_test_util.h"

namespace mbl::push {
namespace {

// The first camera frame of a robot at the origin facing +x, with `objects` in a 6 m room.
CameraFrame FirstFrame(std::vector<WorldObject> objects, const std::string& noise = "ideal", uint64_t seed = 1) {
  WorldModel world = test::Room(3);
  world.walls = {};  // (nothing but the objects: the walls' own colour is checked elsewhere)
  world.objects = std::move(objects);
  SimRobotOptions options;
  options.seed = seed;
  options.SetNoise(*NoiseProfile(noise));
  SimRobot robot(world, options);
  for (int k = 0; k < 100; ++k) {
    SensorData data = robot.Sense();
    if (data.camera) return *data.camera;
    robot.Act({});
  }
  ADD_FAILURE() << "no camera frame";
  return {};
}

WorldObject Box(Vec2 at, double turn = 0) {
  WorldObject box = MakeBox({at.x, at.y, turn}, "push-box");
  box.radius = kBoxSide / 2;
  box.height = 0.06;
  box.colour = kPushBoxColour;
  return box;
}

TEST(PushSight, PutsTheBoxWhereItStands) {
  for (const std::string noise : {"ideal", "realistic"}) {
    for (const Vec2 at : {Vec2{0.5, 0}, Vec2{1.0, 0.3}, Vec2{1.6, -0.4}, Vec2{2.2, 0.2}}) {
      const auto s = SeeBox(FirstFrame({Box(at)}, noise), test::TestRobot(), kBoxSide);
      ASSERT_TRUE(s) << noise << " " << at.x;
      EXPECT_FALSE(s->close);
      // Within 5 % of the distance (the foot's row is a pixel: a centimetre at 1 m, 5 at 2 m).
      EXPECT_LT(Norm(s->at - at), 0.02 + 0.05 * Norm(at)) << noise << " at " << at.x << "," << at.y;
      EXPECT_NEAR(s->bearing, std::atan2(at.y, at.x), DegToRad(3)) << noise;
      // The box stands square to the x axis: its front face is turned against the line of sight
      // by the bearing.
      EXPECT_NEAR(s->face, -std::atan2(at.y, at.x), DegToRad(12)) << noise << " at " << at.x << "," << at.y;
    }
  }
}

TEST(PushSight, SeesWhichWayTheFaceIsTurned) {
  const auto s = SeeBox(FirstFrame({Box({0.8, 0}, DegToRad(30))}), test::TestRobot(), kBoxSide);
  ASSERT_TRUE(s);
  // Turned 30 degrees the box shows two faces; the wider one, turned 30 degrees, dominates.
  EXPECT_NEAR(std::abs(s->face), DegToRad(30), DegToRad(15));
}

TEST(PushSight, ABoxAgainstTheFrontIsClose) {
  const auto s = SeeBox(FirstFrame({Box({0.093 + kBoxSide / 2 + 0.005, 0})}), test::TestRobot(), kBoxSide);
  ASSERT_TRUE(s);
  EXPECT_TRUE(s->close);
  EXPECT_NEAR(s->bearing, 0, DegToRad(2));
}

TEST(PushSight, PutsTheTargetsPostWhereItStands) {
  for (const std::string noise : {"ideal", "realistic"}) {
    for (const Vec2 at : {Vec2{0.8, 0.1}, Vec2{1.5, -0.3}, Vec2{2.5, 0.5}}) {
      const auto s =
          SeeTarget(FirstFrame({MakePost(at, kTargetColour)}, noise), test::TestRobot(), kPostHeight, kPostDiameter);
      ASSERT_TRUE(s) << noise << " " << at.x;
      EXPECT_LT(Norm(s->at - at), 0.03 + 0.04 * Norm(at)) << noise << " at " << at.x << "," << at.y;
    }
  }
}

TEST(PushSight, TheBoxBeforeThePostHidesOnlyItsFoot) {
  // Pushing towards the target, the box hides the post's foot: the top still places it.
  const Vec2 post{1.4, 0};
  const auto s = SeeTarget(FirstFrame({Box({0.5, 0}), MakePost(post, kTargetColour)}), test::TestRobot(), kPostHeight,
                           kPostDiameter);
  ASSERT_TRUE(s);
  EXPECT_LT(Norm(s->at - post), 0.08);
}

TEST(PushSight, APostTooNearForItsTopIsPlacedByItsWidth) {
  // Pushing the box against the post, the post's top is out of the image and the box hides its foot.
  const Vec2 post{0.093 + kBoxSide + 0.03 + 0.01, 0.02};
  const auto s = SeeTarget(FirstFrame({Box({0.093 + kBoxSide / 2 + 0.005, 0}), MakePost(post, kTargetColour)}),
                           test::TestRobot(), kPostHeight, kPostDiameter);
  ASSERT_TRUE(s);
  EXPECT_LT(Norm(s->at - post), 0.03);
}

TEST(PushSight, NothingOfTheirColoursIsNothing) {
  WorldObject can = MakeCan({0.8, 0, 0});
  const CameraFrame frame = FirstFrame({can, MakePost({1.2, 0.3}, {220, 30, 30})});
  EXPECT_FALSE(SeeBox(frame, test::TestRobot(), kBoxSide));
  EXPECT_FALSE(SeeTarget(frame, test::TestRobot(), kPostHeight, kPostDiameter));
}

}  // namespace
}  // namespace mbl::push
