// EyeSim `.maz` mazes (format: see scene_loader.h and roblab.org/eyesim/maze.html).
#include <cctype>
#include <cmath>

#include "robot/text_scan.h"
#include "sim/scene_build.h"
#include "sim/scene_loader.h"

namespace mbl {
namespace {

bool IsBlank(std::string_view s) { return s.find_first_not_of(" \t") == std::string_view::npos; }

// The cell-size line: a number where a maze line would start with a wall or a space.
bool IsSizeLine(std::string_view s) {
  const size_t i = s.find_first_not_of(" \t");
  if (i == std::string_view::npos) return false;
  const char c = s[i];
  const char next = i + 1 < s.size() ? s[i + 1] : ' ';
  return std::isdigit(static_cast<unsigned char>(c)) ||
         ((c == '+' || c == '-') && std::isdigit(static_cast<unsigned char>(next)));
}

std::string Printable(char c) {
  if (std::isprint(static_cast<unsigned char>(c))) return std::string(1, c);
  static const char* hex = "0123456789abcdef";
  const auto u = static_cast<unsigned char>(c);
  return std::string("\\x") + hex[u >> 4] + hex[u & 15];
}

}  // namespace

WorldModel ParseMaz(std::string_view text, const std::string& filename) {
  WorldModel world;
  world.name = SceneName(filename);
  std::vector<TextLine> lines = SplitLines(text);
  while (!lines.empty() && IsBlank(lines.back().text)) lines.pop_back();

  double cell = 0.36;
  if (!lines.empty() && IsSizeLine(lines.back().text)) {
    const TextLine& size_line = lines.back();
    const auto tokens = SplitTokens(size_line.text);
    cell = ParseNumber(filename, size_line.number, tokens[0], "cell size in mm") * 0.001;
    if (tokens.size() > 1) {
      throw InputError({filename, size_line.number, tokens[1].column},
                       "expected only the cell size in mm on the last line");
    }
    if (!(cell > 0 && cell <= 100)) {
      throw InputError({filename, size_line.number, tokens[0].column}, "cell size must be between 0 and 100000 mm");
    }
    lines.pop_back();
    while (!lines.empty() && IsBlank(lines.back().text)) lines.pop_back();
  }

  const int rows = static_cast<int>(lines.size());
  GridWalls grid;
  bool have_start = false;
  int max_columns = 0;
  for (int k = 0; k < rows; ++k) {
    const TextLine& line = lines[k];
    const int bottom = rows - 1 - k;  // grid y of this line's `_` walls; its cells span bottom..bottom+1
    max_columns = std::max(max_columns, static_cast<int>(line.text.size()));
    for (size_t idx = 0; idx < line.text.size(); ++idx) {
      const char c = line.text[idx];
      const int i = static_cast<int>(idx);
      const int column = i + 1;
      const bool even = i % 2 == 0;
      if (c == ' ') continue;
      if (c == '|') {
        if (even) {
          grid.AddVertical(i / 2, bottom);
        } else {
          Warn(world, filename, line.number, column, "'|' at an odd column is not a wall position; ignored");
        }
        continue;
      }
      if (c == '_') {
        if (!even) grid.AddHorizontal(i / 2, bottom);
        continue;  // `_` at a post position only joins the walls either side (as in `___`)
      }
      double heading = 0;
      switch (std::toupper(static_cast<unsigned char>(c))) {
        case 'S':
        case 'U': heading = kPi / 2; break;
        case 'D': heading = -kPi / 2; break;
        case 'L': heading = kPi; break;
        case 'R': heading = 0; break;
        default:
          Warn(world, filename, line.number, column,
               c == 'o' ? "soccer ball 'o' is not supported; ignored"
                        : "unknown character '" + Printable(c) + "'; ignored");
          continue;
      }
      if (std::isupper(static_cast<unsigned char>(c))) grid.AddHorizontal(i / 2, bottom);
      if (have_start) {
        Warn(world, filename, line.number, column, "another start marker; only the first robot is simulated");
        continue;
      }
      have_start = true;
      world.start = {(i / 2 + 0.5) * cell, (bottom + 0.5) * cell, heading};
    }
  }
  if (!have_start) world.start = {0.5 * cell, 0.5 * cell, kPi / 2};  // bottom-left cell, facing up

  world.walls = grid.ToWalls(cell);
  world.width = (max_columns / 2) * cell;
  world.height = std::max(rows - 1, 0) * cell;
  for (const Wall& w : world.walls) {
    world.width = std::max({world.width, w.a.x, w.b.x});
    world.height = std::max({world.height, w.a.y, w.b.y});
  }
  return world;
}

}  // namespace mbl
