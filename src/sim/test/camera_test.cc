#include "sim/camera.h"

#include <gtest/gtest.h>

#include <cmath>

#include "robot/camera_model.h"
#include "sim/test/sim_test_util.h"

namespace mbl {
namespace {

constexpr Rgb kFloor{90, 90, 90};

CameraSpec Spec(double height = 0.072) {
  CameraSpec c;
  c.position = {0, 0, height};
  return c;
}

Rgb Pixel(const Image& im, int col, int row) {
  const size_t k = (static_cast<size_t>(row) * im.width + col) * 3;
  return {im.rgb[k], im.rgb[k + 1], im.rgb[k + 2]};
}

// The first floor row below the wall in a column (scanning up from the bottom).
int FirstFloorRow(const Image& im, int col) {
  int r = im.height - 1;
  while (r >= 0 && Pixel(im, col, r) == kFloor) --r;
  return r + 1;
}

// The row whose pixel centre is the first below image coordinate v.
int RowBelow(double v) { return static_cast<int>(std::floor(v + 0.5)); }

class WallBoundary : public testing::TestWithParam<double> {};

// A wall 1.5 m ahead: its floor edge must be where the pinhole model (CameraModel) puts it, in
// every column — a tilted camera's columns are not azimuths, so this checks the exact method.
TEST_P(WallBoundary, FloorEdgeAtPinholeRow) {
  const double tilt = DegToRad(GetParam());
  const double face = 1.5 - 0.01;
  const RayCaster caster({test::MakeWall({1.5, -20}, {1.5, 20}, 0.3)});
  const CameraSpec spec = Spec();
  CameraRenderer renderer(spec);
  Image im;
  renderer.Render(caster, {}, {{0, 0}, spec.position.z, 0, tilt}, kFloor, im);
  ASSERT_EQ(im.width, 160);
  ASSERT_EQ(im.height, 120);
  const CameraModel model(spec, 0, tilt);
  for (int col : {0, 20, 79, 80, 121, 159}) {
    // The floor edge point (face, y, 0) that projects into this column: its depth along the
    // optical axis is face cos(tilt) - h sin(tilt), and u = cx - f y / depth.
    const double depth = face * std::cos(tilt) - spec.position.z * std::sin(tilt);
    const double y = (80 - (col + 0.5)) * depth / model.Focal();
    const auto uv = model.Project({face, y, 0});
    ASSERT_TRUE(uv);
    EXPECT_NEAR(uv->x, col + 0.5, 1e-6);
    EXPECT_NEAR(FirstFloorRow(im, col), RowBelow(uv->y), 1) << "column " << col;
    EXPECT_EQ(FirstFloorRow(im, col), RowBelow(uv->y)) << "column " << col;
    // The wall is lit grey above its floor edge, up to its top.
    const Rgb wall = Pixel(im, col, RowBelow(uv->y) - 2);
    EXPECT_NE(wall, kFloor);
    EXPECT_NE(wall, kSkyColour);
  }
}

INSTANTIATE_TEST_SUITE_P(Tilts, WallBoundary, testing::Values(0.0, -5.0, -20.0, 5.0));

// Uneven light: a wall along x = 1, midway between two rows of ceiling lights 2 m apart; across
// the wall its brightness follows the lighting formula column by column, the floor before it is
// lit alike, and nothing moves.
TEST(Camera, LightingVariesAcrossAWallAndLeavesTheGeometry) {
  const RayCaster caster({test::MakeWall({1.0, -20}, {1.0, 20}, 0.3)});
  const CameraSpec spec = Spec();
  CameraRenderer even(spec), uneven(spec);
  uneven.SetLighting(0.3, 2.0);
  Image a, b;
  even.Render(caster, {}, {{0, 0}, spec.position.z, 0, 0}, kFloor, a);
  uneven.Render(caster, {}, {{0, 0}, spec.position.z, 0, 0}, kFloor, b);
  const CameraModel model(spec, 0, 0);
  const int row = 58;  // on the wall in every column (its floor edge is below row 66)
  for (int col : {0, 40, 80, 120, 159}) {
    EXPECT_EQ(Pixel(b, col, FirstFloorRow(a, col) - 1)[0] > Pixel(b, col, FirstFloorRow(a, col))[0],
              Pixel(a, col, FirstFloorRow(a, col) - 1)[0] > Pixel(a, col, FirstFloorRow(a, col))[0])
        << col;  // the wall's foot where it was
    const double face = 1.0 - 0.01;
    const double y = (80 - (col + 0.5)) * face / model.Focal();
    const double sx = std::sin(kPi * face / 2), sy = std::sin(kPi * y / 2);
    const double light = 1 - 0.3 * 0.5 * (sx * sx + sy * sy);
    EXPECT_NEAR(Pixel(b, col, row)[0], Pixel(a, col, row)[0] * light, 1.0) << col;
  }
  // The floor is lit by the same lights: at a wall's foot as the wall, so its contrast stays.
  for (int col : {0, 80, 159}) {
    const int foot = FirstFloorRow(a, col);
    const double ratio_even = static_cast<double>(Pixel(a, col, foot - 1)[0]) / Pixel(a, col, foot)[0];
    const double ratio_lit = static_cast<double>(Pixel(b, col, foot - 1)[0]) / Pixel(b, col, foot)[0];
    EXPECT_NEAR(ratio_lit, ratio_even, 0.03) << col;
  }
  // The floor right below the camera (x about 0.3 m: near a row of lights) is brighter than the
  // floor at the wall's foot (x = 1, midway).
  EXPECT_GT(Pixel(b, 80, 119)[0], Pixel(b, 80, FirstFloorRow(a, 80))[0] + 10);
}

// An oblique wall seen by a camera tilted 20 degrees down, turned 30 degrees: the floor edge in
// each column is where the floor point of that column's pixels crosses the wall face.
TEST(Camera, ObliqueWallEdgeIsExact) {
  const double tilt = DegToRad(-20), yaw = DegToRad(30);
  const Vec2 a{0.3, 1.6}, b{1.6, -0.4};
  const RayCaster caster({test::MakeWall(a, b, 0.3)});
  const CameraSpec spec = Spec(0.1);
  CameraRenderer renderer(spec);
  Image im;
  const Vec2 cam{-0.2, 0.1};
  renderer.Render(caster, {}, {cam, spec.position.z, yaw, tilt}, kFloor, im);
  // The wall's near face, as a line n . p = c in the world.
  const Vec2 dir = (1 / Norm(b - a)) * (b - a);
  Vec2 n{-dir.y, dir.x};
  if (Dot(n, cam - a) < 0) n = -1.0 * n;
  const double c = Dot(n, a) + 0.01;
  const CameraModel model(spec, 0, tilt);
  const Pose2 robot{cam.x, cam.y, yaw};
  int checked = 0;
  for (int col = 0; col < im.width; col += 7) {
    auto side = [&](double v) {  // > 0 while the floor point is on the camera's side
      const auto p = model.FloorPoint(col + 0.5, v);
      return p ? Dot(n, robot.ToWorld(*p)) - c : -1.0;
    };
    if (side(im.height) <= 0 || side(0) > 0) continue;
    double lo = 0, hi = im.height;  // side(lo) <= 0 < side(hi)
    for (int k = 0; k < 60; ++k) {
      const double mid = 0.5 * (lo + hi);
      (side(mid) > 0 ? hi : lo) = mid;
    }
    EXPECT_NEAR(FirstFloorRow(im, col), RowBelow(hi), 1) << "column " << col;
    ++checked;
  }
  EXPECT_GT(checked, 10);
}

TEST(Camera, CanIsRedWhereExpectedAndPanMovesIt) {
  const RayCaster caster({test::MakeWall({3, -20}, {3, 20}, 0.3)});
  const std::vector<WorldObject> objects = {test::MakeObject(ObjectKind::kCan, {0.8, 0.1, 0})};
  CameraSpec spec = Spec();
  spec.tilt = DegToRad(-5);
  CameraRenderer renderer(spec);
  auto red_centroid = [&](double pan, Image& im) {
    renderer.Render(caster, objects, {{0, 0}, spec.position.z, pan, spec.tilt}, kFloor, im);
    double sum = 0;
    int count = 0;
    for (int r = 0; r < im.height; ++r)
      for (int c = 0; c < im.width; ++c) {
        const Rgb p = Pixel(im, c, r);
        if (p[0] > 80 && p[0] > 3 * p[1] && p[0] > 3 * p[2]) {  // red, however shaded
          sum += c + 0.5;
          ++count;
        }
      }
    return count ? sum / count : -1.0;
  };
  Image im;
  const double c0 = red_centroid(0, im);
  // Where the model puts the can's centre (half-way up, on its near side).
  const CameraModel model(spec, 0, spec.tilt);
  const auto uv = model.Project({0.8 - 0.033, 0.1, 0.06});
  ASSERT_TRUE(uv);
  const Rgb centre = Pixel(im, static_cast<int>(uv->x), static_cast<int>(uv->y));
  EXPECT_GT(centre[0], 80);
  EXPECT_GT(centre[0], 3 * centre[1]);
  EXPECT_NEAR(c0, model.Project({0.8, 0.1, 0.06})->x, 1.0);
  // Its base sits on the floor where the model says.
  const auto base = model.Project({0.8 - 0.033, 0.1, 0});
  EXPECT_EQ(FirstFloorRow(im, static_cast<int>(uv->x)), RowBelow(base->y));
  // Panning left by 10 degrees moves the can to the right.
  const CameraModel panned(spec, DegToRad(10), spec.tilt);
  const double c1 = red_centroid(DegToRad(10), im);
  EXPECT_GT(c1, c0 + 15);
  EXPECT_NEAR(c1, panned.Project({0.8, 0.1, 0.06})->x, 1.0);
}

TEST(Camera, TopsAreSeenFromAbove) {
  // A camera above a low box sees its top between its face and the floor behind it.
  const RayCaster caster({});
  const std::vector<WorldObject> objects = {test::MakeObject(ObjectKind::kBox, {0.6, 0, 0}, 0.1)};
  CameraSpec spec = Spec(0.3);
  spec.tilt = DegToRad(-30);
  CameraRenderer renderer(spec);
  Image im;
  renderer.Render(caster, objects, {{0, 0}, 0.3, 0, spec.tilt}, kFloor, im);
  const CameraModel model(spec, 0, spec.tilt);
  const auto top_mid = model.Project({0.6, 0, 0.12});
  ASSERT_TRUE(top_mid);
  EXPECT_EQ(Pixel(im, 80, static_cast<int>(top_mid->y)), objects[0].colour);
}

}  // namespace
}  // namespace mbl
