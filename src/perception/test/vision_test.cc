#include "perception/vision.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "perception/test/synthetic_camera.h"

namespace mbl {
namespace {

using test::Render;
using test::SynthScene;

SynthScene WallAhead(double x) { return {{{{x, -4}, {x, 4}}}, {}}; }

// Median distance error of obstacle rays within `half_width` rad of straight ahead.
double AheadError(const Vision& vision, double x, double half_width) {
  std::vector<double> errors;
  for (const FloorRay& ray : vision.Rays()) {
    if (std::abs(std::atan2(ray.end.y, ray.end.x)) > half_width) continue;
    EXPECT_TRUE(ray.obstacle);
    errors.push_back(ray.end.x - x);
  }
  EXPECT_FALSE(errors.empty());
  std::sort(errors.begin(), errors.end());
  return errors.empty() ? 1e9 : errors[errors.size() / 2];
}

TEST(Vision, WallAheadAtOneAndTwoMetres) {
  const CameraSpec spec = *test::TestRobot().camera;
  Vision vision(spec);
  for (double x : {0.5, 1.0, 1.5, 2.0}) {
    vision.Process(Render(WallAhead(x), spec, 0, spec.tilt));
    const double tolerance = x <= 1.0 ? 0.05 : 0.10;
    EXPECT_NEAR(AheadError(vision, x, DegToRad(20)), 0, tolerance) << "wall at " << x;
    // Every column sees it: its base in any column is within tolerance too.
    for (const FloorRay& ray : vision.Rays()) EXPECT_NEAR(ray.end.x, x, 2 * tolerance);
  }
}

TEST(Vision, PannedCameraSeesAWallToTheSide) {
  const CameraSpec spec = *test::TestRobot().camera;
  Vision vision(spec);
  // A wall along y = 0.8 (left), camera panned 90 degrees left.
  vision.Process(Render({{{{-3, 0.8}, {3, 0.8}}}, {}}, spec, DegToRad(90), spec.tilt));
  ASSERT_FALSE(vision.Rays().empty());
  for (const FloorRay& ray : vision.Rays()) {
    EXPECT_TRUE(ray.obstacle);
    EXPECT_NEAR(ray.end.y, 0.8, 0.06);
  }
}

TEST(Vision, OpenFloorIsFreeToTheHorizon) {
  const CameraSpec spec = *test::TestRobot().camera;
  Vision vision(spec);
  vision.Process(Render({}, spec, 0, spec.tilt));
  ASSERT_EQ(vision.Rays().size(), static_cast<size_t>(spec.width));
  for (const FloorRay& ray : vision.Rays()) {
    EXPECT_FALSE(ray.obstacle);
    EXPECT_GT(Norm(ray.end), 1.9);
  }
  EXPECT_FALSE(vision.Goal().visible);
}

TEST(Vision, GoalSideBearingAndDistance) {
  const CameraSpec spec = *test::TestRobot().camera;
  Vision vision(spec);
  struct Case {
    Vec2 at;
    Side side;
  };
  for (const Case& c :
       {Case{{1.0, 0.35}, Side::kLeft}, Case{{0.8, 0.0}, Side::kAhead}, Case{{1.2, -0.5}, Side::kRight}}) {
    SynthScene scene;
    scene.cans.push_back({c.at});
    vision.Process(Render(scene, spec, 0, spec.tilt));
    const GoalObservation& goal = vision.Goal();
    ASSERT_TRUE(goal.visible);
    EXPECT_EQ(goal.side, c.side);
    EXPECT_NEAR(goal.bearing, std::atan2(c.at.y, c.at.x), DegToRad(2));
    EXPECT_NEAR(goal.width, 2 * std::atan(0.033 / Norm(c.at)), DegToRad(1.5));
    ASSERT_TRUE(goal.distance);
    EXPECT_NEAR(*goal.distance, Norm(c.at) - 0.033, 0.06);
  }
}

TEST(Vision, ImagesKeepTheirBuffers) {
  const CameraSpec spec = *test::TestRobot().camera;
  Vision vision(spec);
  vision.Process(Render(WallAhead(1), spec, 0, spec.tilt));
  const uint8_t* raw = vision.Raw().data;
  const uint8_t* edges = vision.Edges().data;
  const uint8_t* mask = vision.GoalMask().data;
  const CameraFrame second = Render(WallAhead(1.5), spec, 0.2, spec.tilt);
  vision.Process(second);
  EXPECT_EQ(vision.Raw().data, raw);
  // Raw is the frame itself (put together again from its planes).
  ASSERT_EQ(vision.Raw().total() * 3, second.image.rgb.size());
  EXPECT_TRUE(std::equal(second.image.rgb.begin(), second.image.rgb.end(), vision.Raw().data));
  EXPECT_EQ(vision.Edges().data, edges);
  EXPECT_EQ(vision.GoalMask().data, mask);
  EXPECT_EQ(vision.Edges().rows, spec.height);
  EXPECT_GT(cv::countNonZero(vision.Edges()), spec.width / 2);
}

}  // namespace
}  // namespace mbl
