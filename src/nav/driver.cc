#include "nav/driver.h"

#include <algorithm>
#include <cmath>

namespace mbl {

double TurnToward(double error, double max_turn) { return std::clamp(4.0 * error, -max_turn, max_turn); }

Command FaceThenGo(double error, double distance, double speed, double max_turn, double face_tolerance) {
  Command cmd;
  cmd.omega = TurnToward(error, max_turn);
  if (std::abs(error) <= face_tolerance) cmd.v = std::min(speed, 2.0 * distance) * std::cos(error);
  return cmd;
}

Command CautiousDriver::Drive(const NavState& s, const RobotSpec& robot, const SpatialMap* /*map*/) {
  if (!s.Pursuing() || s.Suspended()) return Command{};
  const double max_turn = std::min(config_.cautious_turn, robot.max_turn);
  if (s.goal.kind == GoalKind::kHeading) {
    Command cmd;
    cmd.omega = TurnToward(WrapAngle(s.goal.heading - s.odometry.theta), max_turn);
    return cmd;
  }
  const Vec2 to = s.goal.point - s.odometry.Position();
  const double error = WrapAngle(std::atan2(to.y, to.x) - s.odometry.theta);
  const double speed = std::min(config_.cautious_speed * s.goal.speed, robot.max_speed);
  return FaceThenGo(error, Norm(to), speed, max_turn, config_.face_tolerance);
}

}  // namespace mbl
