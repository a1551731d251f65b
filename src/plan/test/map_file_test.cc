// World memory files: the ROS map_server format, written and read back, and bad files refused
// with the file and line.
#include "plan/map_file.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "core/error.h"

namespace mbl {
namespace {

std::string Dir() {
  const auto dir = std::filesystem::temp_directory_path() / ("mbl_map_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return dir.string();
}

void Write(const std::string& path, const std::string& text) { std::ofstream(path, std::ios::binary) << text; }

TEST(MapFile, WritesAndReadsTheSameMemory) {
  WorldMemory m;
  m.grid.resolution = 0.05;
  m.grid.origin = {-1.25, 0.5};
  m.grid.width = 3;
  m.grid.height = 2;
  m.grid.cells = {0, 100, -1, -1, 0, 100};  // row y = 0, then y = 1
  m.correction = {0.01, -0.02, 0.003};
  m.places = {{"box", {1.5, 2.25}}, {"target", {-0.5, 3}}};
  const std::string path = Dir() + "/memory.yaml";
  SaveWorldMemory(m, path);
  EXPECT_TRUE(std::filesystem::exists(Dir() + "/memory.pgm"));
  const WorldMemory back = LoadWorldMemory(path);
  EXPECT_EQ(back.grid.width, 3);
  EXPECT_EQ(back.grid.height, 2);
  EXPECT_EQ(back.grid.cells, m.grid.cells);
  EXPECT_DOUBLE_EQ(back.grid.origin.x, -1.25);
  EXPECT_DOUBLE_EQ(back.grid.resolution, 0.05);
  EXPECT_EQ(back.places, m.places);
  EXPECT_NEAR(back.correction.theta, 0.003, 1e-12);
  // The cell at a point, as ROS has it: the origin is the bottom-left cell's outer corner.
  EXPECT_EQ(back.grid.At({-1.25 + 0.06, 0.5 + 0.01}), OccupancyGrid::kOccupied);
  EXPECT_EQ(back.grid.At({-1.25 + 0.11, 0.5 + 0.06}), OccupancyGrid::kOccupied);
  EXPECT_EQ(back.grid.At({-2, 0}), OccupancyGrid::kUnknown);
}

TEST(MapFile, ReadsAMapServerMapWithItsOwnThresholds) {
  // As map_server's own examples write them: a comment, negate 0, a 2 x 2 image of black, white,
  // mid grey and light grey.
  const std::string dir = Dir();
  Write(dir + "/ros.pgm", std::string("P5\n# CREATOR: map_saver\n2 2\n255\n") + '\x00' + '\xfe' + '\xcd' + '\xf0');
  Write(dir + "/ros.yaml",
        "image: ros.pgm\nresolution: 0.1\norigin: [-1.0, -2.0, 0.0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: "
        "0.196\n");
  const WorldMemory m = LoadWorldMemory(dir + "/ros.yaml");
  // Row 0 of the image is the top: the grid's second row.
  EXPECT_EQ(m.grid.cells, (std::vector<int8_t>{-1, 0, 100, 0}));
  EXPECT_TRUE(m.places.empty());
}

TEST(MapFile, BadFilesNameTheFileAndLine) {
  const std::string dir = Dir();
  Write(dir + "/ok.pgm", std::string("P5 1 1 255\n") + '\xfe');
  const auto error = [&](const std::string& yaml) {
    Write(dir + "/bad.yaml", yaml);
    try {
      LoadWorldMemory(dir + "/bad.yaml");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(error("image: ok.pgm\nresolution: 0.05\n").find("bad.yaml:1:1: expected 'origin:'"), std::string::npos)
      << error("image: ok.pgm\nresolution: 0.05\n");
  EXPECT_NE(error("image: ok.pgm\nresolution: fine\norigin: [0, 0, 0]\n").find("bad.yaml:2:13: expected resolution"),
            std::string::npos);
  EXPECT_NE(error("image: ok.pgm\nresolution: 0.05\norigin: [0, 0, 1]\n").find("rotated"), std::string::npos);
  EXPECT_NE(
      error("image: ok.pgm\nresolution: 0.05\norigin: [0, 0, 0]\ncolour: red\n").find("bad.yaml:4:1: unknown key"),
      std::string::npos);
  EXPECT_NE(error("image: none.pgm\nresolution: 0.05\norigin: [0, 0, 0]\n").find("none.pgm"), std::string::npos);
  Write(dir + "/short.pgm", "P5 4 4 255\nab");
  EXPECT_NE(error("image: short.pgm\nresolution: 0.05\norigin: [0, 0, 0]\n").find("expected 16"), std::string::npos);
  Write(dir + "/huge.pgm", "P5 100000 1 255\n");
  EXPECT_NE(error("image: huge.pgm\nresolution: 0.05\norigin: [0, 0, 0]\n").find("width (1..4000)"), std::string::npos);
  EXPECT_NE(error("image: ok.pgm\nresolution: 0.05\norigin: [0, 0, 0]\nmbl_places: {box: [1]}\n").find("[x, y]"),
            std::string::npos);
  EXPECT_NE(error("image: ok.pgm\nresolution: 0.05\norigin: [0, 0, 0]\nmbl_places: {\"a: b\": [1, 2]}\n")
                .find("bad.yaml:4:14: expected a place name"),
            std::string::npos)
      << error("image: ok.pgm\nresolution: 0.05\norigin: [0, 0, 0]\nmbl_places: {\"a: b\": [1, 2]}\n");
}

TEST(MapFile, WithoutThresholdsUnknownStaysUnknown) {
  const std::string dir = Dir();
  Write(dir + "/plain.pgm", std::string("P5 3 1 255\n") + '\x00' + '\xfe' + '\xcd');
  Write(dir + "/plain.yaml", "image: plain.pgm\nresolution: 0.05\norigin: [0, 0, 0]\n");
  EXPECT_EQ(LoadWorldMemory(dir + "/plain.yaml").grid.cells, (std::vector<int8_t>{100, 0, -1}));
}

}  // namespace
}  // namespace mbl
