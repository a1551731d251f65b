#include "learn/learned_driver.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "learn/kinematics.h"

namespace mbl::learn {

LearnedDriver::LearnedDriver(QTable table)
    : table_(std::move(table)),
      states_(table_.Def().states),
      actions_(table_.Def().actions),
      arcs_(static_cast<size_t>(actions_.Count())) {}

bool LearnedDriver::ArcClear(const SpatialMap& map, int index, double goal_distance, double decel) const {
  const Action a = actions_.Get(index);
  const double speed = std::abs(a.v);
  if (speed <= 0) return true;
  const double length = std::min(speed * actions_.Def().duration + speed * speed / (2 * decel), goal_distance);
  constexpr double kSpacing = 0.02;  // m between checked points
  const double footprint = map.Config().robot_radius_mm / 1000.0;
  const int n = std::max(1, static_cast<int>(std::ceil(length / kSpacing)));
  ArcPoints& arc = arcs_[static_cast<size_t>(index)];
  if (arc.length != length) {
    arc.length = length;
    arc.at.clear();
    arc.side.clear();
  }
  for (int k = 1; k <= n; ++k) {
    const auto i = static_cast<size_t>(k - 1);
    if (i == arc.at.size()) {
      // The point on the arc and two beside it: a margin for walls seen only at the view's edge.
      const Pose2 p = IntegrateArc(a, length * k / (n * speed));
      arc.at.push_back(p.Position());
      arc.side.push_back({-kSideMargin * std::sin(p.theta), kSideMargin * std::cos(p.theta)});
    }
    const Vec2 at = arc.at[i], side = arc.side[i];
    if (!map.IsAccessible(at)) return false;
    for (const Vec2 beside : {at + side, at - side}) {
      // (Points inside the robot's present footprint are free by definition.)
      if (Norm(beside) > footprint && !map.IsAccessible(beside)) return false;
    }
  }
  return true;
}

Command LearnedDriver::Cautious(Vec2 goal) const {
  // As the cautious driver, at half speed (the goal-module keeps only accessible point goals).
  const ActionGridDef& d = actions_.Def();
  return FaceThenGo(std::atan2(goal.y, goal.x), Norm(goal), 0.5 * d.max_speed, d.max_turn, kFaceTolerance);
}

Command LearnedDriver::ForGoal(Vec2 goal, const SpatialMap* map, double decel) const {
  Command cmd;
  const StateGridDef& d = states_.Def();
  const double distance = Norm(goal);
  if (distance <= d.reach) return cmd;
  if (distance >= d.horizon) goal = (d.horizon * (1 - 1e-6) / distance) * goal;
  const int s = states_.StateOf(goal);
  if (s == StateGrid::kOutside || s == states_.Terminal()) {
    // Behind the field of regard: turn towards it on the spot at full rate.
    cmd.omega = std::atan2(goal.y, goal.x) >= 0 ? actions_.Def().max_turn : -actions_.Def().max_turn;
    return cmd;
  }
  const int greedy = table_.Best(s);
  int best = greedy;
  const auto learnt = [&](int a) { return table_.Q(s, a) > table_.Def().q_init; };
  if (map != nullptr && !(learnt(greedy) && ArcClear(*map, greedy, distance, decel))) {
    // The best clear action that drives and was ever learnt from (above the initial value;
    // lowest index among ties, as Best). Turning on the spot is left to the cautious fallback,
    // which cannot oscillate. Candidates are checked best first, so no arc worse than the one
    // taken is walked (in narrow corridors most arcs are blocked).
    std::vector<std::pair<double, int>> order;  // (-Q, action), sorted
    for (int a = 0; a < actions_.Count(); ++a) {
      if (a != greedy && actions_.Get(a).v != 0 && learnt(a)) order.emplace_back(-table_.Q(s, a), a);
    }
    std::sort(order.begin(), order.end());
    const auto clear = std::find_if(order.begin(), order.end(),
                                    [&](const auto& c) { return ArcClear(*map, c.second, distance, decel); });
    if (clear == order.end()) return Cautious(goal);
    best = clear->second;
  }
  const Action a = actions_.Get(best);
  cmd.v = a.v;
  cmd.omega = a.omega;
  return cmd;
}

Command LearnedDriver::Drive(const DriveInput& s, const RobotSpec& robot) {
  const SpatialMap* map = s.map;
  Command cmd;
  if (!s.Pursuing() || s.suspended) return cmd;
  if (s.goal.kind == GoalKind::kHeading) {
    const double error = WrapAngle(s.goal.heading - s.odometry.theta);
    cmd.omega = TurnInPlace(error, robot.max_turn);
    return cmd;
  }
  const Vec2 goal = s.odometry.ToLocal(s.goal.point);
  const double decel = kBraking * robot.max_accel;
  cmd = ForGoal(goal, map, decel);
  // Slow down (same curve) so the robot arrives slowly at the goal's reach and can stop at
  // once: the goal-module drops a reached goal, the next may lie elsewhere, and the table's
  // actions were learnt without inertia.
  double scale = std::clamp(s.goal.speed, 0.0, 1.0);
  const double to_reach = std::max(0.0, Norm(goal) - states_.Def().reach);
  const double stoppable = std::max(kArrivalSpeed, std::sqrt(2 * decel * to_reach));
  if (std::abs(cmd.v) * scale > stoppable) scale = stoppable / std::abs(cmd.v);
  cmd.v = std::clamp(cmd.v * scale, -robot.max_speed, robot.max_speed);
  cmd.omega = std::clamp(cmd.omega * scale, -robot.max_turn, robot.max_turn);
  return cmd;
}

}  // namespace mbl::learn
