// The navigation module's live-control hooks (the operator console): table replacement, pause
// and step, actions performed on request, manual driving.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <iterator>
#include <string>

#include "core/rng.h"
#include "nav/nav_config.h"
#include "nav/navigation_module.h"
#include "sim/scene_loader.h"
#include "sim/sim_robot.h"

namespace mbl {
namespace {

struct Fixture {
  WorldModel world = LoadScene(std::string(MBL_THIRD_PARTY_DIR) + "/eyesim/rect4.maz");
  RuleTable table = RuleTable::Load(std::string(MBL_SOURCE_DIR) + "/tables/navigation.mbt", NavigationVocabulary());
  NavConfig config = LoadNavConfig(std::string(MBL_SOURCE_DIR) + "/tables/navigation.yaml");
  Rng rng{5};
  SimRobot robot{world, [] {
                   SimRobotOptions o;
                   o.seed = 5;
                   return o;
                 }()};
  NavigationModule nav{"find_goal", world.robot, table, config, NavGoal{}, rng};
  SensorData data = robot.Sense();

  Command Tick() {
    const Command c = nav.Tick(data);
    robot.Act(c);
    data = robot.Sense();
    return c;
  }
};

// docs/file-formats.md's example of table-defined monitors, taken from the page itself.
std::string DocumentedMonitorExample() {
  std::ifstream in(std::string(MBL_SOURCE_DIR) + "/docs/file-formats.md");
  const std::string page{std::istreambuf_iterator<char>(in), {}};
  const size_t section = page.find("### Monitors defined in a table");
  const size_t start = page.find("```\n", section) + 4;
  return page.substr(start, page.find("```", start) - start);
}

// A table with monitors of its own, swapped in live (the console's table load): they are
// evaluated every tick after the built-in ones and described in the frame like them.
TEST(NavLiveControl, ATablesOwnMonitorsAreEvaluatedEveryTick) {
  Fixture f;
  const std::string example = DocumentedMonitorExample();
  ASSERT_NE(example.find("monitor SIDE_GAP"), std::string::npos) << example;
  const std::string path = std::string(MBL_SOURCE_DIR) + "/tables/navigation.mbt";
  std::ifstream in(path);
  const std::string text = std::string{std::istreambuf_iterator<char>(in), {}} + example;
  const RuleTable table = RuleTable::Parse(text, "with-monitors.mbt", NavigationVocabulary());
  ASSERT_EQ(table.monitors().size(), 5);
  f.nav.SetTable(table);
  const MonitorSchema& schema = table.schema();
  auto slot = [&](const char* name) { return schema.slot(*schema.Find(name)); };
  auto bit = [](const record::Frame& frame, int s) { return ((frame.bools[s >> 6] >> (s & 63)) & 1u) != 0; };
  int blocked = 0;
  for (int i = 0; i < 2000; ++i) {
    f.Tick();
    record::Frame frame;
    f.nav.Describe(frame);
    ASSERT_EQ(frame.bool_count, schema.bool_count());
    ASSERT_EQ(frame.scalars.size(), static_cast<size_t>(schema.scalar_count()));
    const bool near = frame.scalars[slot("PSD_FRONT")] < 200;
    EXPECT_EQ(bit(frame, slot("NEAR_WALL")), near) << "tick " << i;
    EXPECT_EQ(bit(frame, slot("BLOCKED")), near && !bit(frame, slot("GOAL_AHEAD"))) << "tick " << i;
    EXPECT_FLOAT_EQ(frame.scalars[slot("SIDE_GAP")],
                    std::fabs(frame.scalars[slot("PSD_LEFT")] - frame.scalars[slot("PSD_RIGHT")]));
    blocked += bit(frame, slot("BLOCKED"));
  }
  EXPECT_GT(blocked, 0);  // the robot does come close to walls in 40 s
}

TEST(NavLiveControl, WithoutExecutionRulesAreChosenButNotExecuted) {
  Fixture f;
  f.nav.SetExecute(false);
  bool chose = false;
  for (int i = 0; i < 300; ++i) {
    f.Tick();
    const Decision& d = f.nav.LastDecision();
    chose = chose || (d.chosen >= 0 && f.nav.GetSelector().action(d.chosen) != "-");
    EXPECT_FALSE(f.nav.State().Pursuing()) << "tick " << i;
  }
  EXPECT_TRUE(chose) << "no rule was ever chosen";
  EXPECT_EQ(f.nav.Decisions(), 0);
}

TEST(NavLiveControl, ExecuteNextDecisionExecutesOneDecision) {
  Fixture f;
  f.nav.SetExecute(false);
  for (int i = 0; i < 300 && f.nav.Decisions() == 0; ++i) {
    f.nav.ExecuteNextDecision();
    f.Tick();
  }
  ASSERT_EQ(f.nav.Decisions(), 1);
  for (int i = 0; i < 100; ++i) f.Tick();
  EXPECT_EQ(f.nav.Decisions(), 1);
}

TEST(NavLiveControl, PerformActionSetsTheInterimGoal) {
  Fixture f;
  f.Tick();
  f.nav.SetExecute(false);
  EXPECT_TRUE(f.nav.PerformAction(Id(NavAction::kRL90)));
  EXPECT_EQ(f.nav.State().goal.kind, GoalKind::kHeading);
  EXPECT_EQ(f.nav.State().goal.action, Id(NavAction::kRL90));
  // The driver pursues it: the robot turns left.
  const Command c = f.Tick();
  EXPECT_GT(c.omega, 0);
}

TEST(NavLiveControl, ManualCommandReplacesTheDriver) {
  Fixture f;
  f.nav.SetExecute(false);
  f.nav.SetManualCommand(Command{0.3, -0.5, {}});
  for (int i = 0; i < 50; ++i) {
    const Command c = f.Tick();
    EXPECT_EQ(c.v, 0.3);
    EXPECT_EQ(c.omega, -0.5);
    EXPECT_TRUE(c.camera_pan.has_value());
  }
  EXPECT_GT(f.data.odometry.x, 0.1);  // the robot drove
  f.nav.SetManualCommand(std::nullopt);
  EXPECT_EQ(f.Tick().v, 0);  // no interim goal: the driver stands still
}

TEST(NavLiveControl, SetTableTakesEffectOnTheNextTick) {
  Fixture f;
  f.Tick();
  const int before = f.nav.GetSelector().size();
  ASSERT_EQ(static_cast<int>(f.nav.LastDecision().status.size()), before);
  // A rule on a level above every other that always applies: it is chosen from now on.
  f.table.Add(RuleTable::ParseCommand("~SC 100000 1; always", {}, f.table.vocabulary()));
  f.nav.SetTable(f.table);
  f.Tick();
  EXPECT_EQ(f.nav.GetSelector().size(), before + 1);
  ASSERT_EQ(static_cast<int>(f.nav.LastDecision().status.size()), before + 1);
  EXPECT_EQ(f.nav.LastDecision().chosen, before);
}

}  // namespace
}  // namespace mbl
