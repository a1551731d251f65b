#include <gtest/gtest.h>

#include "core/file.h"

#include <algorithm>

#include "sim/test/test_util.h"

namespace mbl {
namespace {
using namespace mbl::test;

constexpr const char* kFiles[] = {"50.txt",
                                  "AAMC15Maze.txt",
                                  "apec2012.txt",
                                  "minimaze.txt",
                                  "practice-8x8-a.txt",
                                  "training-10x5-test2.txt",
                                  "training-8x8-test1.txt",
                                  "uk2017f.txt"};

class SharedMicromouse : public ::testing::TestWithParam<const char*> {};

TEST_P(SharedMicromouse, WallsStartGoal) {
  const std::string path = Micromouse(GetParam());
  const std::string text = Slurp(path);
  const std::vector<std::string> lines = LinesOf(text);
  const WorldModel w = LoadScene(path);

  // Every `---` is one cell of wall, every `|` one cell.
  const auto dashes = std::count(text.begin(), text.end(), '-');
  const auto bars = std::count(text.begin(), text.end(), '|');
  ASSERT_EQ(dashes % 3, 0);
  EXPECT_NEAR(WallLength(w), static_cast<double>(dashes / 3 + bars) * 0.36, 1e-9);
  EXPECT_DOUBLE_EQ(w.width, 16 * 0.36);
  EXPECT_DOUBLE_EQ(w.height, 16 * 0.36);
  EXPECT_TRUE(w.warnings.empty());

  // Start: the S cell or the bottom-left one; all of these open to the north there.
  const int rows = static_cast<int>(lines.size() / 2);
  double sx = 0.5, sy = 0.5;
  std::vector<std::pair<double, double>> goals;
  for (size_t k = 1; k < lines.size(); k += 2) {
    for (size_t i = 0; i < lines[k].size(); ++i) {
      const double cx = static_cast<double>(i / 4) + 0.5, cy = rows - 1 - static_cast<double>(k / 2) + 0.5;
      if (lines[k][i] == 'S') std::tie(sx, sy) = std::pair{cx, cy};
      if (lines[k][i] == 'G') goals.emplace_back(cx, cy);
    }
  }
  EXPECT_NEAR(w.start.x, sx * 0.36, 1e-12);
  EXPECT_NEAR(w.start.y, sy * 0.36, 1e-12);
  EXPECT_NEAR(w.start.theta, kPi / 2, 1e-12);

  if (goals.empty()) {
    EXPECT_TRUE(w.goals.empty());
    EXPECT_TRUE(w.objects.empty());
  } else {
    double gx = 0, gy = 0;
    for (auto [x, y] : goals) gx += x / static_cast<double>(goals.size()), gy += y / static_cast<double>(goals.size());
    ASSERT_EQ(w.goals.size(), 1u);
    EXPECT_NEAR(w.goals[0].x, gx * 0.36, 1e-12);
    EXPECT_NEAR(w.goals[0].y, gy * 0.36, 1e-12);
    EXPECT_NEAR(w.goals[0].x, 8 * 0.36, 1e-12);  // the classic centre of a 16x16 maze
    ASSERT_EQ(w.objects.size(), 1u);
    EXPECT_EQ(w.objects[0].kind, ObjectKind::kCan);
    EXPECT_EQ(w.objects[0].colour, (Rgb{220, 20, 20}));
  }
}

INSTANTIATE_TEST_SUITE_P(All, SharedMicromouse, ::testing::ValuesIn(kFiles), [](const auto& p) {
  std::string name = p.param;
  for (char& ch : name) {
    if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
  }
  return name;
});

TEST(Micromouse, CellSizeOption) {
  SceneOptions options;
  options.cell_size = 0.18;
  const WorldModel w = LoadScene(Micromouse("50.txt"), options);
  EXPECT_DOUBLE_EQ(w.width, 16 * 0.18);
  EXPECT_NEAR(w.goals.at(0).x, 8 * 0.18, 1e-12);
  EXPECT_NEAR(w.start.x, 0.09, 1e-12);
}

TEST(Micromouse, SmallMazeByHand) {
  // 2x1 cells; S on the right, closed to the north and east, so it faces south... which is
  // closed too, then west (open).
  const WorldModel w = ParseMicromouse(
      "o---o---o\n"
      "| G   S |\n"
      "o---o---o\n",
      "s.txt", 0.5);
  EXPECT_EQ(w.walls.size(), 4u);  // top, bottom, left, right
  EXPECT_NEAR(WallLength(w), 3.0, 1e-12);
  EXPECT_NEAR(w.start.x, 0.75, 1e-12);
  EXPECT_NEAR(w.start.y, 0.25, 1e-12);
  EXPECT_NEAR(w.start.theta, kPi, 1e-12);
  ASSERT_EQ(w.goals.size(), 1u);
  EXPECT_NEAR(w.goals[0].x, 0.25, 1e-12);
}

TEST(Micromouse, OddCharactersWarn) {
  const WorldModel w = ParseMicromouse(
      "o---o-x-o\n"
      "|   * S |\n"
      "o---o- -o\n",
      "w.txt");
  ASSERT_EQ(w.warnings.size(), 4u);
  EXPECT_EQ(w.warnings[0].line, 1);
  EXPECT_EQ(w.warnings[0].column, 7);
  EXPECT_EQ(w.warnings[0].message, "unexpected character 'x' in a wall; ignored");
  EXPECT_EQ(w.warnings[1].message, "partial wall taken as a whole wall");
  EXPECT_EQ(w.warnings[2].line, 2);
  EXPECT_EQ(w.warnings[2].column, 5);
  EXPECT_EQ(w.warnings[2].message, "unexpected character '*' at a wall position; ignored");
  EXPECT_EQ(w.warnings[3].line, 3);
}

TEST(Micromouse, AWarningQuotingAPieceOfAUtf8CharacterIsStillUtf8) {
  // fuzz_micromouse found it: a warning quoted one byte of a two-byte character, and every JSON
  // writer then threw.
  const WorldModel w = ParseMicromouse("o---o\n| \xc3\xa4 |\no---o\n", "m.txt");
  ASSERT_FALSE(w.warnings.empty());
  for (const LoadWarning& warning : w.warnings) EXPECT_FALSE(FindInvalidUtf8(warning.message)) << warning.message;
}

TEST(Micromouse, MalformedInput) {
  EXPECT_EQ(ErrorOf([] { ParseMicromouse("o---o\n|   |\no---o\n|   |\n", "m.txt"); }),
            "m.txt:5:1: expected a closing post line (o---o)");
  EXPECT_EQ(
      ErrorOf([] { ParseMicromouse("\n", "m.txt"); }),
      "m.txt:1:1: a micromouse maze needs at least one row of cells: a post line (o---o), a cell line and a post line");
  EXPECT_EQ(
      ErrorOf([] { ParseMicromouse("o---o\n|   |\n", "m.txt"); }),
      "m.txt:3:1: a micromouse maze needs at least one row of cells: a post line (o---o), a cell line and a post line");
  std::string wide = "o" + std::string(40001, '-') + "\n|\no\n";
  EXPECT_EQ(ErrorOf([&] { ParseMicromouse(wide, "m.txt"); }),
            "m.txt:1:40002: maze of more than 10000 columns of cells");
  std::string tall;
  for (int i = 0; i < 20003; ++i) tall += i % 2 ? "|   |\n" : "o---o\n";
  EXPECT_EQ(ErrorOf([&] { ParseMicromouse(tall, "m.txt"); }), "m.txt:20002:1: maze of more than 10000 rows of cells");
  SceneOptions bad;
  bad.cell_size = -1;
  EXPECT_EQ(ErrorOf([&] { LoadScene(Micromouse("50.txt"), bad); }),
            "--cell-size: cell size must be between 0 and 100 m");
}

}  // namespace
}  // namespace mbl
