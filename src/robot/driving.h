#pragma once
// The driving contract: what a trajectory driver gets each tick and gives back. A goal-module's
// actions set an interim goal (a heading or a point in the odometry frame); a driver (the
// cautious one in nav, the Q-learned ones in learn) turns it into (v, omega). A driver sees only
// this, never the goal-module's memory.
#include <cstdint>

#include "robot/geometry.h"
#include "robot/robot_spec.h"
#include "robot/sensor_data.h"

namespace mbl {

class SpatialMap;  // perception/spatial_map.h, for drivers that check their way against it

enum class GoalKind : uint8_t {
  kNone,     ///< no motion goal
  kHeading,  ///< turn on the spot to a heading
  kPoint,    ///< drive to a point
};
const char* GoalKindName(GoalKind kind);  ///< "none" | "heading" | "point"

/// An interim goal, as a goal-module's action set it.
struct DriveGoal {
  GoalKind kind = GoalKind::kNone;
  double heading = 0;   ///< rad, odometry frame (kHeading)
  Vec2 point;           ///< m, odometry frame (kPoint)
  int action = -1;      ///< id of the action that set it, in the goal-module's action set
  double set_time = 0;  ///< s
  double speed = 1;     ///< fraction of the driver's speed (an action may ask for less)
  friend bool operator==(const DriveGoal&, const DriveGoal&) = default;
};

/// One tick's input to a driver.
struct DriveInput {
  double time = 0;                  ///< s, of the tick
  Pose2 odometry;                   ///< m, rad: the robot's belief of its pose
  DriveGoal goal;                   ///< the goal to pursue
  bool suspended = false;           ///< motion is suspended: stand still
  const SpatialMap* map = nullptr;  ///< the robot's spatial map; nullptr when there is none
  bool Pursuing() const { return goal.kind != GoalKind::kNone; }
};

class Driver {
 public:
  virtual ~Driver() = default;
  /// The motion command for this tick (camera_pan is left unset; the goal-module sets it).
  virtual Command Drive(const DriveInput& input, const RobotSpec& robot) = 0;
  /// True right after Drive when the driver gave up on the goal (a learning driver whose episode
  /// ended without arriving); the goal-module then drops the goal as cancelled.
  virtual bool GaveUp() const { return false; }
};

/// The turn rate towards a heading `error` rad away: proportional, 4 * error, so it slows near
/// the target and does not overshoot; at most `max_turn` either way.
double TurnToward(double error, double max_turn);
/// TurnToward for a robot turning on the spot: beyond 1 degree off, at least 1 rad/s (4.5 cm/s at
/// the wheels of a 9 cm wheel base), since motors do not turn below a deadband and a proportional
/// turn would stall short of the tolerance (a heading goal never reached: stuck).
double TurnInPlace(double error, double max_turn);

/// Rotate-then-go towards a point `error` rad off the heading and `distance` m away: turn at
/// TurnInPlace(error, max_turn); within `face_tolerance`, drive at up to `speed`, slower than
/// 2 * distance and scaled by cos(error), turning at TurnToward.
Command FaceThenGo(double error, double distance, double speed, double max_turn, double face_tolerance);

}  // namespace mbl
