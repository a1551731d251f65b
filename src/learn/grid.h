#pragma once
// The Q-learner's discretisation (dissertation 2.4.8): states are where the interim goal lies
// relative to the robot, on a polar grid over the camera's field of regard up to the awareness
// horizon, ring width growing linearly with distance (finer near the robot), plus a terminal
// "reached" state; actions are a grid of (v, omega) pairs each held for a fixed duration.
#include <cstdint>
#include <string>
#include <vector>

#include "robot/geometry.h"
#include "robot/robot_spec.h"

namespace mbl::learn {

struct StateGridDef {
  int rings = 12;               ///< radial tiers
  int sectors = 15;             ///< angular sectors (odd: one is centred on straight ahead)
  double reach = 0.06;          ///< m, the goal is reached (terminal) within this distance
  double horizon = 1.5;         ///< m, outer edge of the last ring (awareness horizon)
  double span = DegToRad(240);  ///< rad, total bearing range covered, centred on forward
  double growth = 4.0;          ///< width of the outermost ring / width of the innermost ring
  friend bool operator==(const StateGridDef&, const StateGridDef&) = default;
};

struct ActionGridDef {
  int speeds = 7;                   ///< v values, evenly from 0 (or -max_speed with reverse) to max_speed
  int turns = 11;                   ///< omega values, evenly from -max_turn to max_turn (odd: includes 0)
  double max_speed = 0.6;           ///< m/s
  double max_turn = DegToRad(300);  ///< rad/s
  double duration = 0.25;           ///< s, each action is held this long
  bool reverse = false;             ///< speeds span [-max_speed, max_speed] instead of [0, max_speed]
  friend bool operator==(const ActionGridDef&, const ActionGridDef&) = default;
};

/// Everything that defines the learning problem (stored in qtable.q so a table is self-contained).
struct ProblemDef {
  StateGridDef states;
  ActionGridDef actions;
  double leave_penalty = 10;  ///< s, extra cost of an action that leaves the grid
  double q_init = -30;        ///< s (negated), initial Q: pessimistic, below any real time-to-go
  friend bool operator==(const ProblemDef&, const ProblemDef&) = default;
};

/// The default problem for a robot: its speed and turn limits, its camera's field of regard
/// (field of view widened by the pan range, at most 360 degrees).
ProblemDef DefaultProblem(const RobotSpec& robot);

/// Throws InputError (naming `where`) when a definition is out of range.
void ValidateProblem(const ProblemDef& def, const std::string& where);

class StateGrid {
 public:
  static constexpr int kOutside = -1;
  explicit StateGrid(const StateGridDef& def);
  const StateGridDef& Def() const { return def_; }
  /// Non-terminal states; the terminal state has index Count().
  int Count() const { return def_.rings * def_.sectors; }
  int Terminal() const { return Count(); }
  /// The state of a goal position in the robot frame: a cell, Terminal() or kOutside.
  int StateOf(Vec2 goal) const;
  int Ring(int s) const { return s / def_.sectors; }
  int Sector(int s) const { return s % def_.sectors; }
  int Index(int ring, int sector) const { return ring * def_.sectors + sector; }
  /// Inner and outer radius of ring r, m.
  double Inner(int ring) const { return edges_[ring]; }
  double Outer(int ring) const { return edges_[ring + 1]; }
  /// A point of cell s at fractions (fr, fa) in [0, 1] of its radial and angular extent.
  Vec2 PointIn(int s, double fr, double fa) const;
  Vec2 Centre(int s) const { return PointIn(s, 0.5, 0.5); }
  /// The up to 8 cells around s (rings and sectors +-1).
  std::vector<int> Neighbours(int s) const;

 private:
  StateGridDef def_;
  std::vector<double> edges_;  // rings + 1 radii, m
};

struct Action {
  double v = 0;      ///< m/s
  double omega = 0;  ///< rad/s
};

class ActionGrid {
 public:
  explicit ActionGrid(const ActionGridDef& def);
  const ActionGridDef& Def() const { return def_; }
  int Count() const { return def_.speeds * def_.turns; }
  Action Get(int a) const { return {Speed(a / def_.turns), Turn(a % def_.turns)}; }
  int Index(int iv, int iw) const { return iv * def_.turns + iw; }
  /// The grid action closest to (v, omega) (each axis normalised by its limit).
  int Nearest(double v, double omega) const;
  /// The up to 8 actions adjacent to a on the grid.
  std::vector<int> Neighbours(int a) const;
  double Speed(int iv) const;
  double Turn(int iw) const;

 private:
  ActionGridDef def_;
};

}  // namespace mbl::learn
