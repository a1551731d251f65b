// Micromouse competition mazes in the `o---o` text format (see scene_loader.h).
//   o---o---o     post lines (even lines): `o` posts, `---` a wall between two posts
//   | S     |     cell lines (odd lines): `|` walls between cells, S/G inside a cell
//   o---o---o
#include <algorithm>
#include <cmath>
#include <vector>

#include "robot/text_scan.h"
#include "sim/scene_build.h"
#include "sim/scene_loader.h"

namespace mbl {
namespace {

bool IsBlank(std::string_view s) { return s.find_first_not_of(" \t") == std::string_view::npos; }

char At(std::string_view s, size_t i) { return i < s.size() ? s[i] : ' '; }

}  // namespace

WorldModel ParseMicromouse(std::string_view text, const std::string& filename, double cell_size) {
  if (!(cell_size > 0 && cell_size <= 100)) {
    throw InputError({filename, 0, 0}, "cell size must be between 0 and 100 m");
  }
  WorldModel world;
  world.name = SceneName(filename);
  std::vector<TextLine> lines = SplitLines(text);
  while (!lines.empty() && IsBlank(lines.back().text)) lines.pop_back();
  if (lines.size() < 3) {
    throw InputError(
        {filename, lines.empty() ? 1 : lines.back().number + 1, 1},
        "a micromouse maze needs at least one row of cells: a post line (o---o), a cell line and a post line");
  }
  if (lines.size() % 2 == 0) {
    throw InputError({filename, lines.back().number + 1, 1}, "expected a closing post line (o---o)");
  }
  // 10000 x 10000 cells at most: the grid stays in memory.
  if (lines.size() > 20001)
    throw InputError({filename, lines[20001].number, 1}, "maze of more than 10000 rows of cells");
  size_t longest = 0;
  for (const TextLine& l : lines) {
    if (l.text.size() > 40001)
      throw InputError({filename, l.number, 40002}, "maze of more than 10000 columns of cells");
    longest = std::max(longest, l.text.size());
  }
  const int rows = static_cast<int>(lines.size() / 2);
  const int cols = static_cast<int>(std::max<size_t>(longest, 5) - 1) / 4;

  auto warn_char = [&](const TextLine& l, size_t i, const char* what) {
    Warn(world, filename, l.number, static_cast<int>(i) + 1,
         std::string("unexpected character '") + l.text[i] + "' " + what + "; ignored");
  };
  // Wall presence in grid units, y up: horizontal[y][x] is the wall from (x, y) to (x+1, y),
  // vertical[y][x] the wall from (x, y) to (x, y+1).
  std::vector<std::vector<bool>> horizontal(rows + 1, std::vector<bool>(cols, false));
  std::vector<std::vector<bool>> vertical(rows, std::vector<bool>(cols + 1, false));
  std::vector<Vec2> goal_cells;
  bool have_start = false;
  int start_x = 0, start_y = 0;

  for (size_t k = 0; k < lines.size(); ++k) {
    const TextLine& l = lines[k];
    const std::string_view s = l.text;
    for (size_t i = static_cast<size_t>(4 * cols) + 1; i < s.size(); ++i) {
      if (s[i] != ' ' && s[i] != '\t') warn_char(l, i, "beyond the maze");
    }
    if (k % 2 == 0) {  // post line
      const int y = rows - static_cast<int>(k / 2);
      for (int c = 0; c <= cols; ++c) {
        const size_t post = static_cast<size_t>(4 * c);
        if (At(s, post) != 'o' && At(s, post) != '+' && At(s, post) != ' ') warn_char(l, post, "at a post");
        if (c == cols) break;
        int dashes = 0;
        for (size_t i = post + 1; i <= post + 3; ++i) {
          if (At(s, i) == '-') {
            ++dashes;
          } else if (At(s, i) != ' ') {
            warn_char(l, i, "in a wall");
          }
        }
        if (dashes > 0 && dashes < 3) {
          Warn(world, filename, l.number, static_cast<int>(post) + 2, "partial wall taken as a whole wall");
        }
        horizontal[y][c] = dashes > 0;
      }
    } else {  // cell line
      const int y = rows - 1 - static_cast<int>(k / 2);
      for (int c = 0; c <= cols; ++c) {
        const size_t edge = static_cast<size_t>(4 * c);
        if (At(s, edge) == '|') {
          vertical[y][c] = true;
        } else if (At(s, edge) != ' ') {
          warn_char(l, edge, "at a wall position");
        }
        if (c == cols) break;
        for (size_t i = edge + 1; i <= edge + 3; ++i) {
          const char ch = At(s, i);
          if (ch == 'G') {
            goal_cells.push_back({c + 0.5, y + 0.5});
          } else if (ch == 'S') {
            if (have_start) {
              Warn(world, filename, l.number, static_cast<int>(i) + 1, "another start cell; ignored");
            } else {
              have_start = true;
              start_x = c;
              start_y = y;
            }
          } else if (ch != ' ') {
            warn_char(l, i, "in a cell");
          }
        }
      }
    }
  }

  GridWalls grid;
  for (int y = 0; y <= rows; ++y) {
    for (int x = 0; x < cols; ++x) {
      if (horizontal[y][x]) grid.AddHorizontal(x, y);
    }
  }
  for (int y = 0; y < rows; ++y) {
    for (int x = 0; x <= cols; ++x) {
      if (vertical[y][x]) grid.AddVertical(x, y);
    }
  }
  world.walls = grid.ToWalls(cell_size);
  world.width = cols * cell_size;
  world.height = rows * cell_size;

  // Face the first open side of the start cell: north, east, south, west.
  double heading = kPi / 2;
  if (horizontal[start_y + 1][start_x]) {
    if (!vertical[start_y][start_x + 1]) {
      heading = 0;
    } else if (!horizontal[start_y][start_x]) {
      heading = -kPi / 2;
    } else if (!vertical[start_y][start_x]) {
      heading = kPi;
    }
  }
  world.start = {(start_x + 0.5) * cell_size, (start_y + 0.5) * cell_size, heading};

  if (!goal_cells.empty()) {
    Vec2 centre;
    for (const Vec2& g : goal_cells) centre = centre + g;
    centre = (cell_size / static_cast<double>(goal_cells.size())) * centre;
    AddGoalCan(world, {centre.x, centre.y, 0});
  }
  return world;
}

}  // namespace mbl
