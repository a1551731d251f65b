#pragma once
// LearnedDriver: the navigation trajectory driver that follows a learned Q-table (`mbl run
// --driver learned --qtable FILE`). Point goals inside the grid get the greedy action of their
// cell; goals beyond the horizon are treated as lying on it (same bearing); goals outside the
// field of regard, and heading goals, are turned to on the spot. InterimGoal::speed scales v and
// omega together, so a slowed robot drives the same curve.
//
// The table knows nothing of obstacles: it learnt in an empty world, and its arcs cut corners.
// So, given the spatial map, the driver takes the best learnt action whose arc (over the
// action's duration plus the braking distance, up to the goal) stays in accessible space; when
// no driving action is clear it does as the cautious driver: turn to face the goal, then go
// straight. It also slows down so that it can stop at the goal.
#include <vector>

#include "learn/grid.h"
#include "learn/qtable.h"
#include "perception/spatial_map.h"
#include "robot/driving.h"

namespace mbl::learn {

class LearnedDriver final : public Driver {
 public:
  explicit LearnedDriver(QTable table);
  Command Drive(const DriveInput& input, const RobotSpec& robot) override;
  /// The command for a point goal at `goal` (robot frame), before speed scaling; with a map,
  /// the best action whose arc is clear on it, braking at `decel` (m/s^2).
  Command ForGoal(Vec2 goal, const SpatialMap* map, double decel) const;
  /// Whether holding action `a` (an index of the table's actions) keeps the robot's centre (and
  /// points kSideMargin beside it) in the map's accessible space over the action's duration plus
  /// the distance to brake at `decel` (m/s^2), or up to `goal_distance` if that is shorter.
  /// (Not thread-safe: it keeps the arcs' points, see arcs_.)
  bool ArcClear(const SpatialMap& map, int a, double goal_distance, double decel) const;

 private:
  static constexpr double kFaceTolerance = 0.1;  // rad
  static constexpr double kBraking = 0.8;        // of the robot's acceleration limit, to plan stops with
  static constexpr double kArrivalSpeed = 0.1;   // m/s at the goal's reach (stops in 3 mm)
  static constexpr double kSideMargin = 0.03;    // m, an arc must also be clear this far beside it
  Command Cautious(Vec2 goal) const;

  QTable table_;
  StateGrid states_;
  ActionGrid actions_;
  // Per action, the arc's checked points so far (centre, and the offset to the points beside
  // it) for the arc length they were made for: they depend on nothing else, and ForGoal checks
  // the same few arcs at the same length tick after tick (their sines and cosines were 4 % of a
  // run). Filled as far as a check got, so a check that stops early computes no more.
  struct ArcPoints {
    double length = -1;  // m
    std::vector<Vec2> at, side;
  };
  mutable std::vector<ArcPoints> arcs_;
};

}  // namespace mbl::learn
