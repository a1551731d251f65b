#include <gtest/gtest.h>

#include <cctype>

#include "sim/test/test_util.h"

namespace mbl {
namespace {
using namespace mbl::test;

// Wall units counted straight from the characters: `|` at even and `_` at odd columns, plus the
// wall under each upper-case start marker.
int CountWallUnits(const std::vector<std::string>& lines) {
  int units = 0;
  for (const std::string& line : lines) {
    for (size_t i = 0; i < line.size(); ++i) {
      const char c = line[i];
      units += (c == '|' && i % 2 == 0) || (c == '_' && i % 2 == 1) ||
               (i % 2 == 1 && (c == 'S' || c == 'U' || c == 'D' || c == 'L' || c == 'R'));
    }
  }
  return units;
}

struct MazCase {
  const char* file;
  double cell;  // m
  Pose2 start;  // cells (x, y from the bottom-left corner), degrees
  size_t warnings;
};

class SharedMaz : public ::testing::TestWithParam<MazCase> {};

TEST_P(SharedMaz, WallsStartAndWarnings) {
  const MazCase& c = GetParam();
  const std::string path = EyeSim(c.file);
  const WorldModel w = LoadScene(path);
  std::vector<std::string> lines = LinesOf(Slurp(path));
  if (!lines.empty() && std::isdigit(static_cast<unsigned char>(lines.back()[0]))) lines.pop_back();
  EXPECT_NEAR(WallLength(w), CountWallUnits(lines) * c.cell, 1e-9);
  EXPECT_NEAR(w.start.x, c.start.x * c.cell, 1e-9);
  EXPECT_NEAR(w.start.y, c.start.y * c.cell, 1e-9);
  EXPECT_NEAR(w.start.theta, DegToRad(c.start.theta), 1e-12);
  EXPECT_EQ(w.warnings.size(), c.warnings);
  EXPECT_EQ(w.robot.name, "S4Y");  // the default robot
  EXPECT_TRUE(w.goals.empty());
  for (const Wall& wall : w.walls) {  // merged walls stay axis-aligned and on the grid
    EXPECT_TRUE(wall.a.x == wall.b.x || wall.a.y == wall.b.y);
    EXPECT_GE(std::min(wall.a.x, wall.a.y), 0);
    EXPECT_LE(std::max(wall.b.x, wall.a.x), w.width + 1e-9);
    EXPECT_LE(std::max(wall.b.y, wall.a.y), w.height + 1e-9);
  }
}

INSTANTIATE_TEST_SUITE_P(
    All, SharedMaz,
    ::testing::Values(MazCase{"maze1.maz", 0.36, {0.5, 0.5, 90}, 0}, MazCase{"maze2.maz", 0.36, {0.5, 0.5, 90}, 0},
                      MazCase{"japan-1982.maz", 0.36, {0.5, 0.5, 90}, 9},  // nine '.'
                      MazCase{"size-example.maz", 0.10, {0.5, 0.5, 90}, 0},
                      MazCase{"rect4.maz", 0.36, {1.5, 8.5, 180}, 3},     // l first; d s r more robots
                      MazCase{"square1.maz", 0.36, {3.5, 1.5, 90}, 0},    // u at an even column
                      MazCase{"square5.maz", 0.36, {1.5, 6.5, -90}, 4}),  // d first; four more robots
    [](const auto& p) {
      std::string name = p.param.file;
      for (char& ch : name) {
        if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
      }
      return name;
    });

TEST(Maz, Maze1ByHand) {
  const WorldModel w = LoadScene(EyeSim("maze1.maz"));
  EXPECT_DOUBLE_EQ(w.width, 1.8);
  EXPECT_DOUBLE_EQ(w.height, 1.8);
  EXPECT_EQ(w.name, "maze1");
  // 15 `_` at odd columns + 20 `|` + the wall under S: 36 cells of wall.
  EXPECT_NEAR(WallLength(w), 36 * 0.36, 1e-9);
}

TEST(Maz, OddCharactersWarnWithLineAndColumn) {
  const std::string path = EyeSim("japan-1982.maz");
  const WorldModel w = LoadScene(path);
  const std::vector<std::string> lines = LinesOf(Slurp(path));
  ASSERT_EQ(w.warnings.size(), 9u);
  for (const LoadWarning& warning : w.warnings) {
    EXPECT_EQ(warning.file, path);
    ASSERT_GE(warning.line, 1);
    ASSERT_GE(warning.column, 1);
    EXPECT_EQ(lines[warning.line - 1][warning.column - 1], '.');
    EXPECT_EQ(warning.message, "unknown character '.'; ignored");
  }
}

TEST(Maz, TinyMazeGeometry) {
  // Two cells side by side, a wall between them, start on the right facing left, 500 mm cells.
  const WorldModel w = ParseMaz(" ___\n|_|L|\n500\n", "t.maz");
  // Top and bottom merge into one wall each (L closes the wall below it); three verticals.
  ASSERT_EQ(w.walls.size(), 5u);
  EXPECT_EQ(w.walls[0].a, (Vec2{0, 0}));
  EXPECT_EQ(w.walls[0].b, (Vec2{1, 0}));
  EXPECT_EQ(w.walls[1].a, (Vec2{0, 0.5}));
  EXPECT_EQ(w.walls[1].b, (Vec2{1, 0.5}));
  EXPECT_NEAR(WallLength(w), 3.5, 1e-12);
  EXPECT_NEAR(w.start.x, 0.75, 1e-12);
  EXPECT_NEAR(w.start.y, 0.25, 1e-12);
  EXPECT_NEAR(w.start.theta, kPi, 1e-12);
  EXPECT_DOUBLE_EQ(w.width, 1.0);
  EXPECT_DOUBLE_EQ(w.height, 0.5);
}

TEST(Maz, MalformedCellSize) {
  EXPECT_EQ(ErrorOf([] { ParseMaz(" _\n|_|\n36x\n", "m.maz"); }),
            "m.maz:3:1: expected cell size in mm (a number), got '36x'");
  EXPECT_EQ(ErrorOf([] { ParseMaz(" _\n|_|\n 360 2\n", "m.maz"); }),
            "m.maz:3:6: expected only the cell size in mm on the last line");
  EXPECT_EQ(ErrorOf([] { ParseMaz(" _\n|_|\n-5\n", "m.maz"); }),
            "m.maz:3:1: cell size must be between 0 and 100000 mm");
}

TEST(Maz, NoStartMarkerStartsBottomLeftFacingUp) {
  const WorldModel w = ParseMaz(" _ _\n|   |\n|_ _|\n", "m.maz");
  EXPECT_NEAR(w.start.x, 0.18, 1e-12);
  EXPECT_NEAR(w.start.y, 0.18, 1e-12);
  EXPECT_NEAR(w.start.theta, kPi / 2, 1e-12);
  EXPECT_TRUE(w.warnings.empty());
}

TEST(Maz, EmptyAndMissing) {
  EXPECT_TRUE(ParseMaz("", "e.maz").walls.empty());
  EXPECT_EQ(ErrorOf([] { LoadScene("/nonexistent/x.maz"); }), "/nonexistent/x.maz: cannot open file");
}

}  // namespace
}  // namespace mbl
