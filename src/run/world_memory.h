#pragma once
// WorldMemory: what the goal-modules of a run know of the world beyond their own tick, handed on
// from one to the next: the explorer's map as an occupancy grid (nav_msgs/OccupancyGrid's
// conventions) and the places seen (the goal, the box, the target). A plan hands it from step to
// step, so `return_to_start` starts with the map `find_goal` made; `mbl run/plan --map-in FILE
// --map-out FILE` load and save it (plan/map_file.h: ROS's map_server format).
// Its frame is the frame the modules believe in (the odometry, corrected by what they have seen):
// a point p of the memory is `correction.ToWorld(q)` for the odometry point q, and a run that
// loads a map starts where the run that saved it started.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "robot/geometry.h"

namespace mbl {

struct OccupancyGrid {
  static constexpr int8_t kUnknown = -1, kFree = 0, kOccupied = 100;
  double resolution = 0.05;   ///< m per cell
  Vec2 origin;                ///< m: the outer corner of cell (0, 0)
  int width = 0;              ///< cells along x
  int height = 0;             ///< cells along y
  std::vector<int8_t> cells;  ///< row-major from the origin: x first, then y; kUnknown, kFree, kOccupied
  bool empty() const { return cells.empty(); }
  /// The cell holding `p` (kUnknown off the grid).
  int8_t At(Vec2 p) const {
    const double fx = (p.x - origin.x) / resolution, fy = (p.y - origin.y) / resolution;
    if (!(fx >= 0 && fy >= 0 && fx < width && fy < height)) return kUnknown;
    return cells[static_cast<size_t>(static_cast<int>(fy) * width + static_cast<int>(fx))];
  }
};

struct WorldMemory {
  OccupancyGrid grid;
  Pose2 correction;                    ///< the believed frame against the odometry (identity: none)
  std::map<std::string, Vec2> places;  ///< m, named places seen: "goal", "box", "target"
  bool empty() const { return grid.empty() && places.empty(); }
  /// An odometry point in the memory's frame, and back.
  Vec2 FromOdometry(Vec2 q) const { return correction.ToWorld(q); }
  Vec2 ToOdometry(Vec2 p) const { return correction.ToLocal(p); }
};

}  // namespace mbl
