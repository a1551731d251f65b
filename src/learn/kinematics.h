#pragma once
// The fast kinematic mode: a unicycle holding (v, omega) for a fixed time moves along an exact
// circular arc (or a straight line, or turns on the spot). No physics, no rendering: one step is
// a few trigonometric calls, so hours of simulated driving take a fraction of a second.
#include <optional>

#include "learn/grid.h"
#include "robot/geometry.h"

namespace mbl::learn {

/// The robot's pose after holding `a` for `t` seconds from the origin heading +x.
Pose2 IntegrateArc(Action a, double t);

enum class Outcome : uint8_t {
  kContinue,  ///< the goal is still ahead of the robot, inside the grid
  kReached,   ///< the robot came within reach of the goal during the action
  kLeft,      ///< the goal ended up outside the grid (behind, or beyond the horizon)
};

struct StepResult {
  Outcome outcome = Outcome::kContinue;
  Vec2 goal;                       ///< m, the goal relative to the robot after the action (kContinue, kLeft)
  double time = 0;                 ///< s driven: the action's duration, or the time at which the goal was reached
  int next = StateGrid::kOutside;  ///< the next state (Terminal() when reached, kOutside when left)
  /// The robot's pose after the step in its frame before it, when it drove the action's exact arc
  /// for the whole duration (the kinematic mode; not reached): such a step can be relabelled.
  std::optional<Pose2> motion;
};

/// The first time in [0, t_end] at which the robot, holding `a`, is within `reach` of `goal`;
/// a negative number when it never is.
double ReachTime(Vec2 goal, Action a, double t_end, double reach);

/// One environment step: hold `a` for the grid's duration from the goal position `goal`.
StepResult Step(const StateGrid& states, const ActionGridDef& actions, Vec2 goal, Action a);

/// Hindsight: a full-length step that drove the robot along `a`'s arc to `motion`, seen from
/// another goal. The robot's path does not depend on the goal, so this is the step it would have
/// been had `goal` been the goal (Step is this with the arc's own motion).
StepResult SameMotion(const StateGrid& states, const ActionGridDef& actions, Vec2 goal, Action a, const Pose2& motion);

}  // namespace mbl::learn
