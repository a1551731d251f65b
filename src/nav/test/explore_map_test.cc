// The explorer's grid (ExploreMap) against the ground truth of a real micromouse maze, after the
// navigation goal-module has driven in it with the shipped table: what it calls traversable is
// clear of the true walls, what it calls walls are true walls, and MX follows its ways.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/rng.h"
#include "nav/explore_map.h"
#include "nav/localizer.h"
#include "nav/nav_config.h"
#include "nav/navigation_module.h"
#include "sim/noise.h"
#include "sim/scene_loader.h"
#include "sim/sim_robot.h"

namespace mbl {
namespace {

double DistanceToSegment(Vec2 p, Vec2 a, Vec2 b) {
  const Vec2 ab = b - a;
  const double t = std::clamp(((p.x - a.x) * ab.x + (p.y - a.y) * ab.y) / (ab.x * ab.x + ab.y * ab.y), 0.0, 1.0);
  return Norm(p - (a + t * ab));
}

double DistanceToWalls(const WorldModel& world, Vec2 p) {
  double best = 1e9;
  for (const Wall& w : world.walls) best = std::min(best, DistanceToSegment(p, w.a, w.b) - w.thickness / 2);
  return best;
}

// The shipped table in a competition maze (50.txt unless told) for `seconds` of simulated time,
// with a noise profile (ideal unless told) and the Localizer on or off (off unless told: with exact
// odometry these tests check the grid itself, which the Localizer's matches would blur by
// centimetres).
struct MazeRun {
  uint64_t seed;
  std::string noise;
  WorldModel world;
  RuleTable table = RuleTable::Load(std::string(MBL_SOURCE_DIR) + "/tables/navigation.mbt", NavigationVocabulary());
  NavConfig config = LoadNavConfig(std::string(MBL_SOURCE_DIR) + "/tables/navigation.yaml");
  Rng rng{seed};
  SimRobot robot{world, [this] {
                   SimRobotOptions o;
                   o.seed = seed;
                   o.SetNoise(*NoiseProfile(noise));
                   return o;
                 }()};
  NavigationModule nav;
  int mx_goals = 0;
  int mx_goals_driving = 0;            // set while the robot truly drove faster than 0.15 m/s
  std::vector<Vec2> true_path;         // the robot's true positions, one every 2 cm
  std::vector<Pose2> true_poses;       // every tick's
  std::optional<ExploreMap> planning;  // the map at the first decision after 60 s with a way

  explicit MazeRun(double seconds, uint64_t run_seed = 1, const std::string& maze = "50.txt",
                   const std::string& noise_profile = "ideal", bool correct_drift = false)
      : seed(run_seed),
        noise(noise_profile),
        world(LoadScene(std::string(MBL_THIRD_PARTY_DIR) + "/micromouse/" + maze)),
        nav(
            "find_goal", world.robot, table,
            [&] {
              config.correct_drift = correct_drift;
              return config;
            }(),
            NavGoal{}, rng) {
    SensorData data = robot.Sense();
    std::string previous;
    while (data.time < seconds && nav.Status() == ModuleStatus::kRunning) {
      robot.Act(nav.Tick(data));
      data = robot.Sense();
      true_poses.push_back(robot.TruePose());
      const Vec2 p = robot.TruePose().Position();
      if (true_path.empty() || Norm(p - true_path.back()) >= 0.02) true_path.push_back(p);
      const InterimGoal& goal = nav.State().goal;
      if (goal.action == Id(NavAction::kMX) && goal.kind != GoalKind::kNone && goal.set_time == nav.State().time) {
        ++mx_goals;
        const size_t n = true_poses.size();
        if (n >= 2 && Norm(true_poses[n - 1].Position() - true_poses[n - 2].Position()) > 0.15 * 0.02)
          ++mx_goals_driving;
      }
      if (!planning && data.time > 60 && !nav.State().Pursuing() && !nav.State().explore.Path().empty()) {
        planning = nav.State().explore;
      }
    }
  }
};

class ExploreMapInAMaze : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { run_ = new MazeRun(600); }
  static void TearDownTestSuite() { delete run_; }
  static MazeRun* run_;
};
MazeRun* ExploreMapInAMaze::run_ = nullptr;

// Cell centres over the maze (the grid's cells are aligned with the odometry frame's origin, and
// the odometry frame starts as the world frame at the start pose).
template <typename F>
void ForEachCell(const WorldModel& world, F&& f) {
  const double c = ExploreMap::kCell;
  for (double y = c / 2; y < world.height; y += c) {
    for (double x = c / 2; x < world.width; x += c) f(Vec2{x, y});
  }
}

TEST_F(ExploreMapInAMaze, TraversableCellsAreClearOfTheTrueWalls) {
  const ExploreMap& map = run_->nav.State().explore;
  int traversable = 0, too_close = 0;
  ForEachCell(run_->world, [&](Vec2 p) {
    if (!map.Traversable(p)) return;
    ++traversable;
    // The grid blocks 0.07 m around a wall cell's centre, which is within half a cell of the
    // wall's face, so a traversable centre should be 0.045 m clear (the way's costs and the radial
    // map keep the robot's body, radius 0.093 m, off the wall). Floor seen beside a wall not yet
    // seen is traversable too: 2.2 % of the cells were within 0.04 m after 600 s.
    too_close += DistanceToWalls(run_->world, p) < 0.04;
  });
  EXPECT_GT(traversable, 400) << "the robot explored hardly anything";
  EXPECT_LE(too_close, traversable * 3 / 100)
      << too_close << " of " << traversable << " traversable cells hug a true wall";
}

TEST_F(ExploreMapInAMaze, WallCellsAreTrueWalls) {
  const ExploreMap& map = run_->nav.State().explore;
  int walls = 0, phantom = 0;
  ForEachCell(run_->world, [&](Vec2 p) {
    if (!map.Wall(p)) return;
    ++walls;
    phantom += DistanceToWalls(run_->world, p) > 0.08;  // more than a cell and a half off
  });
  EXPECT_GT(walls, 200);
  EXPECT_LE(phantom, walls / 10) << phantom << " of " << walls << " wall cells are far from any true wall";
}

TEST_F(ExploreMapInAMaze, VisitedCellsAreWhereTheRobotTrulyWas) {
  const ExploreMap& map = run_->nav.State().explore;
  int visited = 0, astray = 0;
  ForEachCell(run_->world, [&](Vec2 p) {
    if (!map.Visited(p)) return;
    ++visited;
    double nearest = 1e9;
    for (const Vec2& q : run_->true_path) nearest = std::min(nearest, Norm(p - q));
    astray += nearest > 0.12 + 0.036 + 0.02;  // visit radius, half a cell's diagonal, sampling
  });
  EXPECT_GT(visited, 300);
  EXPECT_EQ(astray, 0) << "visited cells away from the true path: odometry or marking is off";
}

// Maze cells (0.36 m, mbl's default) whose centre the robot truly passed within a third of a cell.
int MazeCellsReached(const MazeRun& run) {
  constexpr double kMazeCell = 0.36;
  int reached = 0;
  for (int row = 0; row < 16; ++row) {
    for (int col = 0; col < 16; ++col) {
      const Vec2 centre{(col + 0.5) * kMazeCell, (row + 0.5) * kMazeCell};
      reached += std::any_of(run.true_path.begin(), run.true_path.end(),
                             [&](Vec2 q) { return Norm(q - centre) < kMazeCell / 3; });
    }
  }
  return reached;
}

// The grid exists so that the robot does not re-drive what it has seen: in ten minutes it gets
// through a good part of the 256 cells instead of shuttling along the first corridors. One run
// is one chaotic trajectory (seed 1 alone reached between 16 and 55 in variants equally good
// overall), so three seeds are summed: 107 when MX gave a frontier up whenever the way's next
// leg was short, 143 when frontiers round a corner or in a gap of a wall's cells counted, about
// 200 when a frontier given up stayed given up, 261 when a way blocked far from its frontier gave
// the frontier up (292 when retries took every given-up frontier at once, though the
// evaluation's successes were 112 against 117: one 600 s run is chaotic), 316 since (312 once
// MX drove on along its way and diagonal sight lines stopped slipping past walls' corners).
TEST(ExploreMapCoverage, TheExplorerGetsAroundTheMaze) {
  int reached = 0;
  for (uint64_t seed : {1, 2, 3}) reached += MazeCellsReached(MazeRun(600, seed));
  EXPECT_GE(reached, 270) << "maze cells reached in three runs of 600 s, of 3 x 256";
}

TEST_F(ExploreMapInAMaze, MxFollowsTheWaysTheMapPlans) {
  EXPECT_GT(run_->mx_goals, 20) << "the shipped table hardly ever chose MX in a maze";
  ASSERT_TRUE(run_->planning) << "no way to a frontier after 60 s in a 16 x 16 maze";
  ExploreMap map = *run_->planning;  // a copy: planning changes its scratch
  const std::vector<Vec2>* path = &map.Path();
  for (size_t k = 1; k < path->size(); ++k) {
    EXPECT_TRUE(map.Traversable((*path)[k])) << "step " << k;
    EXPECT_NEAR(Norm((*path)[k] - (*path)[k - 1]), ExploreMap::kCell, k == 1 ? ExploreMap::kCell : 1e-9);
  }
  const Vec2 frontier = map.PathFrontier();
  EXPECT_TRUE(map.Frontier(frontier));
  EXPECT_LE(Norm(frontier - path->back()), ExploreMap::kFrontierReach * ExploreMap::kCell * std::sqrt(2.0) + 1e-9);
  EXPECT_NEAR(map.PathLength(), static_cast<double>(path->size() - 1) * ExploreMap::kCell, 1e-9);

  // A frontier given up is no longer one, and the next plan leads elsewhere.
  map.GiveUp(frontier);
  EXPECT_FALSE(map.Frontier(frontier));
  const std::vector<Vec2>& next = map.Plan(path->front());
  if (!next.empty()) {
    EXPECT_GT(Norm(map.PathFrontier() - frontier), 0.1);
  }
}

// MX sets a point at most max_move (1.2 m) along the way. Nearing it, it sets the next (WAY_ON)
// instead of stopping there, looking left and right and starting again: many MX points are set
// while the robot drives at speed (97 of 238 in two minutes here; none with only the rule for a
// robot standing still).
TEST(ExploreMapDriving, MxSetsItsNextPointWhileTheRobotDrivesOn) {
  const MazeRun run(120, 1, "apec2012.txt");
  ASSERT_GT(run.mx_goals, 20);
  EXPECT_GT(run.mx_goals_driving, run.mx_goals / 4) << "of " << run.mx_goals << " MX points";
}

TEST(ExploreMap, AFreshMapKnowsNothingAndPlansNothing) {
  ExploreMap map;
  EXPECT_TRUE(map.Plan({0, 0}).empty());
  EXPECT_FALSE(map.Traversable({0, 0}));
  EXPECT_EQ(map.Picture().width, 0);
  map.Visit({0.3, 0.2});
  EXPECT_TRUE(map.Visited({0.3, 0.2}));
  EXPECT_TRUE(map.Traversable({0.3, 0.2}));
  EXPECT_FALSE(map.Frontier({0.3, 0.2}));  // visited cells are never frontiers
  EXPECT_GT(map.Picture(2).width, 0);
  // Outside the grid nothing is stored and nothing breaks.
  map.Visit({1e4, -1e4});
  EXPECT_FALSE(map.Visited({1e4, -1e4}));
  EXPECT_TRUE(map.Plan({1e4, 0}).empty());
}

// One PSD echo 0.5 m off along the diagonal of the grid's cells: a line of seen floor, one cell
// wide, whose cells all border the unknown (frontiers). Beside its first cell, the frontier is in
// sight; from the cell after that, the diagonal line to the second passes between two unknown
// cells, as a line past a wall's corner does: out of sight, so no plan ends there.
TEST(ExploreMap, ADiagonalSightLineMustNotPassBetweenUnknownCells) {
  SpatialMap radial;
  const Pose2 pose{0.025, 0.025, 0};  // a cell's centre
  const std::vector<PsdRay> echo = {{{0, 0}, DegToRad(45), 0.5, 2.0}};
  radial.Update(pose, {}, echo);
  ExploreMap map;
  map.Update(pose, 0, radial);
  ASSERT_TRUE(map.Frontier({0.025, 0.025}));
  ASSERT_TRUE(map.Frontier({0.075, 0.075}));
  ASSERT_FALSE(map.Traversable({0.125, 0.025})) << "the cells beside the line are unknown";
  ASSERT_FALSE(map.Plan({0.075, 0.025}).empty()) << "beside the line's first cell";
  EXPECT_LT(Norm(map.PathFrontier() - Vec2{0.025, 0.025}), 1e-9);
  EXPECT_TRUE(map.Plan({0.125, 0.025}).empty())
      << "seen only between the unknown cells (0.075, 0.025) and (0.125, 0.075)";
}

// A plan that found nothing is kept for the cells its search reached, until something near them
// loosens (ExploreMap::Loosen). Here: the diagonal line above, planned from where no frontier is
// in sight; a visit far away changes the map but not that; floor newly seen along the robot's
// row puts frontiers in sight, and the plan must search again and find them.
TEST(ExploreMap, AFailedPlanIsSearchedAgainOnceNewFloorIsSeenNearIt) {
  SpatialMap radial;
  const Pose2 pose{0.025, 0.025, 0};
  radial.Update(pose, {}, std::vector<PsdRay>{{{0, 0}, DegToRad(45), 0.5, 2.0}});
  ExploreMap map;
  map.Update(pose, 0, radial);
  ASSERT_TRUE(map.Plan({0.125, 0.025}).empty());
  map.Visit({3.0, 3.0});
  ASSERT_TRUE(map.Plan({0.125, 0.025}).empty()) << "nothing changed near the line";
  radial.Update(pose, {}, std::vector<PsdRay>{{{0, 0}, 0, 0.5, 2.0}});
  map.Update({0.03, 0.025, 0}, 0, radial);  // (moved 5 mm: an update from the same pose is skipped)
  ASSERT_TRUE(map.Traversable({0.125, 0.025}));
  EXPECT_FALSE(map.Plan({0.125, 0.025}).empty());
}

// One echo 0.5 m ahead: a row of seen floor, one cell wide, all frontiers past the visited disc
// round the robot. A second echo puts a wall cell beside the row 0.15 m ahead: the row's cell
// under it is within kBlockRadius of the wall, and a sight line grazing a wall's end so does not
// see past it (the robot stands a few centimetres off a cell's centre), so no plan ends here.
TEST(ExploreMap, ASightLineMustNotGrazeAWall) {
  SpatialMap radial;
  const Pose2 pose{0.025, 0.025, 0};
  const std::vector<PsdRay> echoes = {{{0, 0}, 0, 0.5, 2.0},
                                      {{0, 0}, std::atan2(0.05, 0.15), std::hypot(0.05, 0.15), 2.0}};
  radial.Update(pose, {}, echoes);
  ExploreMap map;
  map.Visit({0.025, 0.025});
  map.Update(pose, 0, radial);
  ASSERT_TRUE(map.Wall({0.175, 0.075}));
  ASSERT_TRUE(map.Frontier({0.225, 0.025})) << "the first frontier past the wall";
  ASSERT_FALSE(map.Frontier({0.175, 0.025})) << "beside a wall: no frontier";
  EXPECT_TRUE(map.Plan({0.025, 0.025}).empty()) << "the way to (0.225, 0.025) grazes the wall at (0.175, 0.075)";
}

// A PSD fan seeing nothing within 1 m ahead leaves a wedge of seen floor whose every cell borders
// the unknown. Giving its frontiers up one after another, the plan moves on while any is left,
// and then tries the given-up ones again rather than go quiet for the rest of the run: first
// those given up least often.
struct GivenUpWedge : ::testing::Test {
  ExploreMap map;
  std::vector<Vec2> given_up;
  void SetUp() override {
    SpatialMap radial;
    std::vector<PsdRay> fan;
    for (int deg = -4; deg <= 4; ++deg)
      fan.push_back({{0, 0}, DegToRad(deg), std::numeric_limits<double>::infinity(), 1.0});
    radial.Update({}, {}, fan);
    map.Visit({0, 0});
    map.Update({}, 0, radial);
    ASSERT_FALSE(map.Plan({0, 0}).empty());
  }
  // Gives the plan's frontiers up until the plan returns to one given up before; false if the
  // plan ran out instead, or 20 give-ups did not get there.
  bool GiveUpUntilTriedAgain() {
    for (int n = 0; n < 20; ++n) {
      given_up.push_back(map.PathFrontier());
      map.GiveUp(map.PathFrontier());
      if (map.Plan({0, 0}).empty()) return false;
      const Vec2 next = map.PathFrontier();
      if (std::any_of(given_up.begin(), given_up.end(), [&](Vec2 g) { return Norm(next - g) < 0.2; })) return true;
    }
    return false;
  }
};

TEST_F(GivenUpWedge, TriedAgainWhenNoOtherIsLeftNearestFirst) {
  const Vec2 first = map.PathFrontier();
  ASSERT_TRUE(GiveUpUntilTriedAgain());
  EXPECT_GE(given_up.size(), 2u) << "another frontier was left after the first give-up";
  EXPECT_LT(Norm(map.PathFrontier() - first), 1e-9);
}

TEST_F(GivenUpWedge, TheOneGivenUpTwiceWaitsForTheOthers) {
  const Vec2 first = map.PathFrontier();
  map.GiveUp(first);  // twice: the others below once
  map.GiveUp(first);
  given_up.push_back(first);
  ASSERT_FALSE(map.Plan({0, 0}).empty());
  ASSERT_TRUE(GiveUpUntilTriedAgain());
  EXPECT_GE(Norm(map.PathFrontier() - first), 0.2);
}

// The robot drove 1 m along a PSD fan's wedge of seen floor, so the frontiers are beyond; ways to
// them are avoided where MX found them blocked, until the body passes there, or, when nothing
// else is left, everything is tried again.
TEST(ExploreMap, AvoidedWaysAreNotTraversableUntilPassedOrTriedAgain) {
  SpatialMap radial;
  std::vector<PsdRay> fan;
  for (int deg = -4; deg <= 4; ++deg)
    fan.push_back({{0, 0}, DegToRad(deg), std::numeric_limits<double>::infinity(), 2.0});
  radial.Update({}, {}, fan);
  ExploreMap map;
  map.Update({}, 0, radial);
  for (double x = 1.0; x >= 0; x -= 0.05) map.Visit({x, 0});
  ASSERT_FALSE(map.Plan({0, 0}).empty());
  ASSERT_GT(map.PathLength(), 0.6);
  for (double y = -0.1; y <= 0.1 + 1e-9; y += 0.025) map.Avoid({0, y}, {0.6, y});  // the whole band
  EXPECT_TRUE(map.Traversable({0.05, 0})) << "under the robot's body";
  EXPECT_FALSE(map.Traversable({0.3, 0}));
  map.Visit({0.3, 0});
  EXPECT_TRUE(map.Traversable({0.3, 0})) << "the body passed";
  EXPECT_FALSE(map.Traversable({0.5, 0}));
  // The band cut every way: tried again rather than no plan.
  EXPECT_FALSE(map.Plan({0, 0}).empty());
  EXPECT_TRUE(map.Traversable({0.5, 0}));
}

// A square room, 1.62 m wide, seen all round from its centre (the camera's floor rays, or PSD
// echoes, at every degree): no frontier is left, yet the robot has only stood at the centre.
void SeeSquareRoom(ExploreMap& map, bool camera) {
  SpatialMap radial;
  // From a few spots near the centre, so the floor seen short of each wall reaches its cells.
  for (const Vec2 at : {Vec2{0, 0}, Vec2{0.02, 0.01}, Vec2{-0.02, -0.01}, Vec2{0.01, -0.02}, Vec2{-0.01, 0.02}}) {
    std::vector<PsdRay> ring;
    std::vector<FloorRay> view;
    for (int deg = 0; deg < 360; ++deg) {
      const double a = DegToRad(deg), c = std::cos(a), s = std::sin(a);
      const double to_x = (c > 0 ? 0.81 - at.x : -0.81 - at.x) / c, to_y = (s > 0 ? 0.81 - at.y : -0.81 - at.y) / s;
      const double d = std::min(std::abs(c) < 1e-9 ? 1e9 : to_x, std::abs(s) < 1e-9 ? 1e9 : to_y);
      if (camera) {
        view.push_back({d * Vec2{c, s}, true, 0.1});
      } else {
        ring.push_back({{0, 0}, a, d, 2.0});
      }
    }
    const Pose2 pose{at.x, at.y, 0};
    radial.Clear();
    radial.Update(pose, view, ring);
    map.Visit(at);
    map.Update(pose, 0, radial);
  }
}

// The plan then sweeps: to the nearest seen place far from the trail, the next one once that is
// visited or given up, and nothing once the robot has been everywhere.
TEST(ExploreMap, WithNoFrontierLeftThePlanSweepsWhereTheRobotHasNotBeen) {
  ExploreMap map;
  SeeSquareRoom(map, true);
  for (double y = -0.9; y <= 0.9; y += 0.05) {
    for (double x = -0.9; x <= 0.9; x += 0.05) ASSERT_FALSE(map.Frontier({x, y})) << x << ", " << y;
  }
  ASSERT_FALSE(map.Plan({0, 0}).empty());
  const Vec2 first = map.PathFrontier();
  EXPECT_GT(Norm(first), 0.3) << "beyond the visited disc and the cells beside it";
  EXPECT_LT(Norm(first), 0.45) << "the nearest such place";
  EXPECT_TRUE(map.Traversable(first));
  for (const Vec2& p : std::vector<Vec2>(map.Path())) map.Visit(p);  // the robot goes there
  ASSERT_FALSE(map.Plan(first).empty());
  const Vec2 second = map.PathFrontier();
  EXPECT_GT(Norm(second - first), 0.3);
  map.GiveUp(second);  // could not get nearer: counts as been there
  ASSERT_FALSE(map.Plan(first).empty());
  EXPECT_GT(Norm(map.PathFrontier() - second), 0.2);
  for (double y = -0.8; y <= 0.8; y += 0.1) {
    for (double x = -0.8; x <= 0.8; x += 0.1) map.Visit({x, y});
  }
  EXPECT_TRUE(map.Plan({0, 0}).empty()) << "swept everywhere";
}

// A way MX found blocked while sweeping stays avoided: the next plan goes round it or elsewhere
// (clearing every avoided way at each plan, as is done for frontiers, kept the robot standing,
// avoiding the same way every tick).
TEST(ExploreMap, WhileSweepingAnAvoidedWayStaysAvoided) {
  ExploreMap map;
  SeeSquareRoom(map, true);
  ASSERT_FALSE(map.Plan({0, 0}).empty());
  const Vec2 first = map.PathFrontier();
  map.Avoid({0, 0}, first);
  ASSERT_FALSE(map.Traversable(0.6 * first));
  ASSERT_FALSE(map.Plan({0, 0}).empty());
  EXPECT_FALSE(map.Traversable(0.6 * first));
  for (const Vec2& p : map.Path()) EXPECT_TRUE(map.Traversable(p) || Norm(p) < 0.08) << p.x << ", " << p.y;
}

// Seen by PSDs only, the room's floor may hide a can (its echo is like a wall's): before it
// sweeps, the plan leads to where the unlooked floor is in sight, the next such place once that
// one is given up, and, once the camera has seen the room, on to the sweep.
TEST(ExploreMap, WithNoFrontierLeftThePlanFirstLooksWhereOnlyAPsdSaw) {
  ExploreMap map;
  SeeSquareRoom(map, false);
  ASSERT_FALSE(map.Plan({0, 0}).empty());
  const Vec2 first = map.PathFrontier();
  EXPECT_GT(Norm(first), 0.12) << "beyond the visited disc";
  EXPECT_LT(Norm(first), 0.3) << "the nearest unlooked floor, much nearer than a sweep's place";
  EXPECT_LE(Norm(map.Path().back() - first), ExploreMap::kFrontierReach * ExploreMap::kCell + 1e-9);
  map.GiveUp(first);  // looked, saw nothing
  ASSERT_FALSE(map.Plan({0, 0}).empty());
  EXPECT_GT(Norm(map.PathFrontier() - first), 0.2);
  SeeSquareRoom(map, true);
  ASSERT_FALSE(map.Plan({0, 0}).empty());
  EXPECT_GT(Norm(map.PathFrontier()), 0.3) << "the sweep's place, as in a room the camera saw";
}

// What the map is worth against the ground truth after a run: the share of its wall cells within
// 0.08 m of a true wall, the share of its visited cells within reach of the true path, and how
// far the believed position ended from the true one.
struct MapQuality {
  double walls_on_walls = 0;
  double visited_on_path = 0;
  double pose_error = 0;
};

MapQuality Quality(const MazeRun& run) {
  const ExploreMap& map = run.nav.State().explore;
  MapQuality q;
  int walls = 0, on = 0;
  for (const Vec2& p : map.WallCells()) ++walls, on += DistanceToWalls(run.world, p) <= 0.08;
  q.walls_on_walls = walls ? static_cast<double>(on) / walls : 0;
  int visited = 0, near = 0;
  for (const Vec2& p : map.VisitedCells()) {
    ++visited;
    double nearest = 1e9;
    for (const Vec2& t : run.true_path) nearest = std::min(nearest, Norm(p - t));
    near += nearest <= 0.12 + 0.036 + 0.02;  // as VisitedCellsAreWhereTheRobotTrulyWas
  }
  q.visited_on_path = visited ? static_cast<double>(near) / visited : 0;
  q.pose_error = Norm(run.nav.State().odometry.Position() - run.robot.TruePose().Position());
  return q;
}

// The Localizer under each profile, 15 minutes (or until the goal) in a maze the behaviours were
// not tuned on (uk2017f, a 2017 UK final), against the same runs without it; prints the table
// docs/noise.md quotes. Under realistic the map must stay on the true walls and path. (Its wall
// cells: 0.90 on true walls before uneven lighting joined the realistic profile, 0.78 with it:
// vision's fixed edge thresholds miss dim walls' feet; docs/noise.md.)
TEST(Localizer, KeepsTheMapOnTheTrueWallsDespiteDrift) {
  std::printf("| profile | Localizer | wall cells on true walls | visited cells on the true path | pose error (m) |\n");
  for (const char* profile : {"ideal", "realistic", "harsh"}) {
    const MazeRun with(900, 2, "uk2017f.txt", profile, true);
    const MazeRun without(900, 2, "uk2017f.txt", profile, false);
    const MapQuality a = Quality(with), b = Quality(without);
    for (const auto& [name, q] : {std::pair{"on", a}, std::pair{"off", b}}) {
      std::printf("| %s | %s | %.2f | %.2f | %.3f |\n", profile, name, q.walls_on_walls, q.visited_on_path,
                  q.pose_error);
    }
    if (std::string(profile) != "realistic") continue;
    EXPECT_GE(a.walls_on_walls, 0.7);
    EXPECT_GE(a.visited_on_path, 0.9);
    EXPECT_LT(a.pose_error, 0.2);
    EXPECT_GT(b.pose_error, 3 * a.pose_error) << "without correction the odometry should have drifted far";
    EXPECT_LT(b.walls_on_walls, a.walls_on_walls);
    EXPECT_LT(b.visited_on_path, a.visited_on_path);
  }
}

// With exact odometry there is nothing to correct: the Localizer may only add the matches' noise,
// centimetres (docs/noise.md).
TEST(Localizer, WithExactOdometryStaysNearTheTruth) {
  const MazeRun run(300, 1, "uk2017f.txt", "ideal", true);
  const MapQuality q = Quality(run);
  EXPECT_LT(q.pose_error, 0.12);
  EXPECT_GE(q.walls_on_walls, 0.9);
  EXPECT_TRUE(run.nav.Localization().WallDirection().has_value()) << "a micromouse maze's walls are rectilinear";
  EXPECT_NEAR(*run.nav.Localization().WallDirection(), 0.0, DegToRad(1.5));
}

// Nothing sensed: the belief is the odometry; non-finite odometry does not poison it.
TEST(Localizer, WithoutMatchesTheBeliefIsTheOdometry) {
  Localizer localizer;
  SpatialMap map;
  const Pose2 odometry{1.5, -2.0, 0.3};
  localizer.Predict(odometry);
  EXPECT_FALSE(localizer.Match(odometry, map));
  const Pose2 belief = localizer.Belief(odometry);
  EXPECT_NEAR(belief.x, odometry.x, 1e-12);
  EXPECT_NEAR(belief.y, odometry.y, 1e-12);
  EXPECT_NEAR(belief.theta, odometry.theta, 1e-12);
  localizer.Predict({NAN, 0, 0});
  EXPECT_FALSE(localizer.Match({NAN, 0, 0}, map));
  EXPECT_EQ(localizer.Matches(), 0);
}

}  // namespace
}  // namespace mbl
