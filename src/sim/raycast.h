#pragma once
// RayCaster: fast 2-D ray casting against the footprints of everything standing on the floor —
// the walls (rectangles, in a uniform grid built once) and the movable objects (cans and boxes,
// tested one by one: scenes have few). The PSDs and the camera use it instead of Box2D ray casts,
// which are far too slow for one ray per image column.
//
// Every obstacle is a vertical prism: a convex footprint (rectangle or circle) from the floor up to
// its height. A ray reports where it enters and leaves each footprint, so the camera can tell the
// face, the top and what lies beyond.
#include <span>
#include <vector>

#include "sim/world.h"

namespace mbl {

/// An oriented rectangle: the footprint of a wall or a box.
struct Rect {
  Vec2 centre;             ///< m
  Vec2 axis{1, 0};         ///< unit vector along the length
  double half_length = 0;  ///< m, along axis
  double half_width = 0;   ///< m, across axis
};

/// A wall's footprint: the segment a-b thickened by thickness/2 on every side, so that walls
/// meeting at a corner or a T overlap without gaps (the physics uses the same rectangles).
/// Thinner walls than kMinWallThickness are made that thick (Box2D needs an area).
Rect WallRect(const Wall& wall);
inline constexpr double kMinWallThickness = 0.002;  ///< m
/// A box object's footprint: a square of half side `radius`, turned by its heading.
Rect BoxRect(const WorldObject& box);

/// Where a ray crosses one obstacle's footprint.
struct RayHit {
  double t_in = 0;    ///< m along the ray where it enters (0 when it starts inside)
  double t_out = 0;   ///< m where it leaves
  Vec2 n_in;          ///< unit outward normal of the entered face (for a can: at the entry point)
  Vec2 n_out;         ///< unit outward normal of the face it leaves by
  double height = 0;  ///< m, top of the obstacle above the floor
  Rgb colour{};
  int index = 0;        ///< index into the walls, or into the objects when `object`
  bool object = false;  ///< a movable object rather than a wall
};

inline constexpr int kMaxRayHits = 8;

/// How far a cast goes, for a fan of rays in one vertical plane starting at `eye_height` and
/// rising at most `max_slope`. It stops beyond `max_distance`, after `max_hits` hits, or once no
/// ray of the fan can see further: every ray is blocked (it cannot pass over the hits so far), or
/// the rays that did pass over are already above the tallest obstacle in the scene. A horizontal
/// beam (max_slope 0) at height z is blocked by the first obstacle at least z tall and passes over
/// lower ones.
struct CastLimits {
  double max_distance = 100;  ///< m
  double eye_height = 0;      ///< m above the floor
  double max_slope = 0;       ///< rise per metre of horizontal travel of the steepest ray
  int max_hits = 1;           ///< 1..kMaxRayHits
};

class RayCaster {
 public:
  /// Builds the grid; `cell_size` 0 picks one from the walls' extent and number.
  explicit RayCaster(const std::vector<Wall>& walls, double cell_size = 0);

  /// Hits along the unit direction `dir` from `origin`, nearest entry first, written to `out`;
  /// returns their number. `objects` are the movable objects at their current poses.
  int Cast(Vec2 origin, Vec2 dir, const CastLimits& limits, std::span<const WorldObject> objects,
           std::span<RayHit, kMaxRayHits> out) const;

  /// Distance (m) along `dir` to the first obstacle at least `beam_height` tall, or +infinity when
  /// there is none within `max_distance`.
  double Distance(Vec2 origin, Vec2 dir, double max_distance, double beam_height,
                  std::span<const WorldObject> objects) const {
    return Distance(origin, dir, max_distance, beam_height, objects, nullptr);
  }
  /// The same, with the unit outward normal of the face hit in `normal` (unchanged on no hit).
  double Distance(Vec2 origin, Vec2 dir, double max_distance, double beam_height, std::span<const WorldObject> objects,
                  Vec2* normal) const;

  /// Distance (m) from `p` to the nearest wall or object footprint (negative inside one), or
  /// `max_radius` when nothing is nearer.
  double Clearance(Vec2 p, double max_radius, std::span<const WorldObject> objects) const;

  double CellSize() const { return cell_; }  ///< m

 private:
  struct WallPrism {
    Rect rect;
    double height;
    Rgb colour;
  };
  std::vector<WallPrism> walls_;
  double max_wall_height_ = 0;  // m
  Vec2 min_;                    // grid origin (m)
  double cell_ = 1;             // m
  double inv_cell_ = 1;         // 1/m
  int nx_ = 0, ny_ = 0;
  std::vector<int> cell_start_;  // CSR: walls of cell c are cell_walls_[cell_start_[c] .. cell_start_[c+1])
  std::vector<int> cell_walls_;
};

}  // namespace mbl
