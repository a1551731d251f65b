#include "batch/stats.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <vector>

namespace mbl::batch {
namespace {

TEST(FisherExact, LadyTastingTea) {
  // Fisher's own example: 3 of 4 cups right against 1 of 4; two-sided p = 34/70.
  EXPECT_NEAR(FisherExact(3, 4, 1, 4), 34.0 / 70, 1e-12);
  EXPECT_NEAR(FisherExact(4, 4, 0, 4), 2.0 / 70, 1e-12);
  EXPECT_DOUBLE_EQ(FisherExact(5, 10, 5, 10), 1.0);
}

TEST(FisherExact, TenOfTenAgainstFourOfTen) {
  // P = sum of tables at most as likely as a=10 (K=14, n1=n2=10): C(10,a)C(10,14-a)/C(20,14).
  const auto p = [](int x) { return std::tgamma(11.0) / (std::tgamma(x + 1.0) * std::tgamma(11.0 - x)); };
  const double all = std::tgamma(21.0) / (std::tgamma(15.0) * std::tgamma(7.0));
  const double expected = (p(10) * p(4) + p(4) * p(10)) / all;  // the two tails, a = 10 and a = 4
  EXPECT_NEAR(FisherExact(10, 10, 4, 10), expected, 1e-12);
  EXPECT_LT(FisherExact(10, 10, 4, 10), 0.05);
}

// U's distribution by enumerating every way to split the pooled ranks.
double BruteForceP(const std::vector<double>& x, const std::vector<double>& y) {
  std::vector<double> pooled = x;
  pooled.insert(pooled.end(), y.begin(), y.end());
  const size_t m = x.size(), n = pooled.size();
  const double u_obs = MannWhitneyU(x, y).u, mean = static_cast<double>(m * y.size()) / 2;
  int extreme = 0, total = 0;
  for (unsigned mask = 0; mask < (1u << n); ++mask) {
    if (static_cast<size_t>(__builtin_popcount(mask)) != m) continue;
    std::vector<double> a, b;
    for (size_t i = 0; i < n; ++i) ((mask >> i) & 1 ? a : b).push_back(pooled[i]);
    const double u = MannWhitneyU(a, b).u;
    ++total;
    if (std::abs(u - mean) >= std::abs(u_obs - mean) - 1e-9) ++extreme;
  }
  return static_cast<double>(extreme) / total;
}

TEST(MannWhitney, ExactMatchesEnumeration) {
  const std::vector<double> x = {1.2, 3.4, 2.2, 8.0, 5.5}, y = {4.1, 9.9, 7.7, 6.3, 10.5, 12.0};
  const MannWhitney r = MannWhitneyU(x, y);
  EXPECT_TRUE(r.exact);
  EXPECT_DOUBLE_EQ(r.u, 4);  // the pairs x > y: 5.5 > 4.1, and 8.0 > 4.1, 6.3, 7.7
  EXPECT_NEAR(r.p, BruteForceP(x, y), 1e-12);
}

TEST(MannWhitney, NormalApproximationWithTiesIsCloseToEnumeration) {
  const std::vector<double> x = {1, 2, 2, 3, 5, 6, 6}, y = {4, 6, 7, 8, 8, 9};
  const MannWhitney r = MannWhitneyU(x, y);
  EXPECT_FALSE(r.exact);
  EXPECT_NEAR(r.p, BruteForceP(x, y), 0.02);
}

TEST(MannWhitney, SameSamplesAreNotDifferent) {
  EXPECT_DOUBLE_EQ(MannWhitneyU({1, 2, 3}, {1, 2, 3}).p, 1.0);
  EXPECT_DOUBLE_EQ(MannWhitneyU({}, {1, 2}).p, 1.0);
  EXPECT_DOUBLE_EQ(MannWhitneyU({4, 4}, {4, 4, 4}).p, 1.0);
  std::vector<double> a(40), b(40);
  std::iota(a.begin(), a.end(), 0.0);
  std::iota(b.begin(), b.end(), 100.0);
  EXPECT_LT(MannWhitneyU(a, b).p, 1e-10);
}

TEST(Holm, StepDown) {
  const std::vector<double> adjusted = Holm({0.01, 0.04, 0.03, 0.5});
  EXPECT_NEAR(adjusted[0], 0.04, 1e-12);  // 4 x 0.01
  EXPECT_NEAR(adjusted[2], 0.09, 1e-12);  // 3 x 0.03
  EXPECT_NEAR(adjusted[1], 0.09, 1e-12);  // max(2 x 0.04, 0.09)
  EXPECT_NEAR(adjusted[3], 0.5, 1e-12);
}

TEST(ScheduleEfficiency, TheLongestJobBoundsIt) {
  EXPECT_DOUBLE_EQ(ScheduleEfficiency({1, 1, 1, 1}, 2), 1.0);
  EXPECT_DOUBLE_EQ(ScheduleEfficiency({1, 1, 1, 1}, 8), 0.5);  // 4 of 8 workers idle
  // Longest first: 3 | 2+1 on two workers, makespan 3, 6 / (2 x 3).
  EXPECT_DOUBLE_EQ(ScheduleEfficiency({1, 2, 3}, 2), 1.0);
  EXPECT_DOUBLE_EQ(ScheduleEfficiency({10, 1, 1}, 3), 12.0 / 30);
}

}  // namespace
}  // namespace mbl::batch
