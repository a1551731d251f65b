#pragma once
// ExploreMap: the explorer's long memory of the maze, for the MX action ("go to the nearest
// unexplored place"). The radial spatial map forgets what is behind the robot after a metre or
// two; in a 16 x 16 maze the reactive rules then re-drive corridors they have already seen. This
// grid over the odometry frame keeps, for the whole run:
//   seen      floor a sensor saw: along each bin up to its obstacle's base, or, for a bin without
//             one (no edge, no echo), as far as it is accessible; and whether the camera saw it
//             (a can is only recognised by its colour: to a PSD it is an echo like a wall's),
//   wall      the obstacle bases seen in the cell outweigh the floor seen through it,
//   visited   the robot's centre passed within 0.12 m.
// A cell is traversable when it is seen floor with no wall cell within 0.07 m (what the robot
// surely cannot pass; cells within 0.13 m of a wall cost a plan more, so ways keep to the
// middle). A frontier is a seen, unvisited cell beside a cell that is neither seen nor a wall,
// and not within 0.07 m of a wall: the edge of the known floor (beside a wall, the unknown is
// mostly behind it). Plan finds the cheapest way through traversable cells to where a frontier
// is within the sensors' reach and in sight; with no frontier left, it looks: to where floor only
// a PSD saw is in sight; with none of that left either (the goal hides where the robot never
// went), it sweeps: to the nearest traversable cell 0.2 m clear of the visited ones.
// `mbl run --explore-map FILE.png` draws the map.
// Like everything the robot knows, it is in the believed frame: the odometry, which drifts,
// corrected by the Localizer (nav/localizer.h) against what the robot has seen.
#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "perception/spatial_map.h"
#include "robot/geometry.h"
#include "run/world_memory.h"

namespace mbl {

class ExploreMap {
 public:
  static constexpr int kSize = 512;         ///< cells per side (25.6 m, centred on the start)
  static constexpr double kCell = 0.05;     ///< m
  static constexpr int kFrontierReach = 6;  ///< cells: a frontier this near a cell is "there"

  ExploreMap();

  /// Adds what the spatial map holds fresh (bins sensed within the last few centimetres of
  /// motion): seen floor along each bin, wall evidence at obstacle bases. Skipped when neither
  /// the pose nor the camera's pan changed since the last update.
  void Update(const Pose2& odometry, double camera_pan, const SpatialMap& map);
  /// The robot is at `p`: cells within 0.12 m are visited floor, and no wall is within its body.
  void Visit(Vec2 p);
  /// Cheapest way (4-connected, through traversable cells, dearer beside walls) from `from` to
  /// the nearest cell with a frontier in sight within kFrontierReach cells, as cell centres
  /// from the robot's cell to that cell; with no frontier anywhere, the same for floor only a
  /// PSD saw; with none of that either, to the nearest sweep cell (PathFrontier is then that
  /// cell). Empty when none is reachable. Replans only when the map changed or the robot
  /// entered another cell since the last call.
  const std::vector<Vec2>& Plan(Vec2 from);
  /// A place to go to before any frontier (a point goal: return_to_start's start): while set,
  /// Plan first looks for a way through traversable cells to within 0.15 m of it; only without
  /// one does it explore. nullopt: none.
  void SetTarget(std::optional<Vec2> target);
  /// The frontier (or floor to look at, or sweep cell, or the target) the way leads to
  /// (meaningful when Path is not empty).
  Vec2 PathFrontier() const { return frontier_; }
  /// The way Plan found last (empty when none).
  const std::vector<Vec2>& Path() const { return path_; }
  /// m along Path (cells x kCell), 0 when there is none.
  double PathLength() const { return path_.empty() ? 0.0 : static_cast<double>(path_.size() - 1) * kCell; }

  /// Whether every cell on the segment from `a` to `b` is traversable.
  bool StraightTraversable(Vec2 a, Vec2 b) const;
  /// The way from `a` to `b` is blocked although the grid shows it open (it squeezes past a wall
  /// closer than the robot may go): its cells, beyond the robot's body at `a`, are not
  /// traversable until the robot's body passes over them or given-up frontiers are tried again.
  void Avoid(Vec2 a, Vec2 b);
  /// The frontier at `p` cannot be reached or seen: cells within 0.2 m of it are no frontiers
  /// (until no other frontier is reachable: then Plan tries again those given up least often).
  /// While looking or sweeping, the place counts as looked at and swept instead.
  void GiveUp(Vec2 p);

  /// The grid's geometry (kSize x kSize cells of kCell, row-major, the origin at the centre),
  /// which the Localizer's surface grid shares: the cell holding `p` (nullopt off the grid), and
  /// a cell's centre.
  static std::optional<int> Index(Vec2 p);
  static Vec2 Centre(int index);

  bool Traversable(Vec2 p) const { return Index(p) && Traversable(*Index(p)); }
  bool Wall(Vec2 p) const { return Has(p, kWall); }
  bool Visited(Vec2 p) const { return Has(p, kVisited); }
  bool Frontier(Vec2 p) const;
  /// Every wall cell's centre, and every visited cell's (map-quality reports and tests).
  std::vector<Vec2> WallCells() const { return CellsWith(kWall); }
  std::vector<Vec2> VisitedCells() const { return CellsWith(kVisited); }

  /// The map as an occupancy grid (WorldMemory): walls occupied, seen floor free, the rest
  /// unknown; cropped to what is known.
  OccupancyGrid Export() const;
  /// Adds a grid's walls and floor (as the camera's, with full evidence) to the map: the map
  /// an earlier module made, or a loaded one. Sampled at this map's cell centres.
  void Import(const OccupancyGrid& grid);

  /// A picture of the map for people (`scale` pixels per cell, +y up, cropped to what is known):
  /// unknown transparent, seen floor grey, traversable lighter (tan where only a PSD saw it),
  /// visited pale blue, walls black, frontiers green, Path red.
  struct Image {
    std::vector<uint8_t> rgba;
    int width = 0;
    int height = 0;
    Vec2 origin;        ///< odometry-frame point at the picture's bottom-left corner
    double size_x = 0;  ///< m the picture spans
    double size_y = 0;
  };
  Image Picture(int scale = 4) const;

 private:
  // kFrontier is derived (see Refresh): kept with the cell because Plan asks for it some
  // fifty times per cell it settles.
  // kChecked: a look's or a sweep's place given up (looked at, and as good as visited for sweeps).
  // kCameraSeen: the camera saw the cell (floor, or an obstacle's base in it); kUnlooked
  // (derived, like kFrontier): seen floor only a PSD saw, where a can would go unrecognised.
  enum : uint16_t {
    kSeen = 1,
    kWall = 2,
    kVisited = 4,
    kGivenUp = 8,
    kFrontier = 16,
    kAvoid = 32,
    kChecked = 64,
    kCameraSeen = 128,
    kUnlooked = 256
  };

  static int CellOf(double v) { return static_cast<int>(std::floor(v / kCell)) + kSize / 2; }
  bool Has(Vec2 p, uint16_t flag) const;
  std::vector<Vec2> CellsWith(uint16_t flag) const;
  template <typename F>
  static void ForCellsWithin(Vec2 p, double radius, F&& f);
  template <typename F>
  static void ForCellsAlong(Vec2 a, Vec2 b, F&& f);
  bool IsFrontier(int index) const { return (cells_[static_cast<size_t>(index)] & kFrontier) != 0; }
  bool ComputeFrontier(int index) const;
  bool ComputeUnlooked(int index) const;
  void Refresh(int index);  // kFrontier and kUnlooked of the cell and its four neighbours
  // A cell flagged `target` (kFrontier or kUnlooked, counted per block in `blocks`) in sight
  // within kFrontierReach of `index`, or -1.
  int TargetNear(int index, uint16_t target, const std::vector<int32_t>& blocks) const;
  bool SightClear(int index) const;    // a sight line may pass the cell: seen floor, no wall within kBlockRadius
  int Search(int start);               // Plan's search for aim_: the cell it ends at, or -1 (see failed_)
  int SearchFrom(int start);           // the search itself
  bool FarFromTrail(int index) const;  // traversable, no visited or checked cell within kSweepReach
  void ClearAvoided();
  void Set(int index, uint16_t flag);
  void Clear(int index, uint16_t flag);
  void AddEvidence(int index, int delta);
  bool Traversable(int index) const;

  std::vector<uint16_t> cells_;
  std::vector<int8_t> evidence_;     // > 0: a wall (see AddEvidence)
  std::vector<uint8_t> blocked_;     // walls within kBlockRadius
  std::vector<uint8_t> near_;        // walls within kNearRadius
  std::vector<uint8_t> give_ups_;    // how often the cell was within a given-up frontier's radius
  std::vector<uint8_t> trail_near_;  // visited or checked cells within kSweepReach (a square)
  // Frontier cells per block of kBlock x kBlock cells (kBlock > 2 kFrontierReach, so the reach
  // around a cell overlaps at most four blocks).
  static constexpr int kBlock = 16;
  static constexpr int kBlocks = kSize / kBlock;
  static_assert(kBlock > 2 * kFrontierReach && kSize % kBlock == 0);
  static int BlockOf(int index) { return (index / kSize / kBlock) * kBlocks + (index % kSize) / kBlock; }
  std::vector<int32_t> block_frontiers_;
  int32_t frontiers_ = 0;                // frontier cells in all
  std::vector<int32_t> block_unlooked_;  // the same for kUnlooked
  int32_t unlooked_ = 0;
  bool changed_ = true;
  std::optional<Pose2> last_view_;  // pose and pan of the last update
  double last_pan_ = 0;
  int planned_from_ = -1;
  int visited_from_ = -1;          // the cell Visit last marked around
  std::vector<int32_t> given_up_;  // cells marked kGivenUp
  std::vector<int32_t> avoided_;   // cells marked kAvoid (some may have been cleared since)
  std::vector<Vec2> path_;
  Vec2 frontier_;  // the frontier (floor to look at, sweep place) the last plan leads to
  // What the last plan leads to: a frontier, else a cell to look at (kUnlooked), else a place
  // far from the trail.
  enum class Aim : uint8_t { kFrontier, kLook, kSweep, kTarget };
  Aim aim_ = Aim::kFrontier;
  // Scratch for Plan: the cost of each reached cell (-1: not reached) and the cell it was reached
  // from, the cells reached, the queue's buckets (one per cost modulo the dearest step + 1).
  std::vector<int32_t> cost_;
  std::vector<int32_t> parent_;
  std::vector<int32_t> touched_;
  std::array<std::vector<int32_t>, 6> buckets_;
  // A search that fails settles every cell it can reach and finds no target in sight of any. A
  // search from any of those cells fails alike unless something loosened near them since: floor
  // newly seen, a wall or an avoided way gone, a cell no longer blocked (more to go through or
  // see across), a new target (Loosen). Walls, blocks and avoided ways added, and targets gone,
  // only shrink what a search can reach or find. So each aim keeps its last failed search's cells
  // (bit `aim` of failed_cells_) and bounding box, and the cells loosened near them since; a
  // search asked for again from one of those cells checks just around the loosened cells
  // (StillFails). In a long run with unreachable frontiers, the repeated failed searches had
  // been half of the wall time.
  struct FailedSearch {
    bool valid = false;
    int x0 = 0, y0 = 0, x1 = -1, y1 = -1;  // cells' bounding box
    std::vector<int32_t> cells;
    std::vector<int32_t> loosened;  // cells loosened within reach of the box since
  };
  static constexpr unsigned kAllAims = 15;
  static constexpr size_t kMaxLoosened = 64;  // more, and searching again is cheaper than checking
  void Loosen(int index, unsigned aims);      // notes a loosening change (bit per aim) at index
  bool StillFails(const FailedSearch& failed, uint8_t bit) const;
  int AimAt(int index) const;  // the target a search for aim_ ends with from index, or -1
  std::array<FailedSearch, 4> failed_;
  std::optional<Vec2> target_;
  std::vector<uint8_t> failed_cells_;
};

}  // namespace mbl
