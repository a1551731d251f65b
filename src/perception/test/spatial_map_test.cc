// Spatial map on synthetic rays: binning, fusion, memory under turning and driving, derived bins.
#include "perception/spatial_map.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include <cmath>
#include <vector>

namespace mbl {
namespace {

constexpr double kInf = INFINITY;

// Camera-like rays: for bearings from..to (deg) the floor ends at range(bearing) (m).
template <typename F>
std::vector<FloorRay> Rays(double from, double to, F&& range, bool obstacle = true) {
  std::vector<FloorRay> rays;
  for (double deg = from; deg <= to + 1e-9; deg += 0.4) {
    const double r = range(deg), a = DegToRad(deg);
    rays.push_back({{r * std::cos(a), r * std::sin(a)}, obstacle});
  }
  return rays;
}

// A wall across the view at x = distance (robot frame).
std::vector<FloorRay> WallAt(double distance, double from = -30, double to = 30) {
  return Rays(from, to, [&](double deg) { return distance / std::cos(DegToRad(deg)); });
}

TEST(SpatialMap, StartsUnknown) {
  SpatialMap map;
  map.Update({}, {}, {});
  for (int b = 0; b < kBins; ++b) {
    EXPECT_EQ(map.RangeMm()[static_cast<size_t>(b)], kNothingMm);
    EXPECT_EQ(map.BoundaryMm(b), kNothingMm);
    EXPECT_EQ(map.Sources()[static_cast<size_t>(b)], Source::kNone);
    EXPECT_EQ(map.UnknownBins()[static_cast<size_t>(b)], 1);
    EXPECT_EQ(map.AccessibleMm()[static_cast<size_t>(b)], 0);
  }
  EXPECT_FALSE(map.AnyInterest());
  EXPECT_DOUBLE_EQ(map.UnknownFraction({-kPi, kPi - 0.01}), 1.0);
}

// A goal already set is kept while no obstacle point comes within the given radius of its way,
// also where the map's stricter accessibility (clearance, known floor) no longer holds.
TEST(SpatialMap, WayClearLooksForObstaclesAlongTheWayOnly) {
  SpatialMap map;
  // A wall parallel to the way, 0.11 m to the left of it (from 0.3 to 1.0 m ahead).
  std::vector<FloorRay> rays;
  for (double x = 0.3; x <= 1.0; x += 0.01) rays.push_back({{x, 0.11}, true});
  map.Update({}, rays, {});
  const double radius = 0.093;
  EXPECT_TRUE(map.WayClear({0.9, 0}, radius));
  EXPECT_FALSE(map.IsAccessible({0.9, 0}));  // 0.11 m is inside radius plus clearance
  EXPECT_FALSE(map.WayClear({0.9, 0}, 0.12));
  EXPECT_FALSE(map.WayClear({0.9, 0.05}, radius));  // a way nearer the wall
  EXPECT_TRUE(map.WayClear({0.2, 0}, 0.12));        // stops short of the wall's start
  EXPECT_TRUE(map.WayClear({0, -0.5}, radius));     // nothing is known there, nothing blocks
  // An obstacle beyond the point, within the radius of the point itself, blocks it.
  map.Update({}, WallAt(1.0), {});
  EXPECT_FALSE(map.WayClear({0.95, 0}, radius));
  EXPECT_TRUE(map.WayClear({0.85, 0}, radius));
}

TEST(SpatialMap, BinsAreDegreesAnticlockwiseFromTheHeading) {
  EXPECT_EQ(BinOf(0), 0);
  EXPECT_EQ(BinOf(DegToRad(90)), 90);
  EXPECT_EQ(BinOf(DegToRad(-90)), 270);
  // Any bearing gets a bin without undefined behaviour (a robot file may name 1e308 degrees).
  EXPECT_EQ(BinOf(DegToRad(720.0 * 1e9 + 90)), 90);
  EXPECT_GE(BinOf(1e308), 0);
  EXPECT_LT(BinOf(1e308), static_cast<int>(kBins));
  EXPECT_EQ(BinOf(std::nan("")), 0);
  EXPECT_EQ(BinOf(std::numeric_limits<double>::infinity()), 0);
  EXPECT_EQ(BinOf(DegToRad(-0.4)), 0);
  EXPECT_EQ(BinOf(DegToRad(-0.6)), 359);
  EXPECT_NEAR(BearingOf(270), DegToRad(-90), 1e-12);
}

TEST(SpatialMap, CameraWallGivesBoundaryAndAccessibility) {
  SpatialMap map;
  const auto rays = WallAt(1.0);
  map.Update({}, rays, {});
  for (int deg = -29; deg <= 29; ++deg) {
    const int b = (deg + 360) % 360;
    EXPECT_EQ(map.Sources()[static_cast<size_t>(b)], Source::kCamera);
    EXPECT_NEAR(map.BoundaryMm(b), 1000 / std::cos(DegToRad(deg)), 10) << deg;
    EXPECT_EQ(map.UnknownBins()[static_cast<size_t>(b)], 0);
  }
  // Straight ahead the centre can go up to the wall less radius and clearance.
  EXPECT_NEAR(map.AccessibleMm()[0], 1000 - 93 - 30, 5);
  EXPECT_TRUE(map.IsAccessible({0.8, 0}));
  EXPECT_FALSE(map.IsAccessible({0.95, 0}));
  EXPECT_FALSE(map.IsAccessible({0, 0.5}));  // never sensed
  EXPECT_EQ(map.UnknownBins()[90], 1);
  EXPECT_NEAR(map.UnknownFraction({DegToRad(-10), DegToRad(10)}), 0.0, 1e-12);
  const SectorAccess ahead = map.Access({DegToRad(-5), DegToRad(5)});
  EXPECT_NEAR(ahead.min, 0.877, 0.01);
  EXPECT_GT(ahead.area, 0);
  // Bearing 80 degrees is unknown; the nearest accessible direction is at the view's edge.
  const auto p = map.NearestAccessiblePoint(DegToRad(80), 0.3);
  ASSERT_TRUE(p);
  EXPECT_GT(std::atan2(p->y, p->x), DegToRad(20));
  EXPECT_LT(std::atan2(p->y, p->x), DegToRad(30));
  EXPECT_FALSE(map.AnyInterest());  // a plain wall has no discontinuity
}

TEST(SpatialMap, PsdFillsBinsTheCameraCannotSee) {
  SpatialMap map;
  const PsdRay left{{0.056, 0.045}, DegToRad(90), 0.3, 2.0};
  const PsdRay right{{0.056, -0.045}, DegToRad(-90), kInf, 2.0};
  const PsdRay psds[] = {left, right};
  map.Update({}, WallAt(1.0), psds);
  const int left_bin = BinOf(std::atan2(0.345, 0.056));
  EXPECT_EQ(map.Sources()[static_cast<size_t>(left_bin)], Source::kPsd);
  EXPECT_NEAR(map.BoundaryMm(left_bin), std::hypot(345, 56), 2);
  const int right_bin = BinOf(std::atan2(-2.045, 0.056));
  EXPECT_EQ(map.Sources()[static_cast<size_t>(right_bin)], Source::kPsdFree);
  EXPECT_EQ(map.BoundaryMm(right_bin), kNothingMm);
  EXPECT_EQ(map.UnknownBins()[static_cast<size_t>(right_bin)], 0);
}

TEST(SpatialMap, PsdIsTrustedOverTheCameraAtRange) {
  SpatialMap map;
  const PsdRay front{{0.06, 0}, 0, 1.94, 2.0};
  map.Update({}, WallAt(1.85), std::span(&front, 1));  // camera a bit short at range
  EXPECT_EQ(map.Sources()[0], Source::kPsd);
  EXPECT_NEAR(map.BoundaryMm(0), 2000, 2);
}

// Updates that change no point skip re-deriving the bins; one that does must not.
TEST(SpatialMap, StandingStillRederivesWhenAnEchoChanges) {
  SpatialMap map;
  const PsdRay far{{0.06, 0}, 0, 1.5, 2.0};
  const PsdRay near{{0.06, 0}, 0, 0.4, 2.0};
  map.Update({}, WallAt(1.6), std::span(&far, 1));
  const int32_t open = map.AccessibleMm()[0];
  map.Update({}, {}, std::span(&far, 1));  // nothing changed
  EXPECT_EQ(map.AccessibleMm()[0], open);
  map.Update({}, {}, std::span(&near, 1));            // still, but something came into the beam
  EXPECT_EQ(map.AccessibleMm()[0], 460 - (93 + 30));  // the echo at 0.46 m less the reach
  EXPECT_LT(map.AccessibleMm()[0], open);
  // The same as a map that saw it at once.
  SpatialMap fresh;
  fresh.Update({}, WallAt(1.6), std::span(&far, 1));
  fresh.Update({}, {}, std::span(&near, 1));
  EXPECT_EQ(map.AccessibleMm(), fresh.AccessibleMm());
  EXPECT_EQ(map.InterestMm(), fresh.InterestMm());
  EXPECT_EQ(map.UnknownBins(), fresh.UnknownBins());
}

TEST(SpatialMap, TurningKeepsPointsRotated) {
  SpatialMap map;
  map.Update({}, WallAt(1.0), {});
  // Turn 90 degrees left in small steps without new camera frames: the wall that was ahead is
  // now on the right (bins around 270).
  for (int step = 1; step <= 30; ++step) map.Update({0, 0, DegToRad(3.0 * step)}, {}, {});
  for (int deg = -25; deg <= 25; ++deg) {
    const int b = (deg - 90 + 360) % 360;
    EXPECT_EQ(map.Sources()[static_cast<size_t>(b)], Source::kCamera) << deg;
    EXPECT_NEAR(map.BoundaryMm(b), 1000 / std::cos(DegToRad(deg)), 12) << deg;
  }
  EXPECT_EQ(map.BoundaryMm(0), kNothingMm);
  EXPECT_EQ(map.AgeMm()[270], 90 * map.Config().turn_age_mm_per_deg);
}

TEST(SpatialMap, DrivingMovesAgesAndExpiresPoints) {
  MapConfig config;
  SpatialMap map(config);
  map.Update({}, WallAt(1.8, -10, 10), {});
  // Drive 0.6 m forward in 1 cm steps (odometry frame = start frame): the wall is now at 1.2 m.
  for (int step = 1; step <= 60; ++step) map.Update({0.01 * step, 0, 0}, {}, {});
  EXPECT_NEAR(map.BoundaryMm(0), 1200, 3);
  EXPECT_NEAR(map.BoundaryMm(5), 1200 / std::cos(DegToRad(5)), 25);
  EXPECT_NEAR(map.AgeMm()[0], 600, 1);
  EXPECT_EQ(map.UnknownBins()[0], 0);
  // Older than stale: unknown again, though the point is still kept.
  for (int step = 61; step <= 80; ++step) map.Update({0.01 * step, 0, 0}, {}, {});
  EXPECT_EQ(map.UnknownBins()[0], 1);
  EXPECT_NEAR(map.BoundaryMm(0), 1000, 3);
  // Past the expiry age the points are gone.
  for (int step = 81; step <= 160; ++step) map.Update({0.01 * step, 0, 0}, {}, {});
  for (int b = 0; b < kBins; ++b) EXPECT_EQ(map.BoundaryMm(b), kNothingMm) << b;
}

TEST(SpatialMap, SidewaysWallStaysDenseWhileDriving) {
  SpatialMap map;
  // A wall on the left at y = 0.4 seen from x = 0.3 .. 1.5 ahead.
  const auto rays = Rays(14.9, 53.1, [](double deg) { return 0.4 / std::sin(DegToRad(deg)); });
  map.Update({}, rays, {});
  for (int step = 1; step <= 30; ++step) map.Update({0.01 * step, 0, 0}, {}, {});
  // After 0.3 m the same wall spans bearings atan(0.4/1.2)..atan(0.4/0.0) with no holes.
  int holes = 0;
  for (int deg = 20; deg <= 85; ++deg) holes += map.BoundaryMm(deg) == kNothingMm;
  EXPECT_EQ(holes, 0);
  for (int deg = 20; deg <= 85; ++deg) {
    const Vec2 p = map.Point(deg);
    EXPECT_NEAR(p.y, 0.4, 0.02) << deg;
  }
}

TEST(SpatialMap, CameraKeepsRememberedObstaclesInItsBlindZone) {
  SpatialMap map;
  // A PSD saw an obstacle 0.15 m ahead; the camera sees floor only from 0.2 m on.
  const PsdRay front{{0.06, 0}, 0, 0.09, 2.0};
  map.Update({}, {}, std::span(&front, 1));
  auto rays = Rays(
      -30, 30, [](double) { return 2.0; }, false);
  for (FloorRay& ray : rays) ray.near = 0.2;
  map.Update({0.001, 0, 0}, rays, {});
  EXPECT_EQ(map.Sources()[0], Source::kPsd);
  EXPECT_NEAR(map.BoundaryMm(0), 149, 2);
  EXPECT_EQ(map.Sources()[5], Source::kCameraFree);
}

TEST(SpatialMap, HorizonDropsFarObstacles) {
  SpatialMap map;
  map.Update({}, WallAt(2.5), {});
  for (int deg = -20; deg <= 20; ++deg) {
    const auto b = static_cast<size_t>((deg + 360) % 360);
    EXPECT_EQ(map.Sources()[b], Source::kCameraFree);
    EXPECT_LE(map.RangeMm()[b], 2000);
  }
}

// Corridor 0.6 m wide along +x with an opening on the left between x = 0.8 and 1.3; the side
// corridor runs to y = 1.5.
std::vector<FloorRay> CorridorWithOpening() {
  return Rays(-30, 30, [](double deg) {
    const double a = DegToRad(deg), c = std::cos(a), s = std::sin(a);
    double r = 1.9 / c;  // end wall
    if (s < 0) r = std::min(r, -0.3 / s);
    if (s > 0) {
      const double x = 0.3 / s * c;  // where the ray meets y = 0.3
      if (x < 0.8 || x > 1.3)
        r = std::min(r, 0.3 / s);
      else
        r = std::min({r, 1.5 / s, 1.3 / c});
    }
    return r;
  });
}

TEST(SpatialMap, OpeningGivesAnAreaOfInterest) {
  SpatialMap map;
  map.Update({}, CorridorWithOpening(), {});
  const auto left = map.Interest(Side::kLeft);
  ASSERT_TRUE(left);
  // The opening's near corner is at bearing atan(0.3/0.8) = 20.6 degrees, 0.85 m away.
  EXPECT_GT(left->bearing, DegToRad(10));
  EXPECT_LT(left->bearing, DegToRad(21));
  EXPECT_GT(left->distance, 0.4);
  EXPECT_LT(left->distance, 0.9);
  EXPECT_GE(left->size, 1);
  EXPECT_FALSE(map.Interest(Side::kRight));
}

TEST(SpatialMap, DeadEndHasNoAreaOfInterest) {
  SpatialMap map;
  const auto rays = Rays(-30, 30, [](double deg) {
    const double a = DegToRad(deg);
    return std::min(1.2 / std::cos(a), 0.3 / std::abs(std::sin(a) + 1e-12));
  });
  map.Update({}, rays, {});
  EXPECT_FALSE(map.AnyInterest());
}

}  // namespace
}  // namespace mbl
