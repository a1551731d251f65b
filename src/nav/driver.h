#pragma once
// Trajectory drivers turn the interim goal into (v, omega). The cautious driver rotates on the
// spot to face a point, then drives towards it at a conservative speed; the learned driver
// (src/learn) plugs into the same interface.
#include "nav/nav_config.h"
#include "nav/nav_state.h"
#include "perception/spatial_map.h"
#include "robot/robot_spec.h"
#include "robot/sensor_data.h"

namespace mbl {

class Driver {
 public:
  virtual ~Driver() = default;
  /// The motion command for this tick (camera_pan is left unset; the goal-module sets it).
  /// `map` is the robot's spatial map, for drivers that check their path against it; nullptr
  /// when there is none (point-to-point driving in an empty world).
  virtual Command Drive(const NavState& state, const RobotSpec& robot, const SpatialMap* map) = 0;
  /// True right after Drive when the driver gave up on the interim goal (the learning driver,
  /// when its episode ended without arriving); the goal-module then drops the goal as cancelled.
  virtual bool GaveUp() const { return false; }
};

/// The turn rate towards a heading `error` rad away: proportional, 4 * error, so it slows near
/// the target and does not overshoot; at most `max_turn` either way.
double TurnToward(double error, double max_turn);

/// Rotate-then-go towards a point `error` rad off the heading and `distance` m away: turn at
/// TurnToward(error, max_turn); within `face_tolerance`, also drive at up to `speed`, slower
/// than 2 * distance and scaled by cos(error).
Command FaceThenGo(double error, double distance, double speed, double max_turn, double face_tolerance);

class CautiousDriver final : public Driver {
 public:
  explicit CautiousDriver(const NavConfig& config) : config_(config) {}
  Command Drive(const NavState& state, const RobotSpec& robot, const SpatialMap* map) override;

 private:
  NavConfig config_;
};

}  // namespace mbl
