#include "core/selector.h"

#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "test_vocabulary.h"

namespace mbl {
namespace {

using testing::TestVocabulary;

struct Fixture {
  explicit Fixture(std::string_view text)
      : table(RuleTable::Parse(text, "t.mbt", TestVocabulary())),
        schema(*TestVocabulary().monitors),
        selector(table, schema),
        values(schema) {}
  void Set(const char* name, bool v) { values.SetBool(schema.slot(*schema.Find(name)), v); }
  void Set(const char* name, double v) { values.SetScalar(schema.slot(*schema.Find(name)), static_cast<float>(v)); }
  Decision Select(uint64_t seed = 1) {
    Rng rng(seed);
    Decision d;
    selector.Select(values, rng, d);
    return d;
  }
  RuleTable table;
  const MonitorSchema& schema;
  Selector selector;
  MonitorValues values;
};

TEST(Selector, SupportDecidesApplicability) {
  Fixture f("GO 1 1 A B\nLEFT 1 1 A !B\nRIGHT 1 1 !A\n- 1 1\n");
  f.Set("A", true);
  const Decision d = f.Select();
  EXPECT_EQ(d.status[0], RuleStatus::kNotApplicable);
  EXPECT_NE(d.status[1], RuleStatus::kNotApplicable);
  EXPECT_EQ(d.status[2], RuleStatus::kNotApplicable);
  EXPECT_NE(d.status[3], RuleStatus::kNotApplicable);
  EXPECT_EQ(d.competing, 2);
}

TEST(Selector, HighestLevelWinsAbsolutely) {
  Fixture f("GO 0 1000\nLEFT 50 1\nRIGHT 50 3\nRL180 100 1 A\n");
  Decision d = f.Select();
  EXPECT_EQ(d.status[0], RuleStatus::kApplicable);  // applicable but out-levelled
  EXPECT_EQ(d.level, 50);
  EXPECT_DOUBLE_EQ(d.Probability(1), 0.25);
  EXPECT_DOUBLE_EQ(d.Probability(2), 0.75);
  EXPECT_DOUBLE_EQ(d.Probability(0), 0.0);
  f.Set("A", true);
  d = f.Select();
  EXPECT_EQ(d.chosen, 3);
  EXPECT_EQ(d.status[3], RuleStatus::kChosen);
  EXPECT_EQ(d.status[1], RuleStatus::kApplicable);
  EXPECT_DOUBLE_EQ(d.Probability(3), 1.0);
  EXPECT_EQ(f.selector.ChosenAction(d), "RL180");
}

TEST(Selector, ZeroWeightRulesDropOutAndDoNotHoldTheLevel) {
  // The level-100 rule has weight 0 where X >= 10, so level 50 competes.
  Fixture f("GO 100 =X:5@0,0@10\nLEFT 50 2\nRIGHT 100 0\n");
  f.Set("X", 20.0);
  Decision d = f.Select();
  EXPECT_EQ(d.status[0], RuleStatus::kZeroWeight);
  EXPECT_EQ(d.status[2], RuleStatus::kZeroWeight);
  EXPECT_EQ(d.chosen, 1);
  EXPECT_EQ(d.level, 50);
  f.Set("X", 5.0);
  d = f.Select();
  EXPECT_EQ(d.chosen, 0);
  EXPECT_DOUBLE_EQ(d.Weight(0), 2.5);
}

TEST(Selector, RulesAtTheLargestWeightShareTheWheelFairly) {
  // Two rules at kMaxWeight: their total stays finite, each has probability 1/2, and both win.
  Fixture f("LEFT 5 1000000\nRIGHT 5 1000000\n");
  int left = 0;
  for (uint64_t seed = 1; seed <= 400; ++seed) {
    const Decision d = f.Select(seed);
    ASSERT_TRUE(std::isfinite(d.total_weight));
    EXPECT_DOUBLE_EQ(d.Probability(0), 0.5);
    EXPECT_DOUBLE_EQ(d.Probability(1), 0.5);
    left += d.chosen == 0;
  }
  EXPECT_GT(left, 150);
  EXPECT_LT(left, 250);
}

TEST(Selector, NoRuleLeftMeansContinue) {
  Fixture f("GO 1 1 A\nLEFT 1 0\n");
  const Decision d = f.Select();
  EXPECT_EQ(d.chosen, -1);
  EXPECT_EQ(d.competing, 0);
  EXPECT_EQ(d.draw, -1);
  EXPECT_EQ(f.selector.ChosenAction(d), "-");
}

TEST(Selector, WeightFunctionsInterpolateAndExtrapolate) {
  Fixture f("GO 1 =X:130@10,50@30,20@60,10@100\n");
  for (auto [x, w] :
       std::vector<std::pair<double, double>>{{-5, 130}, {10, 130}, {20, 90}, {45, 35}, {100, 10}, {500, 10}}) {
    f.Set("X", x);
    EXPECT_DOUBLE_EQ(f.Select().Weight(0), w) << "X = " << x;
  }
  f.Set("X", std::nan(""));
  EXPECT_EQ(f.Select().status[0], RuleStatus::kZeroWeight);
}

TEST(Selector, SameSeedSameDraws) {
  Fixture f("GO 1 1\nLEFT 1 2\nRIGHT 1 3\nRL180 1 4\n");
  auto run = [&](uint64_t seed) {
    Rng rng(seed);
    Decision d;
    std::vector<int> chosen;
    for (int i = 0; i < 200; ++i) {
      f.selector.Select(f.values, rng, d);
      chosen.push_back(d.chosen);
    }
    return chosen;
  };
  EXPECT_EQ(run(42), run(42));
  EXPECT_NE(run(42), run(43));
}

TEST(Selector, RngIsPlatformExact) {
  // mt19937_64's 10000th output is fixed by the C++ standard; our [0,1) mapping is ours.
  Rng rng(5489);
  for (int i = 0; i < 9999; ++i) rng.Next();
  EXPECT_EQ(rng.Next(), 9981545732273789042ull);
  Rng a(7);
  EXPECT_EQ(a.Uniform01(), static_cast<double>(std::mt19937_64(7)() >> 11) * 0x1.0p-53);
}

// Chi-square goodness of fit of 200,000 fixed-seed draws against the expected probabilities.
TEST(Selector, WheelOfFortuneFrequenciesMatchProbabilities) {
  Fixture f("GO 5 1\nLEFT 5 2.5\nRIGHT 5 0.5\nRL180 5 6\n- 5 =X:1@0,3@1\nGO 1 100\n");
  f.Set("X", 0.5);  // weight 2
  const std::vector<double> expected_p = {1 / 12.0, 2.5 / 12.0, 0.5 / 12.0, 6 / 12.0, 2 / 12.0, 0};
  constexpr int kDraws = 200000;
  std::vector<int> counts(6, 0);
  Rng rng(2024);
  Decision d;
  f.selector.Evaluate(f.values, d);
  for (int r = 0; r < 6; ++r) EXPECT_NEAR(d.Probability(r), expected_p[r], 1e-12);
  for (int i = 0; i < kDraws; ++i) {
    f.selector.Draw(rng, d);
    ++counts[d.chosen];
  }
  EXPECT_EQ(counts[5], 0);
  double chi2 = 0;
  for (int r = 0; r < 5; ++r) {
    const double e = expected_p[r] * kDraws;
    chi2 += (counts[r] - e) * (counts[r] - e) / e;
  }
  // 4 degrees of freedom: the 99.9th percentile of chi-square is 18.47.
  EXPECT_LT(chi2, 18.47) << "counts " << counts[0] << " " << counts[1] << " " << counts[2] << " " << counts[3];
}

TEST(Selector, SupportsAcrossManyWords) {
  // 200 boolean monitors: a rule's support spans several 64-bit words.
  MonitorRegistry<testing::Nothing> reg;
  for (int i = 0; i < 200; ++i) {
    reg.Add(MonitorInfo{"M" + std::to_string(i), MonitorKind::kBool, "", "", {}},
            [](const testing::Nothing&, const MonitorValues&) { return 0.0; });
  }
  const Vocabulary vocab{&reg.schema(), &testing::TestActions()};
  const RuleTable t = RuleTable::Parse("GO 1 1 M1 !M70 M199\nLEFT 0 1\n", "t", vocab);
  const Selector s(t, reg.schema());
  MonitorValues v(reg.schema());
  Rng rng(1);
  Decision d;
  v.SetBool(1, true);
  v.SetBool(199, true);
  s.Select(v, rng, d);
  EXPECT_EQ(d.chosen, 0);
  v.SetBool(70, true);
  s.Select(v, rng, d);
  EXPECT_EQ(d.chosen, 1);
}

TEST(Selector, DecisionJsonIsComplete) {
  Fixture f("GO 2 1 A\nLEFT 2 3\nRIGHT 1 1\n");
  const nlohmann::json j = DecisionToJson(f.Select(), f.selector);
  ASSERT_EQ(j["rules"].size(), 3u);
  EXPECT_EQ(j["rules"][0]["status"], "not_applicable");
  EXPECT_EQ(j["rules"][1]["status"], "chosen");
  EXPECT_EQ(j["rules"][2]["status"], "applicable");
  EXPECT_EQ(j["rules"][1]["probability"], 1.0);
  EXPECT_EQ(j["action"], "LEFT");
  EXPECT_EQ(j["level"], 2);
  EXPECT_GE(j["draw"].get<double>(), 0.0);
  EXPECT_LT(j["draw"].get<double>(), 1.0);
}

}  // namespace
}  // namespace mbl
