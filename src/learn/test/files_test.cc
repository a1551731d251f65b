#include <gtest/gtest.h>

#include "core/error.h"
#include "learn/demo.h"
#include "learn/qtable.h"

namespace mbl::learn {
namespace {

std::string ErrorOf(const std::string& text) {
  try {
    ParseQTable(text, "t.q");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(QTableFile, RoundTrip) {
  ProblemDef def;
  def.states.rings = 3;
  def.states.sectors = 2;
  def.actions.speeds = 2;
  def.actions.turns = 3;
  QTable t(def);
  t.Q(1, 2) = -1.25;
  t.Q(5, 0) = -0.5;
  t.trained_steps = 1234;
  t.seed = 9;
  const std::string text = FormatQTable(t);
  const QTable back = ParseQTable(text, "t.q");
  EXPECT_EQ(FormatQTable(back), text);
  EXPECT_EQ(back.Q(1, 2), -1.25);
  EXPECT_EQ(back.Def().states.rings, 3);
  EXPECT_EQ(back.trained_steps, 1234);
}

TEST(QTableFile, BadFilesGiveLocatedErrors) {
  ProblemDef def;
  def.states.rings = 1;
  def.states.sectors = 2;
  def.actions.speeds = 1;
  def.actions.turns = 2;
  const std::string good = FormatQTable(QTable(def));
  EXPECT_EQ(ErrorOf(good), "");
  EXPECT_EQ(ErrorOf(""), "t.q:1:1: unexpected end of file: expected 'mbl-qtable 1'");
  EXPECT_EQ(ErrorOf("mbl-qtable 2\n"), "t.q:1:12: unsupported Q-table version '2' (this build reads version 1)");
  EXPECT_NE(ErrorOf("hello\n").find("t.q:1:1: expected 'mbl-qtable 1'"), std::string::npos);
  std::string bad = good;
  bad.replace(bad.find("q 1 "), 4, "q 3 ");
  EXPECT_NE(ErrorOf(bad).find("expected state 1 (rows in order), got 3"), std::string::npos);
  bad = good;
  bad.replace(bad.find("rings 1"), 7, "rings x");
  EXPECT_NE(ErrorOf(bad).find("t.q:3:"), std::string::npos);
  bad = good.substr(0, good.find("end"));
  EXPECT_NE(ErrorOf(bad).find("unexpected end of file"), std::string::npos);
  bad = good;
  bad.replace(bad.find("q 0 -30 -30"), 11, "q 0 -30");
  EXPECT_NE(ErrorOf(bad).find("expected 2 Q-values (one per action), got 1"), std::string::npos);
  bad = good;
  bad.replace(bad.find("horizon 1.5"), 11, "horizon 0.01");
  EXPECT_NE(ErrorOf(bad).find("reach < horizon"), std::string::npos);
}

TEST(DemoFile, RoundTripAndErrors) {
  std::vector<DemoStep> steps(2);
  steps[0] = {{0.5, 0.1}, {0.6, 0.2}, 0.25, {0.35, 0.1}, Outcome::kContinue, false};
  steps[1] = {{0.35, 0.1}, {0.6, 0.0}, 0.1, {0, 0}, Outcome::kReached, false};
  const std::string text = FormatDemos(steps);
  const std::vector<DemoStep> back = ParseDemos(text, "d.demo");
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[1].outcome, Outcome::kReached);
  EXPECT_EQ(FormatDemos(back), text);
  try {
    ParseDemos("mbl-demos 1\n0 0 0 0 0.25 0 0 flew\n", "d.demo");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "d.demo:2:18: expected OUTCOME go, reached, left or end, got 'flew'");
  }
  EXPECT_THROW(ParseDemos("mbl-demos 1\n0 0 0\n", "d.demo"), InputError);
  EXPECT_THROW(ParseDemos("", "d.demo"), InputError);
  EXPECT_THROW(ParseDemos("mbl-demos 1\n0 0 0 0 -1 0 0 go\n", "d.demo"), InputError);
}

}  // namespace
}  // namespace mbl::learn

namespace mbl::learn {
namespace {

// The operator's driving as demonstration steps: one per command held, cut at the action
// duration, ending when the goal is reached or the driving stops.
TEST(DemoRecorder, OneStepPerHeldCommand) {
  const ProblemDef def = DefaultProblem(RobotSpec{});
  DemoRecorder demos(def);
  const Action forward{0.2, 0}, turn{0.1, 0.5};
  double t = 0;
  Vec2 goal{1.0, 0.0};
  const auto tick = [&](std::optional<Vec2> g, Action a) {
    demos.Observe(t, g, a);
    t += 0.02;
  };
  for (int i = 0; i < 5; ++i) tick(goal, forward);  // held 0.1 s, then changed
  for (int i = 0; i < 40; ++i) tick(goal, turn);    // held 0.8 s: cut at the action duration
  tick(std::nullopt, Action{});                     // the operator stopped driving
  const std::vector<DemoStep>& steps = demos.Steps();
  ASSERT_GE(steps.size(), 3u);
  EXPECT_EQ(steps[0].action.v, forward.v);
  EXPECT_NEAR(steps[0].time, 0.1, 1e-9);
  EXPECT_EQ(steps[1].action.omega, turn.omega);
  for (const DemoStep& s : steps)
    EXPECT_LE(s.time, def.actions.duration + 0.02 + 1e-9);  // cut on the first tick past it
  EXPECT_TRUE(steps.back().end);                            // the demonstration stopped there
  EXPECT_FALSE(steps.front().end);
  EXPECT_EQ(demos.Take().size(), steps.size());
  EXPECT_TRUE(demos.Steps().empty());
  // Within reach: the step is a terminal one.
  demos.Observe(10, Vec2{0.5, 0}, forward);
  demos.Observe(10.1, Vec2{def.states.reach / 2, 0}, forward);
  demos.Observe(10.2, Vec2{def.states.reach / 2, 0}, Action{});
  ASSERT_FALSE(demos.Steps().empty());
  EXPECT_EQ(demos.Steps().front().outcome, Outcome::kReached);
}

}  // namespace
}  // namespace mbl::learn
