#include "nav/explore_map.h"

#include <algorithm>
#include <cmath>

namespace mbl {
namespace {

constexpr int kN = ExploreMap::kSize;
constexpr int32_t kFreshMm = 60;       // a bin counts as just sensed within this much motion
constexpr double kStep = 0.04;         // m between samples along a ray (under a cell)
constexpr double kBlockRadius = 0.115; // m around a wall cell's centre: the robot's centre cannot
                                       // go (its radius, 0.093, plus half a cell)
constexpr double kBodyRadius = 0.08;   // m around the robot's centre: no wall there
constexpr int kWallEvidence = 3;       // a boundary point in the cell
constexpr int kFloorEvidence = 1;      // floor seen through the cell
constexpr int kMaxEvidence = 12;
constexpr double kVisitRadius = 0.12;  // m around the robot: visited
constexpr double kGiveUpRadius = 0.2;  // m around a frontier given up: no frontiers

double SquaredDistance(Vec2 a, Vec2 b) { return (a.x - b.x) * (a.x - b.x) + (a.y - b.y) * (a.y - b.y); }

}  // namespace

// Calls f(index, squared distance) for every cell whose centre is within `radius` of `p`.
template <typename F>
void ExploreMap::ForCellsWithin(Vec2 p, double radius, F&& f) {
  const int r = static_cast<int>(std::ceil(radius / kCell));
  const int cx = CellOf(p.x), cy = CellOf(p.y);
  for (int y = std::max(cy - r, 0); y <= std::min(cy + r, kN - 1); ++y) {
    for (int x = std::max(cx - r, 0); x <= std::min(cx + r, kN - 1); ++x) {
      const int i = y * kN + x;
      const double d2 = SquaredDistance(Centre(i), p);
      if (d2 <= radius * radius) f(i, d2);
    }
  }
}

ExploreMap::ExploreMap()
    : cells_(static_cast<size_t>(kN) * kN, 0),
      evidence_(cells_.size(), 0),
      blocked_(cells_.size(), 0),
      parent_(cells_.size(), -1) {}

std::optional<int> ExploreMap::Index(Vec2 p) {
  const int x = CellOf(p.x), y = CellOf(p.y);
  if (x < 0 || y < 0 || x >= kN || y >= kN) return std::nullopt;
  return y * kN + x;
}

Vec2 ExploreMap::Centre(int index) {
  return {((index % kN) - kN / 2 + 0.5) * kCell, ((index / kN) - kN / 2 + 0.5) * kCell};
}

bool ExploreMap::Has(Vec2 p, uint8_t flag) const {
  const auto i = Index(p);
  return i && (cells_[static_cast<size_t>(*i)] & flag) != 0;
}

void ExploreMap::Set(int index, uint8_t flag) {
  uint8_t& c = cells_[static_cast<size_t>(index)];
  if ((c & flag) != flag) {
    c |= flag;
    changed_ = true;
  }
}

void ExploreMap::Clear(int index, uint8_t flag) {
  uint8_t& c = cells_[static_cast<size_t>(index)];
  if ((c & flag) != 0) {
    c &= static_cast<uint8_t>(~flag);
    changed_ = true;
  }
}

bool ExploreMap::IsFrontier(int index) const {
  const uint8_t c = cells_[static_cast<size_t>(index)];
  if ((c & kSeen) == 0 || (c & (kVisited | kWall | kGivenUp)) != 0) return false;
  const int x = index % kN, y = index / kN;
  if (x == 0 || y == 0 || x == kN - 1 || y == kN - 1) return false;
  for (int n : {index - 1, index + 1, index - kN, index + kN}) {
    if ((cells_[static_cast<size_t>(n)] & (kSeen | kWall)) == 0) return true;
  }
  return false;
}

bool ExploreMap::Frontier(Vec2 p) const {
  const auto i = Index(p);
  return i && IsFrontier(*i);
}

void ExploreMap::Update(const Pose2& odometry, double camera_pan, const SpatialMap& map) {
  // The world holds still: from the same pose with the camera the same way, nothing new shows
  // (the robot spends much of its time standing, waiting for a frame or turning the camera).
  if (last_view_ && std::abs(odometry.x - last_view_->x) < 1e-3 && std::abs(odometry.y - last_view_->y) < 1e-3 &&
      std::abs(WrapAngle(odometry.theta - last_view_->theta)) < DegToRad(0.5) && std::abs(camera_pan - last_pan_) < DegToRad(0.5)) {
    return;
  }
  last_view_ = odometry;
  last_pan_ = camera_pan;
  const auto& sources = map.Sources();
  const auto& ages = map.AgeMm();
  const auto& ranges = map.RangeMm();
  const auto& access = map.AccessibleMm();
  for (int bin = 0; bin < kBins; ++bin) {
    if (sources[bin] == Source::kNone || ages[bin] > kFreshMm) continue;
    const double angle = odometry.theta + BearingOf(bin);
    const double cs = std::cos(angle), sn = std::sin(angle);
    // Floor counts as seen up to an obstacle's base (short of its cell); a bin without one (the
    // camera found no edge, a PSD no echo) only vouches for as far as it is accessible:
    // low-contrast walls at a grazing angle give such bins through walls.
    const double seen = IsObstacle(sources[bin]) ? ranges[bin] / 1000.0 - kCell : std::max(access[bin], 0) / 1000.0;
    int last = -1;
    for (double d = 0; d <= seen; d += kStep) {
      const auto i = Index({odometry.x + d * cs, odometry.y + d * sn});
      if (!i) break;
      if (*i == last) continue;
      last = *i;
      AddEvidence(*i, -kFloorEvidence);
      Set(*i, kSeen);
    }
    if (!IsObstacle(sources[bin])) continue;
    if (const auto i = Index(odometry.ToWorld(map.Point(bin)))) AddEvidence(*i, kWallEvidence);
  }
}

// Walls are believed by evidence: a boundary point adds, floor seen through the cell takes away.
// A single phantom edge (the silhouette of a wall's end, a base misplaced by a pixel far away)
// is then outweighed by the floor seen through it, while a real wall is seen again every frame.
// Cells within kBlockRadius of a wall count it in blocked_: the robot's centre cannot go there.
void ExploreMap::AddEvidence(int index, int delta) {
  int8_t& e = evidence_[static_cast<size_t>(index)];
  e = static_cast<int8_t>(std::clamp(e + delta, -kMaxEvidence, kMaxEvidence));
  const bool wall = e > 0;
  if (wall == ((cells_[static_cast<size_t>(index)] & kWall) != 0)) return;
  if (wall) {
    Set(index, kWall);
  } else {
    Clear(index, kWall);
  }
  ForCellsWithin(Centre(index), kBlockRadius, [&](int i, double) {
    uint8_t& b = blocked_[static_cast<size_t>(i)];
    b = static_cast<uint8_t>(wall ? b + 1 : b - 1);
  });
}

bool ExploreMap::Traversable(int index) const {
  return (cells_[static_cast<size_t>(index)] & kSeen) != 0 && blocked_[static_cast<size_t>(index)] == 0;
}

void ExploreMap::Visit(Vec2 p) {
  const auto here = Index(p);
  if (!here || *here == visited_from_) return;
  visited_from_ = *here;
  // The robot's body is here: no wall within its radius (phantom walls die), floor under it.
  ForCellsWithin(p, kVisitRadius, [&](int i, double d2) {
    Set(i, kVisited | kSeen);
    if (d2 <= kBodyRadius * kBodyRadius) AddEvidence(i, -kMaxEvidence);
  });
}

bool ExploreMap::StraightTraversable(Vec2 a, Vec2 b) const {
  const double length = Norm(b - a);
  const int steps = static_cast<int>(std::ceil(length / (kCell / 2)));
  for (int k = 1; k <= steps; ++k) {
    const auto i = Index(a + (static_cast<double>(k) / steps) * (b - a));
    if (!i || !Traversable(*i)) return false;
  }
  return true;
}

void ExploreMap::GiveUp(Vec2 p) {
  ForCellsWithin(p, kGiveUpRadius, [&](int i, double) { Set(i, kGivenUp); });
}

// A frontier within reach of the sensors from traversable cell `index`: in the cell or up to
// kFrontierReach cells off along the 8 compass directions, nearest first (a frontier is often in
// a side opening or beside a wall, where the robot's centre cannot go).
int ExploreMap::FrontierNear(int index) const {
  const int x = index % kN, y = index / kN;
  if (x < kFrontierReach || y < kFrontierReach || x >= kN - kFrontierReach || y >= kN - kFrontierReach) return -1;
  if (IsFrontier(index)) return index;
  static constexpr int kDirections[8][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}, {1, 1}, {-1, 1}, {1, -1}, {-1, -1}};
  for (int k = 1; k <= kFrontierReach; ++k) {
    for (const auto& d : kDirections) {
      const int n = index + k * (d[1] * kN + d[0]);
      if (IsFrontier(n)) return n;
    }
  }
  return -1;
}

const std::vector<Vec2>& ExploreMap::Plan(Vec2 from) {
  const auto start = Index(from);
  if (!start) {
    path_.clear();
    return path_;
  }
  if (!changed_ && *start == planned_from_) return path_;
  changed_ = false;
  planned_from_ = *start;
  path_.clear();

  // Breadth-first through traversable cells to the nearest with a frontier near. parent_ is reset
  // through touched_, so a plan costs what it explores, not the whole grid.
  for (int32_t i : touched_) parent_[static_cast<size_t>(i)] = -1;
  touched_.clear();
  queue_.clear();
  parent_[static_cast<size_t>(*start)] = *start;
  touched_.push_back(*start);
  queue_.push_back(*start);
  int found = -1;
  for (size_t head = 0; head < queue_.size(); ++head) {
    const int i = queue_[head];
    if (const int f = FrontierNear(i); f >= 0) {
      found = i;
      frontier_ = Centre(f);
      break;
    }
    const int x = i % kN, y = i / kN;
    const int neighbours[4] = {x > 0 ? i - 1 : -1, x < kN - 1 ? i + 1 : -1, y > 0 ? i - kN : -1,
                               y < kN - 1 ? i + kN : -1};
    for (int n : neighbours) {
      if (n < 0 || parent_[static_cast<size_t>(n)] >= 0 || !Traversable(n)) continue;
      parent_[static_cast<size_t>(n)] = i;
      touched_.push_back(n);
      queue_.push_back(n);
    }
  }
  if (found < 0) return path_;
  for (int i = found; i != *start; i = parent_[static_cast<size_t>(i)]) path_.push_back(Centre(i));
  path_.push_back(from);
  std::reverse(path_.begin(), path_.end());
  return path_;
}

ExploreMap::Image ExploreMap::Picture(int scale) const {
  scale = std::clamp(scale, 1, 16);
  int x0 = kN, y0 = kN, x1 = -1, y1 = -1;
  for (int i = 0; i < kN * kN; ++i) {
    if (cells_[static_cast<size_t>(i)] == 0) continue;
    x0 = std::min(x0, i % kN), x1 = std::max(x1, i % kN);
    y0 = std::min(y0, i / kN), y1 = std::max(y1, i / kN);
  }
  Image image;
  if (x1 < 0) return image;
  x0 = std::max(x0 - 2, 0), y0 = std::max(y0 - 2, 0), x1 = std::min(x1 + 2, kN - 1), y1 = std::min(y1 + 2, kN - 1);
  image.width = (x1 - x0 + 1) * scale;
  image.height = (y1 - y0 + 1) * scale;
  image.rgb.resize(static_cast<size_t>(image.width) * image.height * 3);
  const auto paint = [&](int x, int y, uint8_t r, uint8_t g, uint8_t b) {
    for (int dy = 0; dy < scale; ++dy) {
      for (int dx = 0; dx < scale; ++dx) {
        const size_t row = static_cast<size_t>((y1 - y) * scale + dy), col = static_cast<size_t>((x - x0) * scale + dx);
        uint8_t* px = &image.rgb[(row * static_cast<size_t>(image.width) + col) * 3];
        px[0] = r, px[1] = g, px[2] = b;
      }
    }
  };
  for (int y = y0; y <= y1; ++y) {
    for (int x = x0; x <= x1; ++x) {
      const int i = y * kN + x;
      const uint8_t c = cells_[static_cast<size_t>(i)];
      if (IsFrontier(i)) {
        paint(x, y, 40, 200, 60);
      } else if (Traversable(i)) {
        if (c & kVisited) {
          paint(x, y, 170, 200, 235);
        } else {
          paint(x, y, 150, 150, 150);
        }
      } else if (c & kWall) {
        paint(x, y, 20, 20, 20);
      } else if (c & kSeen) {
        paint(x, y, 110, 110, 110);
      } else {
        paint(x, y, 70, 70, 70);
      }
    }
  }
  for (const Vec2& p : path_) {
    if (const auto i = Index(p); i && *i % kN >= x0 && *i % kN <= x1 && *i / kN >= y0 && *i / kN <= y1) {
      paint(*i % kN, *i / kN, 220, 40, 40);
    }
  }
  return image;
}

}  // namespace mbl
