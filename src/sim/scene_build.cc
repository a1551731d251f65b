#include "sim/scene_build.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <tuple>

#include "core/error.h"
#include "core/file.h"
#include "sim/raycast.h"

namespace mbl {

std::vector<Wall> GridWalls::ToWalls(double cell) const {
  std::vector<Wall> walls;
  // Each set is sorted by (line, position): consecutive positions on one line form a run.
  auto merge = [&](const std::set<std::pair<int, int>>& pieces, bool horizontal) {
    for (auto it = pieces.begin(); it != pieces.end();) {
      const int line = it->first, start = it->second;
      int end = start + 1;
      for (++it; it != pieces.end() && it->first == line && it->second == end; ++it) ++end;
      Wall w;
      if (horizontal) {
        w.a = {start * cell, line * cell};
        w.b = {end * cell, line * cell};
      } else {
        w.a = {line * cell, start * cell};
        w.b = {line * cell, end * cell};
      }
      walls.push_back(w);
    }
  };
  merge(horizontal_, true);
  merge(vertical_, false);
  return walls;
}

WorldObject MakeCan(Pose2 pose, const std::string& model) {
  WorldObject can;  // WorldObject's defaults describe the red can
  can.kind = ObjectKind::kCan;
  can.pose = pose;
  can.model = model;
  return can;
}

WorldObject MakePost(Vec2 position, Rgb colour) {
  WorldObject post;
  post.kind = ObjectKind::kPost;
  post.pose = {position.x, position.y, 0};
  post.radius = 0.03;  // a 6 cm pole, taller than the walls: seen over them
  post.height = 0.25;
  post.mass = 1;
  post.colour = colour;
  post.model = "post";
  return post;
}

WorldObject MakeBox(Pose2 pose, const std::string& model) {
  WorldObject box;
  box.kind = ObjectKind::kBox;
  box.pose = pose;
  box.radius = 0.05;  // a 10 cm cardboard box: pushable by a 186 mm robot
  box.height = 0.1;
  box.mass = 0.3;
  box.colour = {190, 140, 80};
  box.model = model;
  return box;
}

void AddGoalCan(WorldModel& world, Pose2 pose, const std::string& model) {
  world.objects.push_back(MakeCan(pose, model));
  world.goals.push_back(pose.Position());
}

void Warn(WorldModel& world, const std::string& file, int line, int column, const std::string& message) {
  // Warnings quote the input, cut anywhere; they go into JSON, which must be UTF-8.
  world.warnings.push_back({file, line, column, EscapeInvalidUtf8(message)});
}

std::string SceneName(const std::string& filename) { return std::filesystem::path(filename).stem().string(); }

namespace {

// Walls on one line with the same looks: the line's direction (angle in [0, pi)) and offset,
// rounded to a nanometre and a nano-radian so that walls written as the same line meet.
using LineKey = std::tuple<int64_t, int64_t, double, double, Rgb>;

LineKey KeyOf(const Wall& w, Vec2& dir) {
  const Vec2 d = w.b - w.a;
  double angle = std::atan2(d.y, d.x);
  if (angle < 0) angle += kPi;
  if (angle >= kPi) angle -= kPi;
  dir = {std::cos(angle), std::sin(angle)};
  const double offset = dir.x * w.a.y - dir.y * w.a.x;  // signed distance of the line from 0
  return {std::llround(angle * 1e9), std::llround(offset * 1e9), w.thickness, w.height, w.colour};
}

size_t MergeOverlappingWalls(std::vector<Wall>& walls) {
  std::map<LineKey, std::vector<size_t>> lines;
  std::vector<Vec2> dirs(walls.size());
  for (size_t i = 0; i < walls.size(); ++i) {
    if (Norm(walls[i].b - walls[i].a) == 0) continue;  // a point: nothing to merge along
    lines[KeyOf(walls[i], dirs[i])].push_back(i);
  }
  std::vector<bool> removed(walls.size(), false);
  size_t merged = 0;
  for (auto& [key, members] : lines) {
    if (members.size() < 2) continue;
    const Vec2 u = dirs[members.front()];
    const Vec2 origin = walls[members.front()].a;
    struct Span {
      double from, to;
      size_t wall;
    };
    std::vector<Span> spans;
    for (size_t i : members) {
      const double s = Dot(walls[i].a - origin, u), t = Dot(walls[i].b - origin, u);
      spans.push_back({std::min(s, t), std::max(s, t), i});
    }
    std::sort(spans.begin(), spans.end(), [](const Span& a, const Span& b) {
      return std::tie(a.from, a.to, a.wall) < std::tie(b.from, b.to, b.wall);
    });
    for (size_t k = 0; k < spans.size();) {
      // A run of spans that overlap by more than a nanometre (touching ones stay apart).
      size_t end = k + 1;
      double to = spans[k].to;
      size_t first = spans[k].wall;
      while (end < spans.size() && spans[end].from < to - 1e-9) {
        to = std::max(to, spans[end].to);
        first = std::min(first, spans[end].wall);
        ++end;
      }
      if (end - k > 1) {
        const double from = spans[k].from;
        Wall& keep = walls[first];
        keep.a = origin + from * u;
        keep.b = origin + to * u;
        for (size_t j = k; j < end; ++j) {
          if (spans[j].wall != first) removed[spans[j].wall] = true;
        }
        merged += end - k - 1;
      }
      k = end;
    }
  }
  if (merged == 0) return 0;
  std::vector<Wall> kept;
  kept.reserve(walls.size() - merged);
  for (size_t i = 0; i < walls.size(); ++i) {
    if (!removed[i]) kept.push_back(walls[i]);
  }
  walls = std::move(kept);
  return merged;
}

// Whether two objects overlap by more than their contact could push apart: their centres nearer
// than their radii (a box's is its half side, the circle inside it).
bool Overlap(const WorldObject& a, const WorldObject& b) {
  return Norm(a.pose.Position() - b.pose.Position()) < a.radius + b.radius - 1e-9;
}

// How far an object's circle (a box's is its half side) reaches into a wall's footprint (the
// rectangle the physics and the sensors use), m: <= 0 not at all. `centre_inside`: its centre
// is within the footprint.
double WallOverlap(const WorldObject& o, const Wall& w, bool& centre_inside) {
  const Rect r = WallRect(w);
  const Vec2 d = o.pose.Position() - r.centre;
  const double along = std::abs(Dot(d, r.axis)) - r.half_length;
  const double across = std::abs(r.axis.x * d.y - r.axis.y * d.x) - r.half_width;
  centre_inside = along <= 0 && across <= 0;
  return o.radius - (centre_inside ? std::max(along, across) : std::hypot(std::max(along, 0.0), std::max(across, 0.0)));
}

std::string Mm(Vec2 p) {
  return std::to_string(std::lround(p.x * 1000)) + " " + std::to_string(std::lround(p.y * 1000)) + " mm";
}

}  // namespace

void FinishScene(WorldModel& world, const std::string& file) {
  if (const size_t merged = MergeOverlappingWalls(world.walls)) {
    Warn(world, file, 0, 0,
         std::to_string(merged) + " walls overlapped others on the same line and were merged into them");
  }
  std::vector<WorldObject> kept;
  size_t left_out = 0;
  std::string first;
  for (const WorldObject& o : world.objects) {
    // Its centre in a wall: nothing can free it. Reaching into one: the physics pushes it out.
    double deepest = 0;
    bool centre_inside = false;
    const Wall* wall = nullptr;
    for (const Wall& w : world.walls) {
      bool inside = false;
      if (const double d = WallOverlap(o, w, inside); d > deepest)
        std::tie(deepest, centre_inside, wall) = std::tuple(d, inside, &w);
    }
    const std::string what = "the " + std::string(ObjectKindName(o.kind)) + " at " + Mm(o.pose.Position());
    if (wall && centre_inside) {
      Warn(world, file, 0, 0,
           what + " stands in the wall from " + Mm(wall->a) + " to " + Mm(wall->b) + " and is left out");
      if (o.kind == ObjectKind::kCan) std::erase(world.goals, o.pose.Position());
      continue;
    }
    if (wall && deepest > 0.002 && o.kind != ObjectKind::kPost) {
      Warn(world, file, 0, 0,
           what + " reaches " + std::to_string(std::lround(deepest * 1000)) +
               " mm into a wall; the physics pushes it out at the start");
    }
    const auto other = std::find_if(kept.begin(), kept.end(), [&](const WorldObject& k) { return Overlap(o, k); });
    if (other == kept.end()) {
      kept.push_back(o);
      continue;
    }
    if (left_out++ == 0)
      first = "the object at " + Mm(o.pose.Position()) + " overlaps the one at " + Mm(other->pose.Position());
    if (o.kind == ObjectKind::kCan) {
      const auto goal = std::find(world.goals.begin(), world.goals.end(), o.pose.Position());
      if (goal != world.goals.end()) world.goals.erase(goal);
    }
  }
  if (left_out > 0) {
    Warn(world, file, 0, 0,
         first + (left_out == 1
                      ? " and is left out"
                      : "; it and " + std::to_string(left_out - 1) + " more objects that overlap others are left out"));
  }
  world.objects = std::move(kept);
  const auto marks_target = [&](const WorldObject& o) {
    return o.kind == ObjectKind::kPost && o.pose.Position() == world.target->centre;
  };
  if (world.target && std::none_of(world.objects.begin(), world.objects.end(), marks_target)) world.target.reset();
  const auto one = std::find_if(world.objects.begin(), world.objects.end(), IsPushBox);
  if (const auto two = one == world.objects.end() ? one : std::find_if(one + 1, world.objects.end(), IsPushBox);
      two != world.objects.end()) {
    throw InputError({file, 0, 0}, "two boxes of the push box's colour, at " + Mm(one->pose.Position()) + " and " +
                                       Mm(two->pose.Position()) + ": which one is to be pushed?");
  }
  if (world.walls.size() > kMaxWalls) {
    throw InputError({file, 0, 0}, "the scene has " + std::to_string(world.walls.size()) + " walls; at most " +
                                       std::to_string(kMaxWalls) + " are supported");
  }
  if (world.objects.size() > kMaxObjects) {
    throw InputError({file, 0, 0}, "the scene has " + std::to_string(world.objects.size()) + " objects; at most " +
                                       std::to_string(kMaxObjects) + " are supported");
  }
}

int PushBoxIndex(const WorldModel& world) {
  const auto it = std::find_if(world.objects.begin(), world.objects.end(), IsPushBox);
  return it == world.objects.end() ? -1 : static_cast<int>(it - world.objects.begin());
}

}  // namespace mbl
