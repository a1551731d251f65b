#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>

#include "sim/test/test_util.h"

namespace mbl {
namespace {
using namespace mbl::test;
namespace fs = std::filesystem;

// A scratch copy of an EyeSim tree: the shared .sim files name %sim%/worlds/... paths.
class SimTree : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::path(::testing::TempDir()) / ("mbl_sim_" + std::to_string(::getpid()) + "_" +
                                              ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(root_);
    fs::create_directories(root_);
  }
  void TearDown() override { fs::remove_all(root_); }
  void Copy(const std::string& from, const std::string& to) {
    fs::create_directories((root_ / to).parent_path());
    fs::copy_file(from, root_ / to);
  }
  fs::path root_;
};

// A robot's noise figures beside its file (NAME.noise.yaml), a scene's over them (`noise FILE`),
// both read as scene files (so recordings attach them) and errors named in the noise file.
TEST_F(SimTree, NoiseFilesOfTheRobotAndOfTheScene) {
  Copy(EyeSim("S4Y.robi"), "robots/S4Y.robi");
  const auto write = [&](const std::string& name, const std::string& text) {
    fs::create_directories((root_ / name).parent_path());
    std::ofstream(root_ / name) << text;
  };
  write("robots/S4Y.noise.yaml", "psd:\n  sigma_at_1m: 0.05\n");
  write("worn.yaml", "base: ideal\nwheels:\n  slip: 0.05\n");
  write("plain.sim", "robi robots/S4Y.robi 500 500 0\n");
  write("worn.sim", "noise worn.yaml\nrobi robots/S4Y.robi 500 500 0\n");
  write("builtin.sim", "robi S4Y 500 500 0\n");
  const WorldModel plain = LoadScene((root_ / "plain.sim").string());
  ASSERT_TRUE(plain.noise);
  EXPECT_EQ(plain.noise->psd.sigma_at_1m, 0.05);
  EXPECT_EQ(plain.noise->wheels, RealisticNoise().wheels);
  EXPECT_EQ(std::count(plain.files.begin(), plain.files.end(), (root_ / "robots/S4Y.noise.yaml").string()), 1);
  const WorldModel worn = LoadScene((root_ / "worn.sim").string());
  ASSERT_TRUE(worn.noise);
  NoiseModel slip;
  slip.wheels.slip = 0.05;
  EXPECT_EQ(*worn.noise, slip);  // the scene's figures win
  EXPECT_EQ(std::count(worn.files.begin(), worn.files.end(), (root_ / "worn.yaml").string()), 1);
  EXPECT_FALSE(LoadScene((root_ / "builtin.sim").string()).noise);  // the built-in figures

  write("bad.sim", "robi robots/S4Y.robi\nnoise bad.yaml\n");
  write("bad.yaml", "camera:\n  vignetting: 2\n");
  EXPECT_EQ(ErrorOf([&] { LoadScene((root_ / "bad.sim").string()); }),
            (root_ / "bad.yaml").string() + ":2:15: expected a number from 0 to 0.9 for 'vignetting'");
  write("missing.sim", "noise nowhere.yaml\n");
  EXPECT_NE(ErrorOf([&] { LoadScene((root_ / "missing.sim").string()); }).find("missing.sim:1:7: cannot open file"),
            std::string::npos);
  write("twice.sim", "noise worn.yaml\nnoise worn.yaml\n");
  EXPECT_NE(ErrorOf([&] { LoadScene((root_ / "twice.sim").string()); }).find("twice.sim:2:1: a second noise file"),
            std::string::npos);
}

TEST_F(SimTree, PanTilt) {
  Copy(EyeSim("PanTilt.sim"), "PanTilt.sim");
  Copy(EyeSim("Soccer1998.wld"), "worlds/worlds/Soccer1998.wld");
  Copy(EyeSim("S4Y.robi"), "S4Y.robi");
  SceneOptions options;
  options.sim_root = root_.string();
  const WorldModel w = LoadScene((root_ / "PanTilt.sim").string(), options);
  EXPECT_EQ(w.name, "PanTilt");
  EXPECT_EQ(w.walls.size(), 12u);
  ASSERT_EQ(w.objects.size(), 1u);  // %sim%/worlds/objects/can/can.ms3d: a can
  EXPECT_EQ(w.objects[0].kind, ObjectKind::kCan);
  EXPECT_DOUBLE_EQ(w.objects[0].pose.x, 0.8);
  EXPECT_DOUBLE_EQ(w.objects[0].friction, 0.0);
  ASSERT_EQ(w.goals.size(), 1u);
  EXPECT_EQ(w.goals[0], (Vec2{0.8, 0.8}));
  EXPECT_EQ(w.robot.name, "S4Y");
  EXPECT_EQ(w.robot.camera->width, 80);  // the shared S4Y.robi, not the built-in one
  EXPECT_DOUBLE_EQ(w.start.x, 0.4);
  EXPECT_DOUBLE_EQ(w.start.y, 0.8);
  EXPECT_DOUBLE_EQ(w.start.theta, 0);
  ASSERT_EQ(w.files.size(), 3u);
  EXPECT_EQ(w.files[1], (root_ / "worlds/worlds/Soccer1998.wld").string());
  EXPECT_EQ(w.warnings.size(), 1u);  // the world's floor_texture
}

TEST_F(SimTree, MazeSearchWithSimRootDefaultingToTheSimDirectory) {
  Copy(EyeSim("MazeSearch.sim"), "MazeSearch.sim");
  Copy(EyeSim("maze1.maz"), "worlds/mazes/maze1.maz");
  Copy(EyeSim("LabBot.robi"), "robots/Eve/Eve.robi");
  const WorldModel w = LoadScene((root_ / "MazeSearch.sim").string());
  EXPECT_EQ(w.robot.name, "LabBot2");
  EXPECT_NEAR(WallLength(w), 36 * 0.36, 1e-9);
  EXPECT_NEAR(w.start.x, 0.18, 1e-12);  // the maze's S: robi gives no position
  EXPECT_NEAR(w.start.theta, kPi / 2, 1e-12);
  EXPECT_TRUE(w.warnings.empty());
}

TEST(Sim, SharedFilesNameTheMissingEyeSimTree) {
  const std::string shared = fs::path(MBL_THIRD_PARTY_DIR).lexically_normal().string();
  const std::string pan = EyeSim("PanTilt.sim");
  EXPECT_EQ(ErrorOf([&] { LoadScene(pan); }),
            pan + ":2:7: cannot open file '" + shared +
                "/eyesim/worlds/worlds/Soccer1998.wld' (%sim% is the .sim's directory unless --sim-root DIR is given)");
  const std::string maze = EyeSim("MazeSearch.sim");
  EXPECT_EQ(ErrorOf([&] { LoadScene(maze); }),
            maze + ":2:6: cannot open file '" + shared +
                "/eyesim/worlds/mazes/maze1.maz' (%sim% is the .sim's directory unless --sim-root DIR is given)");
  SceneOptions options;
  options.sim_root = "/elsewhere";
  EXPECT_EQ(ErrorOf([&] { LoadScene(maze, options); }),
            maze + ":2:6: cannot open file '/elsewhere/worlds/mazes/maze1.maz' (%sim% is '/elsewhere')");
}

FileReader Files(const std::map<std::string, std::string>& files) {
  return [files](const std::string& path) -> std::optional<std::string> {
    auto it = files.find(path);
    if (it == files.end()) return std::nullopt;
    return it->second;
  };
}

TEST(Sim, ObjectsRobotsAndPositionsFromABuffer) {
  const WorldModel w = ParseSim(
      "world room.wld\n"
      "object 100 200 90 0.7 box.ms3d\n"
      "object 300 200 0 0.4 models/Coke_Can.obj\n"
      "can 500 600\n"
      "robi S4Y mydrive 1000 500 180\n"
      "ball 1 2\n",
      "dir/s.sim", {}, Files({{"dir/room.wld", "0 0 2000 0\n"}}));
  ASSERT_EQ(w.walls.size(), 1u);
  ASSERT_EQ(w.objects.size(), 3u);
  EXPECT_EQ(w.objects[0].kind, ObjectKind::kBox);
  EXPECT_DOUBLE_EQ(w.objects[0].friction, 0.7);
  EXPECT_NEAR(w.objects[0].pose.theta, kPi / 2, 1e-12);
  EXPECT_EQ(w.objects[1].kind, ObjectKind::kCan);
  EXPECT_EQ(w.objects[2].kind, ObjectKind::kCan);
  ASSERT_EQ(w.goals.size(), 2u);
  EXPECT_EQ(w.goals[1], (Vec2{0.5, 0.6}));
  EXPECT_EQ(w.robot.name, "S4Y");
  EXPECT_EQ(w.robot.source, "builtin:robots/s4y.robi");
  EXPECT_DOUBLE_EQ(w.start.x, 1.0);
  EXPECT_NEAR(w.start.theta, kPi, 1e-12);
  ASSERT_EQ(w.warnings.size(), 1u);
  EXPECT_EQ(w.warnings[0].message, "unknown keyword 'ball'; line ignored");
  EXPECT_EQ(w.warnings[0].line, 6);
}

TEST(Sim, PostsAreFixedColouredLandmarksNotGoals) {
  const WorldModel w = ParseSim("post 1900 600 220 30 30\npost -500 0 0 0 255\n", "s.sim", {}, NoFiles());
  ASSERT_EQ(w.objects.size(), 2u);
  EXPECT_EQ(w.objects[0].kind, ObjectKind::kPost);
  EXPECT_NEAR(w.objects[0].pose.x, 1.9, 1e-12);
  EXPECT_NEAR(w.objects[0].pose.y, 0.6, 1e-12);
  EXPECT_EQ(w.objects[0].colour[0], 220);
  EXPECT_EQ(w.objects[1].colour[2], 255);
  EXPECT_TRUE(w.goals.empty());
  EXPECT_EQ(ErrorOf([&] { ParseSim("post 1 2 3 4\n", "s.sim", {}, NoFiles()); }),
            "s.sim:1:10: expected post x y R G B (mm, colour 0..255)");
  EXPECT_EQ(ErrorOf([&] { ParseSim("post 1 2 3 4 256\n", "s.sim", {}, NoFiles()); }),
            "s.sim:1:14: expected a colour channel 0..255");
  EXPECT_EQ(ErrorOf([&] { ParseSim("post 1 2 3 4.5 6\n", "s.sim", {}, NoFiles()); }),
            "s.sim:1:12: expected a colour channel 0..255");
  EXPECT_EQ(ErrorOf([&] { ParseSim("post 1e12 2 3 4 5\n", "s.sim", {}, NoFiles()); }),
            "s.sim:1:6: coordinates beyond 10 km");
}

TEST(Sim, MalformedInput) {
  const FileReader none = NoFiles();
  EXPECT_EQ(ErrorOf([&] { ParseSim("can 1 2x 0\n", "s.sim", {}, none); }),
            "s.sim:1:7: expected can position y in mm (a number), got '2x'");
  EXPECT_EQ(ErrorOf([&] { ParseSim("\nrobi Eve\n", "s.sim", {}, none); }),
            "s.sim:2:6: unknown robot 'Eve' (built-in: S4Y); give a .robi file");
  EXPECT_EQ(ErrorOf([&] { ParseSim("robi S4Y.robi\n", "d/s.sim", {}, none); }),
            "d/s.sim:1:6: cannot open file 'd/S4Y.robi'");
  EXPECT_EQ(ErrorOf([&] { ParseSim("robi S4Y prog 1 2\n", "s.sim", {}, none); }),
            "s.sim:1:18: expected robot position angle in degrees (a number), got end of line");
  EXPECT_EQ(ErrorOf([&] { ParseSim("world\n", "s.sim", {}, none); }), "s.sim:1:6: expected a world or maze file name");
  EXPECT_EQ(ErrorOf([&] {
              ParseSim("world x.sim\n", "s.sim", {}, Files({{"x.sim", ""}}));
            }),
            "s.sim:1:7: a .sim scene cannot include another .sim scene");
  EXPECT_EQ(ErrorOf([&] {
              ParseSim("maze m.maz\n", "s.sim", {}, Files({{"m.maz", "|_|\n36o\n"}}));
            }),
            "m.maz:2:1: expected cell size in mm (a number), got '36o'");
}

}  // namespace
}  // namespace mbl
