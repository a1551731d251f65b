#include "nav/driver.h"

#include <algorithm>
#include <cmath>

namespace mbl {

Command CautiousDriver::Drive(const DriveInput& s, const RobotSpec& robot) {
  if (!s.Pursuing() || s.suspended) return Command{};
  const double max_turn = std::min(config_.cautious_turn, robot.max_turn);
  if (s.goal.kind == GoalKind::kHeading) {
    Command cmd;
    cmd.omega = TurnInPlace(WrapAngle(s.goal.heading - s.odometry.theta), max_turn);
    return cmd;
  }
  const Vec2 to = s.goal.point - s.odometry.Position();
  const double error = WrapAngle(std::atan2(to.y, to.x) - s.odometry.theta);
  const double speed = std::min(config_.cautious_speed * s.goal.speed, robot.max_speed);
  return FaceThenGo(error, Norm(to), speed, max_turn, config_.face_tolerance);
}

}  // namespace mbl
