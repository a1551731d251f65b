#include "nav/explore_map.h"

#include <algorithm>
#include <cmath>

namespace mbl {
namespace {

constexpr int kN = ExploreMap::kSize;
constexpr int32_t kFreshMm = 60;  // a bin counts as just sensed within this much motion
constexpr double kStep = 0.04;    // m between samples along a ray (under a cell)
// A wall cell's centre is up to half a cell from the wall's face, so distances to walls are known
// to +-0.025 m. A 0.36 m corridor leaves the robot (radius 0.093) a band of 0.17 m; blocking its
// radius plus half a cell left one cell of it, or none. So the grid blocks only what the robot
// surely cannot pass and makes the plan keep away from walls by cost: the radial map checks
// every move anyway.
constexpr double kBlockRadius = 0.07;  // m around a wall cell's centre: the robot's centre cannot go
constexpr double kNearRadius = 0.13;   // m around a wall cell's centre: a plan goes there at a cost
constexpr int kStepCost = 1;           // per cell of a plan
constexpr int kNearCost = 4;           // per cell near a wall
constexpr double kBodyRadius = 0.08;   // m around the robot's centre: no wall there
constexpr int kWallEvidence = 3;       // a boundary point in the cell
constexpr int kFloorEvidence = 1;      // floor seen through the cell
constexpr int kMaxEvidence = 12;
constexpr double kTargetReach = 0.15;  // m: a way to the target ends this near it
constexpr double kVisitRadius = 0.12;  // m around the robot: visited
constexpr double kGiveUpRadius = 0.2;  // m around a frontier given up: no frontiers
constexpr int kSweepReach = 4;         // cells: a sweep goes where no visited cell is this near (square)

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
      near_(cells_.size(), 0),
      give_ups_(cells_.size(), 0),
      trail_near_(cells_.size(), 0),
      block_frontiers_(static_cast<size_t>(kBlocks) * kBlocks, 0),
      block_unlooked_(block_frontiers_.size(), 0),
      cost_(cells_.size(), -1),
      parent_(cells_.size(), -1),
      failed_cells_(cells_.size(), 0) {}

std::optional<int> ExploreMap::Index(Vec2 p) {
  const int x = CellOf(p.x), y = CellOf(p.y);
  if (x < 0 || y < 0 || x >= kN || y >= kN) return std::nullopt;
  return y * kN + x;
}

Vec2 ExploreMap::Centre(int index) {
  return {((index % kN) - kN / 2 + 0.5) * kCell, ((index / kN) - kN / 2 + 0.5) * kCell};
}

bool ExploreMap::Has(Vec2 p, uint16_t flag) const {
  const auto i = Index(p);
  return i && (cells_[static_cast<size_t>(*i)] & flag) != 0;
}

std::vector<Vec2> ExploreMap::CellsWith(uint16_t flag) const {
  std::vector<Vec2> out;
  for (int i = 0; i < kN * kN; ++i)
    if ((cells_[static_cast<size_t>(i)] & flag) != 0) out.push_back(Centre(i));
  return out;
}

void ExploreMap::Set(int index, uint16_t flag) {
  uint16_t& c = cells_[static_cast<size_t>(index)];
  if ((c & flag) != flag) {
    const bool was_trail = (c & (kVisited | kChecked)) != 0;
    if ((flag & ~c & kSeen) != 0) Loosen(index, kAllAims);  // (more floor to go or see across)
    c |= flag;
    changed_ = true;
    Refresh(index);
    if (!was_trail && (c & (kVisited | kChecked)) != 0) {
      // (Neither flag is ever cleared, so the counts only grow: at most (2 kSweepReach + 1)^2.)
      const int x = index % kN, y = index / kN;
      for (int ny = std::max(y - kSweepReach, 0); ny <= std::min(y + kSweepReach, kN - 1); ++ny) {
        for (int nx = std::max(x - kSweepReach, 0); nx <= std::min(x + kSweepReach, kN - 1); ++nx) {
          ++trail_near_[static_cast<size_t>(ny * kN + nx)];
        }
      }
    }
  }
}

void ExploreMap::Clear(int index, uint16_t flag) {
  uint16_t& c = cells_[static_cast<size_t>(index)];
  if ((c & flag) != 0) {
    if ((c & flag & (kWall | kAvoid)) != 0) Loosen(index, kAllAims);  // (a wall or an avoided way gone)
    c &= static_cast<uint16_t>(~flag);
    changed_ = true;
    Refresh(index);
  }
}

void ExploreMap::Refresh(int index) {
  const int x = index % kN, y = index / kN;
  const int cells[5] = {index, x > 0 ? index - 1 : -1, x < kN - 1 ? index + 1 : -1, y > 0 ? index - kN : -1,
                        y < kN - 1 ? index + kN : -1};
  const auto derive = [&](int i, uint16_t flag, bool now, std::vector<int32_t>& blocks, int32_t& total, Aim aim) {
    uint16_t& c = cells_[static_cast<size_t>(i)];
    if (now == ((c & flag) != 0)) return;
    c = static_cast<uint16_t>(now ? c | flag : c & ~flag);
    blocks[static_cast<size_t>(BlockOf(i))] += now ? 1 : -1;
    total += now ? 1 : -1;
    if (now) Loosen(i, 1u << static_cast<unsigned>(aim));
  };
  for (int i : cells) {
    if (i < 0) continue;
    derive(i, kFrontier, ComputeFrontier(i), block_frontiers_, frontiers_, Aim::kFrontier);
    derive(i, kUnlooked, ComputeUnlooked(i), block_unlooked_, unlooked_, Aim::kLook);
  }
}

// Floor a PSD saw but the camera never did (beside the robot, where the camera did not look): a
// can there is an echo like any other. Not where the robot's body went, nor where it could not
// stand near (as for frontiers).
bool ExploreMap::ComputeUnlooked(int index) const {
  const uint16_t c = cells_[static_cast<size_t>(index)];
  return (c & (kSeen | kWall | kVisited | kChecked | kCameraSeen)) == kSeen &&
         blocked_[static_cast<size_t>(index)] == 0;
}

bool ExploreMap::ComputeFrontier(int index) const {
  const uint16_t c = cells_[static_cast<size_t>(index)];
  if ((c & kSeen) == 0 || (c & (kVisited | kWall | kGivenUp)) != 0) return false;
  // Beside a wall cell, unknown cells are mostly behind the wall (a gap in a thin wall's line of
  // cells): the robot could look there and see nothing new. A real opening is wider.
  if (blocked_[static_cast<size_t>(index)] > 0) return false;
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
      std::abs(WrapAngle(odometry.theta - last_view_->theta)) < DegToRad(0.5) &&
      std::abs(camera_pan - last_pan_) < DegToRad(0.5)) {
    return;
  }
  last_view_ = odometry;
  last_pan_ = camera_pan;
  const auto& sources = map.Sources();
  const auto& ages = map.AgeMm();
  const auto& ranges = map.RangeMm();
  const auto& access = map.AccessibleMm();
  // Each bin's direction is the heading turned by the bin's (no sine and cosine per bin and
  // frame), and so is each obstacle point.
  const double ct = std::cos(odometry.theta), st = std::sin(odometry.theta);
  for (int bin = 0; bin < kBins; ++bin) {
    if (sources[bin] == Source::kNone || ages[bin] > kFreshMm) continue;
    const Vec2 b = BinDirection(bin);
    const double cs = ct * b.x - st * b.y, sn = st * b.x + ct * b.y;
    // Floor counts as seen up to an obstacle's base (short of its cell); a bin without one (the
    // camera found no edge, a PSD no echo) only vouches for as far as it is accessible:
    // low-contrast walls at a grazing angle give such bins through walls.
    const double seen = IsObstacle(sources[bin]) ? ranges[bin] / 1000.0 - kCell : std::max(access[bin], 0) / 1000.0;
    const bool camera = sources[bin] == Source::kCamera || sources[bin] == Source::kCameraFree;
    const uint16_t flags = camera ? kSeen | kCameraSeen : kSeen;
    int last = -1;
    for (double d = 0; d <= seen; d += kStep) {
      const auto i = Index({odometry.x + d * cs, odometry.y + d * sn});
      if (!i) break;
      if (*i == last) continue;
      last = *i;
      AddEvidence(*i, -kFloorEvidence);
      Set(*i, flags);
    }
    if (!IsObstacle(sources[bin])) continue;
    const Vec2 q = map.Point(bin);  // (odometry.ToWorld, with the sine and cosine from above)
    if (const auto i = Index({odometry.x + ct * q.x - st * q.y, odometry.y + st * q.x + ct * q.y})) {
      AddEvidence(*i, kWallEvidence);
      if (camera) Set(*i, kCameraSeen);
    }
  }
}

// Walls are believed by evidence: a boundary point adds, floor seen through the cell takes away.
// A single phantom edge (the silhouette of a wall's end, a base misplaced by a pixel far away)
// is then outweighed by the floor seen through it, while a real wall is seen again every frame.
// Cells within kBlockRadius of a wall count it in blocked_ (the robot's centre cannot go there),
// cells within kNearRadius in near_ (a plan avoids them).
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
  ForCellsWithin(Centre(index), kNearRadius, [&](int i, double d2) {
    const auto count = [wall](uint8_t& n) { n = static_cast<uint8_t>(wall ? n + 1 : n - 1); };
    count(near_[static_cast<size_t>(i)]);
    if (d2 > kBlockRadius * kBlockRadius) return;
    uint8_t& blocked = blocked_[static_cast<size_t>(i)];
    const bool was = blocked > 0;
    count(blocked);
    if (was != (blocked > 0)) {
      if (was) Loosen(i, kAllAims);  // (no longer blocked)
      Refresh(i);                    // (a frontier must not be blocked)
    }
  });
}

bool ExploreMap::Traversable(int index) const {
  return (cells_[static_cast<size_t>(index)] & (kSeen | kAvoid)) == kSeen && blocked_[static_cast<size_t>(index)] == 0;
}

void ExploreMap::Visit(Vec2 p) {
  const auto here = Index(p);
  if (!here || *here == visited_from_) return;
  visited_from_ = *here;
  // The robot's body is here: no wall within its radius (phantom walls die), floor under it.
  ForCellsWithin(p, kVisitRadius, [&](int i, double d2) {
    Set(i, kVisited | kSeen);
    if (d2 > kBodyRadius * kBodyRadius) return;
    AddEvidence(i, -kMaxEvidence);
    Clear(i, kAvoid);
  });
}

// Calls f(index) for the cells under samples every half cell along the segment from `a`
// (excluded) to `b`, std::nullopt for samples off the grid; stops when f returns false.
template <typename F>
void ExploreMap::ForCellsAlong(Vec2 a, Vec2 b, F&& f) {
  const int steps = static_cast<int>(std::ceil(Norm(b - a) / (kCell / 2)));
  for (int k = 1; k <= steps; ++k) {
    if (!f(Index(a + (static_cast<double>(k) / steps) * (b - a)))) return;
  }
}

void ExploreMap::Avoid(Vec2 a, Vec2 b) {
  ForCellsAlong(a, b, [&](std::optional<int> i) {
    if (!i || (cells_[static_cast<size_t>(*i)] & kAvoid) != 0 || Norm(Centre(*i) - a) <= kBodyRadius) return true;
    Set(*i, kAvoid);
    avoided_.push_back(*i);
    return true;
  });
}

void ExploreMap::ClearAvoided() {
  for (int32_t i : avoided_) Clear(i, kAvoid);
  avoided_.clear();
}

bool ExploreMap::StraightTraversable(Vec2 a, Vec2 b) const {
  bool clear = true;
  ForCellsAlong(a, b, [&](std::optional<int> i) { return clear = i && Traversable(*i); });
  return clear;
}

void ExploreMap::GiveUp(Vec2 p) {
  if (aim_ != Aim::kFrontier) {  // the robot got as near as it can: the place counts as swept
    ForCellsWithin(p, kGiveUpRadius, [&](int i, double) { Set(i, kChecked); });
    return;
  }
  ForCellsWithin(p, kGiveUpRadius, [&](int i, double) {
    uint8_t& times = give_ups_[static_cast<size_t>(i)];
    times = static_cast<uint8_t>(std::min(times + 1, 255));
    if ((cells_[static_cast<size_t>(i)] & kGivenUp) == 0) given_up_.push_back(i);
    Set(i, kGivenUp);
  });
}

// A target (frontier, or floor to look at) within reach of the sensors from traversable cell
// `index`: in the cell or up to kFrontierReach cells off along the 8 compass directions, nearest
// first (a frontier is often in a side opening or beside a wall, where the robot's centre cannot
// go), in sight: the cells between (and, for a diagonal line, the two cells it passes between)
// are seen floor with no wall within kBlockRadius. (Round a wall's end, a frontier is near but
// out of sight; from there the robot would face it, see nothing new, and give it up. Lines
// slipped past walls' corners so, diagonally or grazing a wall's end: the robot stands a few
// centimetres off its cell's centre, and frontiers seen so were given up and tried again.)
int ExploreMap::TargetNear(int index, uint16_t target, const std::vector<int32_t>& blocks) const {
  const int x = index % kN, y = index / kN;
  if (x < kFrontierReach || y < kFrontierReach || x >= kN - kFrontierReach || y >= kN - kFrontierReach) return -1;
  // Most cells a plan settles have no target anywhere near: the (at most four) blocks under
  // the reach's square say so at once.
  int32_t targets = 0;
  for (int by = (y - kFrontierReach) / kBlock; by <= (y + kFrontierReach) / kBlock; ++by) {
    for (int bx = (x - kFrontierReach) / kBlock; bx <= (x + kFrontierReach) / kBlock; ++bx) {
      targets += blocks[static_cast<size_t>(by * kBlocks + bx)];
    }
  }
  if (targets == 0) return -1;
  const auto is_target = [&](int i) { return (cells_[static_cast<size_t>(i)] & target) != 0; };
  if (is_target(index)) return index;
  static constexpr int kDirections[8][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}, {1, 1}, {-1, 1}, {1, -1}, {-1, -1}};
  unsigned open = 0xff;  // directions not yet blocked
  for (int k = 1; k <= kFrontierReach && open != 0; ++k) {
    for (unsigned d = 0; d < 8; ++d) {
      if ((open & (1u << d)) == 0) continue;
      const int dx = kDirections[d][0], dy = kDirections[d][1];
      const int n = index + k * (dy * kN + dx);
      if (dx != 0 && dy != 0) {
        // A diagonal step passes between two cells: both must be clear, or the sight line
        // squeezes past a wall's corner (the frontier beyond is round the corner, out of sight).
        const int from = n - (dy * kN + dx);
        if (!SightClear(from + dx) || !SightClear(from + dy * kN)) {
          open &= ~(1u << d);
          continue;
        }
      }
      if (is_target(n)) return n;
      if (!SightClear(n)) open &= ~(1u << d);
    }
  }
  return -1;
}

bool ExploreMap::SightClear(int index) const {
  const auto i = static_cast<size_t>(index);
  return (cells_[i] & (kSeen | kWall)) == kSeen && blocked_[i] == 0;
}

bool ExploreMap::FarFromTrail(int index) const {
  // (Traversable: the search starts from the robot's cell regardless.)
  return trail_near_[static_cast<size_t>(index)] == 0 && Traversable(index);
}

const std::vector<Vec2>& ExploreMap::Plan(Vec2 from) {
  const auto start = Index(from);
  if (!start) {
    path_.clear();
    return path_;
  }
  if (!changed_ && *start == planned_from_) return path_;
  planned_from_ = *start;
  path_.clear();
  int found = -1;
  if (target_) {
    aim_ = Aim::kTarget;
    found = Search(*start);
  }
  if (found < 0) aim_ = Aim::kFrontier;
  // (With no frontier cell anywhere, a search for one would settle every reachable cell in
  // vain: once the maze is explored, that was most of a run's time.)
  if (found < 0) found = frontiers_ > 0 ? Search(*start) : -1;
  // (Ways are tried again only for a frontier: with none left, clearing them each plan undid
  // every Avoid at once, and a sweep stood re-avoiding the same way every tick.)
  while (found < 0 && (!given_up_.empty() || (!avoided_.empty() && frontiers_ > 0))) {
    // Every frontier left was given up, or every way avoided: try again those given up least
    // often (from elsewhere, or with more seen, one may do now) and every way (what blocked it
    // may have been noise) rather than leave the robot to the reactive rules for the rest of
    // the run, or send it back to the same hopeless corner each time.
    if (!given_up_.empty()) {
      const auto times = [&](int32_t i) { return give_ups_[static_cast<size_t>(i)]; };
      const uint8_t fewest = times(*std::min_element(given_up_.begin(), given_up_.end(),
                                                     [&](int32_t a, int32_t b) { return times(a) < times(b); }));
      std::erase_if(given_up_, [&](int32_t i) {
        if (times(i) != fewest) return false;
        Clear(i, kGivenUp);
        return true;
      });
    }
    if (frontiers_ > 0) ClearAvoided();
    found = frontiers_ > 0 ? Search(*start) : -1;
  }
  // Every frontier is explored, yet the goal was not found: it may stand where only a PSD saw
  // (an echo off a can looks like one off a wall), so look there first; else where the robot
  // never went (walls hide a can from afar; floor seen through a faint wall may not be floor).
  // Sweep: go to the nearest seen place far from the robot's trail rather than wander.
  if (found < 0 && unlooked_ > 0) {
    aim_ = Aim::kLook;
    found = Search(*start);
  }
  if (found < 0) {
    aim_ = Aim::kSweep;
    found = Search(*start);
    if (found < 0 && !avoided_.empty()) {
      ClearAvoided();
      found = Search(*start);
    }
  }
  changed_ = false;
  if (found < 0) return path_;
  for (int i = found; i != *start; i = parent_[static_cast<size_t>(i)]) path_.push_back(Centre(i));
  path_.push_back(from);
  std::reverse(path_.begin(), path_.end());
  return path_;
}

void ExploreMap::SetTarget(std::optional<Vec2> target) {
  target_ = target;
  failed_[static_cast<size_t>(Aim::kTarget)].valid = false;
  changed_ = true;
}

int ExploreMap::AimAt(int index) const {
  if (aim_ == Aim::kTarget) return Norm(Centre(index) - *target_) <= kTargetReach ? index : -1;
  return aim_ == Aim::kSweep  ? (FarFromTrail(index) ? index : -1)
         : aim_ == Aim::kLook ? TargetNear(index, kUnlooked, block_unlooked_)
                              : TargetNear(index, kFrontier, block_frontiers_);
}

int ExploreMap::Search(int start) {
  const auto aim = static_cast<size_t>(aim_);
  const auto bit = static_cast<uint8_t>(1u << aim);
  FailedSearch& failed = failed_[aim];
  if (failed.valid && (failed_cells_[static_cast<size_t>(start)] & bit) != 0 && StillFails(failed, bit)) {
    failed.loosened.clear();
    return -1;  // (start is one of the cells that search settled: it reaches no more than they did)
  }
  const int found = SearchFrom(start);
  if (found >= 0) return found;
  for (int32_t i : failed.cells) failed_cells_[static_cast<size_t>(i)] &= static_cast<uint8_t>(~bit);
  failed.cells = touched_;  // (a failed search settles every cell it reaches)
  failed.x0 = failed.y0 = kN;
  failed.x1 = failed.y1 = -1;
  for (int32_t i : failed.cells) {
    failed_cells_[static_cast<size_t>(i)] |= bit;
    failed.x0 = std::min(failed.x0, i % kN), failed.x1 = std::max(failed.x1, i % kN);
    failed.y0 = std::min(failed.y0, i / kN), failed.y1 = std::max(failed.y1, i / kN);
  }
  failed.loosened.clear();
  failed.valid = true;
  return -1;
}

bool ExploreMap::StillFails(const FailedSearch& failed, uint8_t bit) const {
  const auto settled = [&](int i) { return (failed_cells_[static_cast<size_t>(i)] & bit) != 0; };
  for (const int32_t c : failed.loosened) {
    const int x = c % kN, y = c / kN;
    // A cell the search can now step onto from one it settled: new ground to search.
    if (!settled(c) && Traversable(c)) {
      if ((x > 0 && settled(c - 1)) || (x < kN - 1 && settled(c + 1)) || (y > 0 && settled(c - kN)) ||
          (y < kN - 1 && settled(c + kN))) {
        return false;
      }
    }
    // A settled cell within sight reach of the change that now sees a target.
    for (int ny = std::max(y - kFrontierReach, 0); ny <= std::min(y + kFrontierReach, kN - 1); ++ny) {
      for (int nx = std::max(x - kFrontierReach, 0); nx <= std::min(x + kFrontierReach, kN - 1); ++nx) {
        if (settled(ny * kN + nx) && AimAt(ny * kN + nx) >= 0) return false;
      }
    }
  }
  return true;
}

void ExploreMap::Loosen(int index, unsigned aims) {
  // Only within sight reach of the settled cells (or next to one) can a change matter; there it
  // is checked when a search from them is asked for again (StillFails), or, past kMaxLoosened
  // changes, the search is simply done again. (kFrontierReach >= 1 covers "next to".)
  const int x = index % kN, y = index / kN;
  for (size_t a = 0; a < failed_.size(); ++a) {
    FailedSearch& f = failed_[a];
    if (!f.valid || (aims & (1u << a)) == 0) continue;
    if (x >= f.x0 - kFrontierReach && x <= f.x1 + kFrontierReach && y >= f.y0 - kFrontierReach &&
        y <= f.y1 + kFrontierReach) {
      if (f.loosened.size() < kMaxLoosened) {
        f.loosened.push_back(index);
      } else {
        f.valid = false;
      }
    }
  }
}

int ExploreMap::SearchFrom(int start) {
  // Dijkstra through traversable cells to the cheapest with a frontier near. Steps cost
  // kStepCost, plus kNearCost beside a wall, so a ring of buckets indexed by cost modulo the
  // dearest step is the priority queue (Dial's algorithm). cost_ and parent_ are reset through
  // touched_, so a plan costs what it explores, not the whole grid.
  static_assert(kStepCost + kNearCost < std::tuple_size_v<decltype(buckets_)>, "a step must not wrap the ring");
  for (int32_t i : touched_) cost_[static_cast<size_t>(i)] = -1;
  touched_.clear();
  for (auto& bucket : buckets_) bucket.clear();
  const auto reach = [&](int i, int via, int32_t cost) {
    cost_[static_cast<size_t>(i)] = cost;
    parent_[static_cast<size_t>(i)] = via;
    touched_.push_back(i);
    buckets_[static_cast<size_t>(cost) % buckets_.size()].push_back(i);
  };
  reach(start, start, 0);
  size_t pending = 1;
  int found = -1;
  for (int32_t cost = 0; pending > 0 && found < 0; ++cost) {
    std::vector<int32_t>& bucket = buckets_[static_cast<size_t>(cost) % buckets_.size()];
    pending -= bucket.size();
    for (size_t k = 0; k < bucket.size() && found < 0; ++k) {  // steps cost >= 1: no pushes here
      const int i = bucket[k];
      if (cost_[static_cast<size_t>(i)] != cost) continue;  // reached cheaper since
      if (const int f = AimAt(i); f >= 0) {
        found = i;
        frontier_ = Centre(f);
        break;
      }
      const int x = i % kN, y = i / kN;
      const int neighbours[4] = {x > 0 ? i - 1 : -1, x < kN - 1 ? i + 1 : -1, y > 0 ? i - kN : -1,
                                 y < kN - 1 ? i + kN : -1};
      for (int n : neighbours) {
        if (n < 0 || !Traversable(n)) continue;
        const int32_t c = cost + kStepCost + (near_[static_cast<size_t>(n)] > 0 ? kNearCost : 0);
        const int32_t old = cost_[static_cast<size_t>(n)];
        if (old >= 0 && old <= c) continue;
        reach(n, i, c);
        ++pending;
      }
    }
    bucket.clear();
  }
  return found;
}

OccupancyGrid ExploreMap::Export() const {
  int x0 = kN, y0 = kN, x1 = -1, y1 = -1;
  for (int i = 0; i < kN * kN; ++i) {
    if ((cells_[static_cast<size_t>(i)] & (kSeen | kWall)) == 0) continue;
    x0 = std::min(x0, i % kN), x1 = std::max(x1, i % kN), y0 = std::min(y0, i / kN), y1 = std::max(y1, i / kN);
  }
  OccupancyGrid grid;
  grid.resolution = kCell;
  if (x1 < 0) return grid;
  grid.width = x1 - x0 + 1;
  grid.height = y1 - y0 + 1;
  grid.origin = Centre(y0 * kN + x0) - Vec2{kCell / 2, kCell / 2};
  grid.cells.assign(static_cast<size_t>(grid.width) * grid.height, OccupancyGrid::kUnknown);
  for (int y = y0; y <= y1; ++y) {
    for (int x = x0; x <= x1; ++x) {
      const uint16_t c = cells_[static_cast<size_t>(y * kN + x)];
      grid.cells[static_cast<size_t>((y - y0) * grid.width + (x - x0))] = (c & kWall)   ? OccupancyGrid::kOccupied
                                                                          : (c & kSeen) ? OccupancyGrid::kFree
                                                                                        : OccupancyGrid::kUnknown;
    }
  }
  return grid;
}

void ExploreMap::Import(const OccupancyGrid& grid) {
  if (grid.empty()) return;
  const auto cell = [](double v) { return std::clamp(CellOf(v), 0, kN - 1); };
  const Vec2 far = grid.origin + Vec2{grid.width * grid.resolution, grid.height * grid.resolution};
  for (int y = cell(grid.origin.y); y <= cell(far.y); ++y) {
    for (int x = cell(grid.origin.x); x <= cell(far.x); ++x) {
      const int i = y * kN + x;
      const int8_t v = grid.At(Centre(i));
      if (v == OccupancyGrid::kFree) {
        AddEvidence(i, -kMaxEvidence);
        Set(i, kSeen | kCameraSeen);
      } else if (v == OccupancyGrid::kOccupied) {
        AddEvidence(i, kMaxEvidence);
        Set(i, kCameraSeen);
      }
    }
  }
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
  image.rgba.resize(static_cast<size_t>(image.width) * image.height * 4);
  image.origin = Centre(y0 * kN + x0) - Vec2{kCell / 2, kCell / 2};
  image.size_x = (x1 - x0 + 1) * kCell;
  image.size_y = (y1 - y0 + 1) * kCell;
  const auto paint = [&](int x, int y, uint8_t r, uint8_t g, uint8_t b, uint8_t a = 255) {
    for (int dy = 0; dy < scale; ++dy) {
      for (int dx = 0; dx < scale; ++dx) {
        const size_t row = static_cast<size_t>((y1 - y) * scale + dy), col = static_cast<size_t>((x - x0) * scale + dx);
        uint8_t* px = &image.rgba[(row * static_cast<size_t>(image.width) + col) * 4];
        px[0] = r, px[1] = g, px[2] = b, px[3] = a;
      }
    }
  };
  for (int y = y0; y <= y1; ++y) {
    for (int x = x0; x <= x1; ++x) {
      const int i = y * kN + x;
      const uint16_t c = cells_[static_cast<size_t>(i)];
      if (IsFrontier(i)) {
        paint(x, y, 40, 200, 60);
      } else if (Traversable(i)) {
        if (c & kVisited) {
          paint(x, y, 170, 200, 235);
        } else if (c & kUnlooked) {
          paint(x, y, 190, 170, 110);
        } else {
          paint(x, y, 150, 150, 150);
        }
      } else if (c & kWall) {
        paint(x, y, 20, 20, 20);
      } else if (c & kSeen) {
        paint(x, y, 110, 110, 110);
      } else {
        paint(x, y, 70, 70, 70, 0);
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
