#include "robot/geometry.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/rng.h"

namespace mbl {
namespace {

TEST(Geometry, FastAtan2MatchesLibmEverywhere) {
  Rng rng(7);
  const auto uniform = [&](double lo, double hi) { return lo + (hi - lo) * rng.Uniform01(); };
  double worst = 0;
  for (int i = 0; i < 200000; ++i) {
    // Mixed scales, both signs, and points near the axes and diagonals.
    const double scale = std::pow(10.0, uniform(-6, 6));
    double x = scale * uniform(-1, 1), y = scale * uniform(-1, 1);
    if (i % 4 == 1) y = x * (1 + 1e-9 * uniform(-1, 1));
    if (i % 4 == 2) y = 1e-12 * x;
    worst = std::max(worst, std::abs(FastAtan2(y, x) - std::atan2(y, x)));
  }
  EXPECT_LT(worst, 1e-15);  // (one ulp of pi is 4.4e-16)
}

TEST(Geometry, FastAtan2EdgeCasesAreLibms) {
  for (const double y : std::initializer_list<double>{0.0, -0.0, 1.0, -1.0, HUGE_VAL, -HUGE_VAL}) {
    for (const double x : std::initializer_list<double>{0.0, -0.0, 1.0, -1.0, HUGE_VAL, -HUGE_VAL}) {
      EXPECT_DOUBLE_EQ(FastAtan2(y, x), std::atan2(y, x)) << y << ", " << x;
      EXPECT_EQ(std::signbit(FastAtan2(y, x)), std::signbit(std::atan2(y, x))) << y << ", " << x;
    }
  }
  EXPECT_TRUE(std::isnan(FastAtan2(NAN, 1.0)));
  EXPECT_DOUBLE_EQ(FastAtan2(1, 1), kPi / 4);
  EXPECT_DOUBLE_EQ(FastAtan2(-1, -1), -3 * kPi / 4);
}

}  // namespace
}  // namespace mbl
