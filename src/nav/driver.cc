#include "nav/driver.h"

#include <algorithm>
#include <cmath>

namespace mbl {

Command CautiousDriver::Drive(const NavState& s, const RobotSpec& robot, const SpatialMap* /*map*/) {
  Command cmd;
  if (!s.Pursuing() || s.Suspended()) return cmd;
  const double max_turn = std::min(config_.cautious_turn, robot.max_turn);
  // Proportional turning, slowed near the target heading so it does not overshoot.
  const auto turn = [&](double error) { return std::clamp(4.0 * error, -max_turn, max_turn); };
  if (s.goal.kind == GoalKind::kHeading) {
    cmd.omega = turn(WrapAngle(s.goal.heading - s.odometry.theta));
    return cmd;
  }
  const Vec2 to = s.goal.point - s.odometry.Position();
  const double distance = Norm(to);
  const double error = WrapAngle(std::atan2(to.y, to.x) - s.odometry.theta);
  cmd.omega = turn(error);
  if (std::abs(error) <= config_.face_tolerance) {
    const double speed = std::min(config_.cautious_speed * s.goal.speed, robot.max_speed);
    cmd.v = std::min(speed, 2.0 * distance) * std::cos(error);
  }
  return cmd;
}

}  // namespace mbl
