#include "sim/raycast.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <random>

#include "sim/test/sim_test_util.h"

namespace mbl {
namespace {

TEST(RayCaster, DistanceToWallAtAngles) {
  // A wall along x = 1 (20 mm thick): its face is at x = 0.99.
  const RayCaster caster({test::MakeWall({1, -5}, {1, 5})});
  for (double deg : {0.0, 10.0, -25.0, 45.0, 60.0}) {
    const double a = DegToRad(deg);
    EXPECT_NEAR(caster.Distance({0, 0}, {std::cos(a), std::sin(a)}, 10, 0.05, {}), 0.99 / std::cos(a), 1e-9) << deg;
  }
  // Facing away, or beyond the range: nothing.
  EXPECT_TRUE(std::isinf(caster.Distance({0, 0}, {-1, 0}, 10, 0.05, {})));
  EXPECT_TRUE(std::isinf(caster.Distance({0, 0}, {1, 0}, 0.5, 0.05, {})));
}

TEST(RayCaster, WallEndsAreCappedByHalfTheThickness) {
  const RayCaster caster({test::MakeWall({1, 0}, {2, 0})});
  EXPECT_NEAR(caster.Distance({0, 0}, {1, 0}, 10, 0.05, {}), 0.99, 1e-9);
}

TEST(RayCaster, ObjectsAndBeamHeight) {
  const RayCaster caster({test::MakeWall({2, -5}, {2, 5})});
  std::vector<WorldObject> objects = {test::MakeObject(ObjectKind::kCan, {1, 0, 0}, 0.05)};
  EXPECT_NEAR(caster.Distance({0, 0}, {1, 0}, 10, 0.05, objects), 0.95, 1e-9);
  // A beam above the can passes over it to the wall.
  EXPECT_NEAR(caster.Distance({0, 0}, {1, 0}, 10, 0.2, objects), 1.99, 1e-9);
  // A box turned by 45 degrees shows its corner.
  objects = {test::MakeObject(ObjectKind::kBox, {1, 0, DegToRad(45)}, 0.1)};
  EXPECT_NEAR(caster.Distance({0, 0}, {1, 0}, 10, 0.05, objects), 1 - 0.1 * std::sqrt(2.0), 1e-9);
}

TEST(RayCaster, CastReportsEntryAndExit) {
  const RayCaster caster({test::MakeWall({1, -5}, {1, 5}, 0.1), test::MakeWall({3, -5}, {3, 5}, 0.5)});
  CastLimits lim;
  lim.max_hits = kMaxRayHits;
  lim.eye_height = 0.2;  // above the first wall: it does not block
  std::array<RayHit, kMaxRayHits> hits;
  const int n = caster.Cast({0, 0}, {1, 0}, lim, {}, hits);
  ASSERT_EQ(n, 2);
  EXPECT_NEAR(hits[0].t_in, 0.99, 1e-12);
  EXPECT_NEAR(hits[0].t_out, 1.01, 1e-12);
  EXPECT_NEAR(hits[0].n_in.x, -1, 1e-12);
  EXPECT_NEAR(hits[0].n_out.x, 1, 1e-12);
  EXPECT_NEAR(hits[1].t_in, 2.99, 1e-12);
  lim.eye_height = 0.05;  // now the first wall blocks
  EXPECT_EQ(caster.Cast({0, 0}, {1, 0}, lim, {}, hits), 1);
}

// The grid walk must find exactly what testing every wall finds (one cell covering everything).
TEST(RayCaster, GridMatchesBruteForceOnRandomWalls) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> pos(-4, 4), ang(-kPi, kPi), len(0.05, 2), h(0.02, 0.4);
  std::vector<Wall> walls;
  for (int k = 0; k < 300; ++k) {
    const Vec2 a{pos(rng), pos(rng)};
    const double t = ang(rng), l = len(rng);
    walls.push_back(test::MakeWall(a, a + l * Vec2{std::cos(t), std::sin(t)}, h(rng)));
  }
  const RayCaster grid(walls, 0.3), brute(walls, 100);
  ASSERT_EQ(brute.CellSize(), 100);
  std::uniform_real_distribution<double> origin(-6, 6);
  for (int k = 0; k < 2000; ++k) {
    const Vec2 o{origin(rng), origin(rng)};
    const double t = ang(rng);
    const Vec2 d{std::cos(t), std::sin(t)};
    CastLimits lim;
    lim.max_distance = 8;
    lim.max_hits = 1 + k % kMaxRayHits;
    lim.eye_height = 0.1 + 0.1 * (k % 3);
    lim.max_slope = 0.05 * (k % 4);
    std::array<RayHit, kMaxRayHits> a{}, b{};
    const int na = grid.Cast(o, d, lim, {}, a), nb = brute.Cast(o, d, lim, {}, b);
    ASSERT_EQ(na, nb) << k;
    for (int j = 0; j < na; ++j) {
      EXPECT_EQ(a[j].t_in, b[j].t_in) << k << " " << j;
      EXPECT_EQ(a[j].t_out, b[j].t_out) << k << " " << j;
    }
  }
}

}  // namespace
}  // namespace mbl
