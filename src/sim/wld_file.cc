// EyeSim `.wld` worlds (EWF, the extended world format; see scene_loader.h).
#include <cmath>
#include <vector>

#include "robot/text_scan.h"
#include "sim/scene_build.h"
#include "sim/scene_loader.h"

namespace mbl {
namespace {

constexpr double kMm = 0.001;

// The values of one line with located, typed accessors.
struct Line {
  const std::string& file;
  const TextLine& text;
  std::vector<Token> tokens;

  double Number(size_t i, std::string_view what) const {
    if (i >= tokens.size()) {
      throw InputError({file, text.number, static_cast<int>(text.text.size()) + 1},
                       "expected " + std::string(what) + " (a number), got end of line");
    }
    return ParseNumber(file, text.number, tokens[i], what);
  }
  [[noreturn]] void Fail(size_t i, const std::string& message) const {
    const int column = i < tokens.size() ? tokens[i].column : static_cast<int>(text.text.size()) + 1;
    throw InputError({file, text.number, column}, message);
  }
  // Keeps coordinates physical (and finite after frame transforms).
  Vec2 InRange(Vec2 p) const {
    if (!(std::fabs(p.x) <= kMaxCoordinate && std::fabs(p.y) <= kMaxCoordinate)) {
      Fail(0, "coordinates beyond 10 km");
    }
    return p;
  }
  // x y phi (mm, mm, degrees) from token `i` on.
  Pose2 Pose(size_t i, std::string_view what) const {
    const std::string w(what);
    return {Number(i, w + " x in mm") * kMm, Number(i + 1, w + " y in mm") * kMm,
            WrapDegrees(Number(i + 2, w + " angle in degrees"))};
  }
};

uint8_t Channel(const Line& l, size_t i) {
  const int v = ParseInt(l.file, l.text.number, l.tokens[i], "colour channel 0..255");
  if (v < 0 || v > 255) l.Fail(i, "colour channel must be 0..255");
  return static_cast<uint8_t>(v);
}

}  // namespace

WorldModel ParseWld(std::string_view text, const std::string& filename) {
  WorldModel world;
  world.name = SceneName(filename);
  std::vector<Pose2> frames{Pose2{}};  // frames.back() maps the current push frame into the world
  bool have_position = false;
  for (const TextLine& text_line : SplitLines(text)) {
    Line l{filename, text_line, SplitTokens(text_line.text, ";#")};
    if (l.tokens.empty()) continue;
    const std::string_view key = l.tokens[0].text;
    double ignored = 0;
    if (TryParseNumber(key, ignored)) {  // a wall: x1 y1 x2 y2 [thickness [height [R G B]]]
      Wall w;
      w.a = l.InRange(frames.back().ToWorld({l.Number(0, "wall x1 in mm") * kMm, l.Number(1, "wall y1 in mm") * kMm}));
      w.b = l.InRange(frames.back().ToWorld({l.Number(2, "wall x2 in mm") * kMm, l.Number(3, "wall y2 in mm") * kMm}));
      if (l.tokens.size() > 4) w.thickness = l.Number(4, "wall thickness in mm") * kMm;
      if (l.tokens.size() > 5) w.height = l.Number(5, "wall height in mm") * kMm;
      if (!(w.thickness >= 0 && w.thickness <= 10 && w.height >= 0 && w.height <= 100)) {
        l.Fail(4, "wall thickness must be 0..10 m and height 0..100 m");
      }
      if (l.tokens.size() > 6) {
        if (l.tokens.size() < 9) l.Fail(l.tokens.size(), "expected a colour as three values R G B");
        w.colour = {Channel(l, 6), Channel(l, 7), Channel(l, 8)};
      }
      if (l.tokens.size() > 9) Warn(world, filename, text_line.number, l.tokens[9].column, "extra values ignored");
      if (w.a == w.b) {
        Warn(world, filename, text_line.number, l.tokens[0].column, "zero-length wall ignored");
      } else {
        world.walls.push_back(w);
      }
    } else if (key == "width" || key == "height") {
      const double v = l.Number(1, "world " + std::string(key) + " in mm") * kMm;
      if (!(v >= 0 && v <= kMaxCoordinate)) l.Fail(1, "world " + std::string(key) + " must be 0..10 km");
      (key == "width" ? world.width : world.height) = v;
    } else if (key == "position") {
      world.start = Compose(frames.back(), l.Pose(1, "start position"));
      l.InRange(world.start.Position());
      have_position = true;
    } else if (key == "push") {
      if (frames.size() > 1000) l.Fail(0, "push frames nested more than 1000 deep");
      frames.push_back(Compose(frames.back(), l.Pose(1, "push frame")));
      l.InRange(frames.back().Position());
    } else if (key == "pop") {
      if (frames.size() == 1) l.Fail(0, "pop without a matching push");
      frames.pop_back();
    } else if (key == "floor_texture") {
      Warn(world, filename, text_line.number, l.tokens[0].column, "floor textures are not supported; ignored");
    } else {
      Warn(world, filename, text_line.number, l.tokens[0].column,
           "unknown keyword '" + std::string(key) + "'; line ignored");
    }
  }
  if (!have_position) world.start = {world.width / 2, world.height / 2, 0};
  return world;
}

}  // namespace mbl
