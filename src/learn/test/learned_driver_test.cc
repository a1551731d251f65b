#include "learn/learned_driver.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace mbl::learn {
namespace {

Command Drive(LearnedDriver& driver, DriveInput input, const RobotSpec& robot, const SpatialMap* map) {
  input.map = map;
  return driver.Drive(input, robot);
}

TEST(LearnedDriver, FollowsTheTableAndTurnsToGoalsBehind) {
  const ProblemDef def = DefaultProblem(RobotSpec{});
  QTable table(def);
  const StateGrid states(def.states);
  const ActionGrid actions(def.actions);
  const int s = states.StateOf({1.0, 0.0});
  const int fast = actions.Index(def.actions.speeds - 1, def.actions.turns / 2);
  table.Q(s, fast) = -1.0;
  LearnedDriver driver(table);
  DriveInput nav;
  nav.goal.kind = GoalKind::kPoint;
  nav.goal.point = {1.0, 0.0};
  Command c = Drive(driver, nav, RobotSpec{}, nullptr);
  EXPECT_NEAR(c.v, def.actions.max_speed, 1e-12);
  EXPECT_NEAR(c.omega, 0, 1e-12);
  nav.goal.speed = 0.5;  // slowed: same curve, half speed
  c = Drive(driver, nav, RobotSpec{}, nullptr);
  EXPECT_NEAR(c.v, 0.5 * def.actions.max_speed, 1e-12);
  nav.goal.point = {-1.0, -0.1};  // behind and to the right
  c = Drive(driver, nav, RobotSpec{}, nullptr);
  EXPECT_EQ(c.v, 0);
  EXPECT_LT(c.omega, 0);
  nav.goal.kind = GoalKind::kNone;
  EXPECT_EQ(Drive(driver, nav, RobotSpec{}, nullptr), Command{});
}

// A map from a full circle of camera rays: free floor to 1.5 m, except obstacles where
// `obstacle(deg)` gives a range (m) instead of 0.
template <typename F>
SpatialMap MapWith(F&& obstacle) {
  std::vector<FloorRay> rays;
  for (double deg = -180; deg < 180; deg += 0.4) {
    const double r = obstacle(deg), a = DegToRad(deg);
    const double range = r > 0 ? r : 1.5;
    rays.push_back({{range * std::cos(a), range * std::sin(a)}, r > 0, 0.0});
  }
  SpatialMap map;
  map.Update({}, rays, {});
  return map;
}

class LearnedDriverOnMap : public ::testing::Test {
 protected:
  LearnedDriverOnMap() : def_(DefaultProblem(RobotSpec{})), states_(def_.states), actions_(def_.actions), table_(def_) {
    nav_.goal.kind = GoalKind::kPoint;
  }
  int Action(int iv, int iw) const { return actions_.Index(iv, iw); }
  int Fastest() const { return def_.actions.speeds - 1; }

  ProblemDef def_;
  StateGrid states_;
  ActionGrid actions_;
  QTable table_;
  DriveInput nav_;
};

TEST_F(LearnedDriverOnMap, TakesTheBestActionWhoseArcIsClear) {
  // The table prefers a hard left arc to a goal 0.8 m ahead; a box on the left blocks that arc.
  const Vec2 goal{0.8, 0.0};
  const int s = states_.StateOf(goal);
  const int left = Action(Fastest(), def_.actions.turns - 1), straight = Action(Fastest(), def_.actions.turns / 2);
  table_.Q(s, left) = -1.0;
  table_.Q(s, straight) = -1.5;
  nav_.goal.point = goal;
  LearnedDriver driver(table_);
  const SpatialMap open = MapWith([](double) { return 0.0; });
  const SpatialMap box = MapWith([](double deg) { return deg > 35 && deg < 90 ? 0.3 : 0.0; });
  EXPECT_FALSE(driver.ArcClear(box, left, 0.8, 1.2));
  EXPECT_TRUE(driver.ArcClear(box, straight, 0.8, 1.2));
  EXPECT_TRUE(driver.ArcClear(open, left, 0.8, 1.2));

  const Command free = Drive(driver, nav_, RobotSpec{}, &open);
  EXPECT_GT(free.omega, 0);  // nothing in the way: the table's choice
  const Command unmapped = Drive(driver, nav_, RobotSpec{}, nullptr);
  EXPECT_EQ(unmapped, free);
  const Command boxed = Drive(driver, nav_, RobotSpec{}, &box);
  EXPECT_NEAR(boxed.v, def_.actions.max_speed, 1e-12);
  EXPECT_NEAR(boxed.omega, 0, 1e-12);
}

TEST_F(LearnedDriverOnMap, SlowsDownToStopAtTheGoal) {
  const RobotSpec robot;
  LearnedDriver driver(table_);
  const SpatialMap open = MapWith([](double) { return 0.0; });
  for (const double distance : {0.1, 0.2, 0.4}) {
    const Vec2 goal{distance, 0.0};
    table_.Q(states_.StateOf(goal), Action(Fastest(), def_.actions.turns / 2)) = -0.5;
    driver = LearnedDriver(table_);
    nav_.goal.point = goal;
    const Command c = Drive(driver, nav_, robot, &open);
    // Braking at 80 % of the acceleration limit from here ends at the goal's reach.
    const double stoppable = std::sqrt(2 * 0.8 * robot.max_accel * (distance - def_.states.reach));
    EXPECT_NEAR(c.v, std::min(stoppable, def_.actions.max_speed), 1e-9) << distance;
    EXPECT_GT(c.v, 0);
  }
}

TEST_F(LearnedDriverOnMap, TurnsToFaceTheGoalWhenNoArcIsClear) {
  // Walls 16 cm away all round except an opening to the left, where the goal is. The one
  // action the table knows for that goal, straight on, runs into the wall ahead.
  const SpatialMap walls = MapWith([](double deg) { return std::abs(deg - 90) < 85 ? 0.0 : 0.16; });
  const Vec2 goal{0.0, 0.5};
  ASSERT_TRUE(walls.IsAccessible(goal));
  table_.Q(states_.StateOf(goal), Action(Fastest(), def_.actions.turns / 2)) = -0.5;
  LearnedDriver driver(table_);
  nav_.goal.point = goal;
  Command c = Drive(driver, nav_, RobotSpec{}, &walls);
  EXPECT_EQ(c.v, 0);
  EXPECT_GT(c.omega, 0);
  // Once it faces the opening the table's straight run is clear.
  table_.Q(states_.StateOf({0.5, 0.0}), Action(Fastest(), def_.actions.turns / 2)) = -0.5;
  driver = LearnedDriver(table_);
  const SpatialMap facing = MapWith([](double deg) { return std::abs(deg) < 85 ? 0.0 : 0.16; });
  nav_.odometry.theta = DegToRad(90);
  c = Drive(driver, nav_, RobotSpec{}, &facing);
  EXPECT_NEAR(c.v, def_.actions.max_speed, 1e-12);
  EXPECT_NEAR(c.omega, 0, 1e-12);
}

}  // namespace
}  // namespace mbl::learn
