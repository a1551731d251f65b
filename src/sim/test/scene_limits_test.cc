// Scenes that `mbl scene` accepted and `mbl run` then died on: huge angles (Box2D asserted on
// them), tens of thousands of duplicate walls (its broad phase ran out of memory), hundreds of
// cans on one spot (the contact solver never finished). Each now loads into a world that runs
// in milliseconds, or is refused with the file named.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "perception/perception.h"
#include "robot/robot_file.h"
#include "sim/scene_build.h"
#include "sim/sim_robot.h"
#include "sim/test/test_util.h"

namespace mbl {
namespace {
using namespace mbl::test;

std::string Write(const std::string& name, const std::string& text) {
  std::string path = ::testing::TempDir() + "/" + std::to_string(getpid()) + "-" + name;
  std::ofstream(path) << text;
  return path;
}

bool HasWarning(const WorldModel& w, const std::string& text) {
  for (const LoadWarning& warning : w.warnings) {
    if (warning.message.find(text) != std::string::npos) return true;
  }
  return false;
}

// A few seconds of driving with perception: the physics steps and the map is derived.
void Drive(const WorldModel& world, double seconds) {
  SimRobotOptions options;
  options.render_camera = false;
  SimRobot robot(world, options);
  Perception perception(world.robot);
  for (double t = 0; t < seconds; t += 0.02) {
    perception.Update(robot.Sense());
    robot.Act(Command{0.2, 0.5, {}});
  }
  const Pose2 p = robot.TruePose();
  EXPECT_TRUE(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.theta));
}

TEST(SceneLimits, HugeAnglesAreDirections) {
  const std::string maze = Write("limits.maz", Slurp(EyeSim("rect4.maz")));
  const std::string sim = Write("limits.sim", "maze " + std::filesystem::path(maze).filename().string() +
                                                  "\ncan 900 900 1e308\nobject 400 400 -1e308 0.5 box.ms3d\n"
                                                  "robi S4Y 300 300 1e308\n");
  const WorldModel w = LoadScene(sim);
  for (const WorldObject& o : w.objects) {
    EXPECT_GE(o.pose.theta, -kPi);
    EXPECT_LT(o.pose.theta, kPi);
  }
  EXPECT_GE(w.start.theta, -kPi);
  EXPECT_LT(w.start.theta, kPi);
  Drive(w, 2);
  // Ordinary angles keep their exact radians (runs stay bit for bit what they were).
  const std::string plain =
      Write("plain.sim", "maze " + std::filesystem::path(maze).filename().string() + "\ncan 900 900 37\n");
  EXPECT_EQ(LoadScene(plain).objects.at(0).pose.theta, DegToRad(37));
}

TEST(SceneLimits, APsdDirectionOfAnyFiniteSizeIsWrapped) {
  std::string robi = Slurp(EyeSim("S4Y.robi"));
  const size_t at = robi.find("psd PSD_FRONT");
  ASSERT_NE(at, std::string::npos);
  const size_t end = robi.find('\n', at);
  robi.replace(at, end - at, "psd PSD_FRONT      60\t 20\t30      1e308");
  WorldModel w = LoadScene(EyeSim("rect4.maz"));
  w.robot = LoadRobi(Write("huge.robi", robi));
  EXPECT_GE(w.robot.psds.at(0).angle, -kPi);
  EXPECT_LT(w.robot.psds.at(0).angle, kPi);
  Drive(w, 1);  // the map bins the beam (UBSan saw a signed overflow here)
}

TEST(SceneLimits, DuplicateWallsBecomeOne) {
  std::string wld = "width 3000\nheight 3000\n";
  for (int i = 0; i < 60000; ++i) wld += "0 0 1000 0\n";
  wld += "500 0 2000 0\n";                   // overlaps them: merged
  wld += "2000 0 2500 0\n";                  // touches the merged wall only: kept apart
  wld += "0 500 1000 500 10 100 255 0 0\n";  // same line, another colour
  wld += "0 500 1000 500\n";
  const WorldModel w = LoadScene(Write("dup.wld", wld));
  ASSERT_EQ(w.walls.size(), 4u);
  EXPECT_EQ(w.walls[0].a, (Vec2{0, 0}));
  EXPECT_NEAR(w.walls[0].b.x, 2.0, 1e-12);
  EXPECT_NEAR(w.walls[1].a.x, 2.0, 1e-12);
  EXPECT_TRUE(HasWarning(w, "60000 walls overlapped others on the same line and were merged"));
  Drive(w, 1);
}

TEST(SceneLimits, TheSharedHallwaysOverlappingWallIsMerged) {
  // hallway-sm.wld writes "2761 720 720 720" across two walls of its line (the file's frame is
  // pushed to 1199 961): the three become one wall from 360 to 2761.
  const WorldModel w = LoadScene(EyeSim("hallway-sm.wld"));
  int merged = 0;
  for (const Wall& wall : w.walls) {
    const double y = 0.961 + 0.72;
    if (std::abs(wall.a.y - y) > 1e-9 || std::abs(wall.b.y - y) > 1e-9) continue;
    merged += std::abs(std::min(wall.a.x, wall.b.x) - (1.199 + 0.36)) < 1e-9 &&
              std::abs(std::max(wall.a.x, wall.b.x) - (1.199 + 2.761)) < 1e-9;
  }
  EXPECT_EQ(merged, 1);
}

TEST(SceneLimits, ObjectsOnOneSpotAreLeftOutButOne) {
  std::string sim =
      "maze " + std::filesystem::path(Write("cans.maz", Slurp(EyeSim("rect4.maz")))).filename().string() + "\n";
  for (int i = 0; i < 300; ++i) sim += "can 900 900 0\n";
  sim += "can 900 966 0\n";  // touching the first (radius 33 mm): kept
  const WorldModel w = LoadScene(Write("cans.sim", sim));
  EXPECT_EQ(w.objects.size(), 2u);
  EXPECT_EQ(w.goals.size(), 2u);
  EXPECT_TRUE(HasWarning(w, "the object at 900 900 mm overlaps the one at 900 900 mm; it and 298 more"));
  Drive(w, 1);
}

TEST(SceneLimits, AScenePastTheLimitsIsRefused) {
  std::string wld = "width 30000\nheight 3000\n";
  for (size_t i = 0; i <= kMaxWalls; ++i) wld += std::to_string(i) + " 0 " + std::to_string(i) + " 1000\n";
  const std::string path = Write("many.wld", wld);
  EXPECT_EQ(ErrorOf([&] { LoadScene(path); }), path + ": the scene has 20001 walls; at most 20000 are supported");
}

}  // namespace
}  // namespace mbl
