#include <gtest/gtest.h>

#include <cctype>
#include <cstdio>
#include <tuple>

#include "sim/test/test_util.h"

namespace mbl {
namespace {
using namespace mbl::test;

// Wall count and length straight from the text: lines starting with a number, first four numbers.
std::pair<size_t, double> CountWalls(const std::string& path) {
  size_t count = 0;
  double length = 0;
  for (const std::string& line : LinesOf(Slurp(path))) {
    double x1, y1, x2, y2;
    if (!line.empty() && std::isdigit(static_cast<unsigned char>(line[0])) &&
        std::sscanf(line.c_str(), "%lf %lf %lf %lf", &x1, &y1, &x2, &y2) == 4) {
      ++count;
      length += std::hypot(x2 - x1, y2 - y1) / 1000;
    }
  }
  return {count, length};
}

TEST(Wld, Soccer1998ByHand) {
  const WorldModel w = LoadScene(EyeSim("Soccer1998.wld"));
  ASSERT_EQ(w.walls.size(), 12u);
  EXPECT_NEAR(WallLength(w), 9.314, 1e-9);  // summed by hand from the file
  EXPECT_DOUBLE_EQ(w.width, 3.1);
  EXPECT_DOUBLE_EQ(w.height, 1.53);
  EXPECT_EQ(w.walls[2].colour, (Rgb{255, 255, 0}));
  EXPECT_DOUBLE_EQ(w.walls[2].thickness, 0.018);
  EXPECT_DOUBLE_EQ(w.walls[2].height, 0.1);
  EXPECT_EQ(w.walls[9].colour, (Rgb{0, 0, 255}));
  // No position: the centre of the field, facing +x.
  EXPECT_DOUBLE_EQ(w.start.x, 1.55);
  EXPECT_DOUBLE_EQ(w.start.y, 0.765);
  EXPECT_DOUBLE_EQ(w.start.theta, 0);
  ASSERT_EQ(w.warnings.size(), 1u);
  EXPECT_EQ(w.warnings[0].line, 7);
  EXPECT_EQ(w.warnings[0].column, 1);
  EXPECT_EQ(w.warnings[0].message, "floor textures are not supported; ignored");
}

TEST(Wld, CurvedMatchesTheText) {
  const std::string path = EyeSim("curved.wld");
  const WorldModel w = LoadScene(path);
  const auto [count, length] = CountWalls(path);
  EXPECT_EQ(w.walls.size(), count);
  EXPECT_EQ(count, 54u);
  EXPECT_NEAR(WallLength(w), length, 1e-9);
  EXPECT_DOUBLE_EQ(w.walls[7].thickness, 0.005);
  EXPECT_DOUBLE_EQ(w.walls[7].height, 0.01);
  EXPECT_DOUBLE_EQ(w.start.x, 0.3);
  EXPECT_DOUBLE_EQ(w.start.y, 0.3);
  EXPECT_NEAR(w.start.theta, kPi / 2, 1e-12);
  EXPECT_EQ(w.warnings.size(), 1u);  // floor_texture
}

// (file, wall lines in it, walls loaded): hallway-sm.wld's "2761 720 720 720" overlaps two
// walls of its line, and the three become one.
class PushedWld : public ::testing::TestWithParam<std::tuple<const char*, size_t, size_t>> {};

TEST_P(PushedWld, PushFrameMovesWallsAndStart) {
  const auto [file, lines, walls] = GetParam();
  const std::string path = EyeSim(file);
  const WorldModel w = LoadScene(path);
  const auto [count, length] = CountWalls(path);
  EXPECT_EQ(count, lines);
  EXPECT_EQ(w.walls.size(), walls);
  if (lines == walls) {
    EXPECT_NEAR(WallLength(w), length, 1e-9);
    EXPECT_TRUE(w.warnings.empty());
  } else {
    EXPECT_LT(WallLength(w), length);
    ASSERT_EQ(w.warnings.size(), 1u);
    EXPECT_EQ(w.warnings[0].message,
              std::to_string(lines - walls) + " walls overlapped others on the same line and were merged into them");
  }
  // `push 1199 961 0` then `0 0 0 3600` and `position 360 3420 0`.
  EXPECT_NEAR(w.walls[0].a.x, 1.199, 1e-12);
  EXPECT_NEAR(w.walls[0].a.y, 0.961, 1e-12);
  EXPECT_NEAR(w.walls[0].b.y, 4.561, 1e-12);
  EXPECT_NEAR(w.start.x, 1.559, 1e-12);
  EXPECT_NEAR(w.start.y, 4.381, 1e-12);
  EXPECT_DOUBLE_EQ(w.start.theta, 0);
  EXPECT_DOUBLE_EQ(w.width, 12.123);
  EXPECT_DOUBLE_EQ(w.height, 5.672);
}

INSTANTIATE_TEST_SUITE_P(Shared, PushedWld,
                         ::testing::Values(std::tuple{"hallway-sm.wld", size_t{30}, size_t{28}},
                                           std::tuple{"serp-sm.wld", size_t{13}, size_t{13}}));

TEST(Wld, NestedFramesRotateAndPop) {
  const WorldModel w = ParseWld(
      "push 1000 0 90\n"
      "  push 0 1000 0   ; nested: at (0, 1) of a frame rotated by 90 degrees\n"
      "    0 0 1000 0\n"
      "  pop\n"
      "  position 0 0 90 # comment\n"
      "pop\n"
      "0 0 0 500 20 50 1 2 3\n",
      "n.wld");
  ASSERT_EQ(w.walls.size(), 2u);
  EXPECT_NEAR(w.walls[0].a.x, 0, 1e-12);
  EXPECT_NEAR(w.walls[0].a.y, 0, 1e-12);
  EXPECT_NEAR(w.walls[0].b.x, 0, 1e-12);
  EXPECT_NEAR(w.walls[0].b.y, 1, 1e-12);
  EXPECT_NEAR(w.start.x, 1, 1e-12);
  EXPECT_NEAR(w.start.y, 0, 1e-12);
  EXPECT_NEAR(std::fabs(w.start.theta), kPi, 1e-12);  // facing -x
  EXPECT_EQ(w.walls[1].colour, (Rgb{1, 2, 3}));
  EXPECT_DOUBLE_EQ(w.walls[1].thickness, 0.02);
  EXPECT_DOUBLE_EQ(w.walls[1].height, 0.05);
}

TEST(Wld, MalformedInput) {
  EXPECT_EQ(ErrorOf([] { ParseWld("width 100\n0 0 1x 5\n", "b.wld"); }),
            "b.wld:2:5: expected wall x2 in mm (a number), got '1x'");
  EXPECT_EQ(ErrorOf([] { ParseWld("0 0 10\n", "b.wld"); }),
            "b.wld:1:7: expected wall y2 in mm (a number), got end of line");
  EXPECT_EQ(ErrorOf([] { ParseWld("0 0 10 10 5 5 255 0\n", "b.wld"); }),
            "b.wld:1:20: expected a colour as three values R G B");
  EXPECT_EQ(ErrorOf([] { ParseWld("0 0 10 10 5 5 255 0 256\n", "b.wld"); }),
            "b.wld:1:21: colour channel must be 0..255");
  EXPECT_EQ(ErrorOf([] { ParseWld("\n pop\n", "b.wld"); }), "b.wld:2:2: pop without a matching push");
  EXPECT_EQ(ErrorOf([] { ParseWld("position 1 2\n", "b.wld"); }),
            "b.wld:1:13: expected start position angle in degrees (a number), got end of line");
  EXPECT_EQ(ErrorOf([] { ParseWld("push 1e300 0 0\n", "b.wld"); }), "b.wld:1:1: coordinates beyond 10 km");
}

TEST(Wld, UnknownKeywordsWarn) {
  const WorldModel w = ParseWld("ball 1350 1028\n0 0 0 0\n", "u.wld");
  ASSERT_EQ(w.warnings.size(), 2u);
  EXPECT_EQ(w.warnings[0].message, "unknown keyword 'ball'; line ignored");
  EXPECT_EQ(w.warnings[1].message, "zero-length wall ignored");
  EXPECT_TRUE(w.walls.empty());
}

}  // namespace
}  // namespace mbl
