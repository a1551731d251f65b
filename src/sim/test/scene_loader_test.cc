#include "sim/scene_loader.h"

#include <gtest/gtest.h>

#include "sim/builtin_files.h"
#include "sim/test/test_util.h"

namespace mbl {
namespace {
using namespace mbl::test;

TEST(Scene, BuiltinDefaultNeedsNoFiles) {
  const WorldModel w = LoadScene("");
  EXPECT_EQ(w.name, "default");
  EXPECT_EQ(w.files.at(0), "builtin:worlds/default.sim");
  EXPECT_EQ(w.files.at(1), "builtin:worlds/warehouse.maz");
  EXPECT_DOUBLE_EQ(w.width, 8 * 0.36);
  EXPECT_DOUBLE_EQ(w.height, 6 * 0.36);
  EXPECT_GT(w.walls.size(), 10u);
  EXPECT_EQ(w.robot.name, "S4Y");
  ASSERT_TRUE(w.robot.camera);
  EXPECT_EQ(w.robot.psds.size(), 3u);
  EXPECT_NEAR(w.start.x, 0.18, 1e-12);
  EXPECT_NEAR(w.start.y, 0.18, 1e-12);
  EXPECT_NEAR(w.start.theta, kPi / 2, 1e-12);
  ASSERT_EQ(w.goals.size(), 1u);
  EXPECT_NEAR(w.goals[0].x, 6.5 * 0.36, 1e-12);  // the far top-right bay
  EXPECT_NEAR(w.goals[0].y, 5.5 * 0.36, 1e-12);
  ASSERT_EQ(w.objects.size(), 1u);
  EXPECT_EQ(w.objects[0].kind, ObjectKind::kCan);
  EXPECT_TRUE(w.warnings.empty());
}

TEST(Scene, BuiltinFilesMatchTheShippedFiles) {
  for (std::string_view path : BuiltinFilePaths()) {
    EXPECT_EQ(*BuiltinFile(path), Slurp(std::string(MBL_SOURCE_DIR) + "/" + std::string(path))) << path;
  }
  EXPECT_FALSE(BuiltinFile("worlds/none.maz"));
  const WorldModel disk = LoadScene(std::string(MBL_SOURCE_DIR) + "/worlds/default.sim");
  const WorldModel builtin = LoadScene("");
  EXPECT_EQ(disk.walls.size(), builtin.walls.size());
  EXPECT_EQ(disk.goals, builtin.goals);
}

TEST(Scene, GoalOptionAddsARedCan) {
  SceneOptions options;
  options.goal = Vec2{1.0, 0.5};
  const WorldModel w = LoadScene(EyeSim("maze1.maz"), options);
  ASSERT_EQ(w.goals.size(), 1u);
  EXPECT_EQ(w.goals[0], (Vec2{1.0, 0.5}));
  ASSERT_EQ(w.objects.size(), 1u);
  EXPECT_EQ(w.objects[0].kind, ObjectKind::kCan);
}

TEST(Scene, UnknownExtension) {
  EXPECT_EQ(ErrorOf([] { ParseScene("", "x.png", {}, NoFiles()); }),
            "x.png: unknown scene type '.png' (expected .sim, .wld, .maz or micromouse .txt)");
}

TEST(Scene, Robots) {
  EXPECT_EQ(LoadRobot("s4y").name, "S4Y");
  EXPECT_EQ(LoadRobot(EyeSim("LabBot.robi")).name, "LabBot2");
  EXPECT_EQ(ErrorOf([] { LoadRobot("Eve"); }),
            "<command line>: unknown robot 'Eve' (built-in: S4Y); give a .robi file");
}

}  // namespace
}  // namespace mbl
