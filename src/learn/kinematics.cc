#include "learn/kinematics.h"

#include <algorithm>
#include <cmath>

namespace mbl::learn {
namespace {

constexpr double kStraight = 1e-9;  // rad/s below which an arc is a straight line

Vec2 PositionAt(Action a, double t) {
  if (std::abs(a.omega) < kStraight) return {a.v * t, 0};
  const double r = a.v / a.omega, phi = a.omega * t;
  return {r * std::sin(phi), r * (1 - std::cos(phi))};
}

// Time in [0, t_end] of the closest approach to `goal` (distance is unimodal per revolution).
double ClosestTime(Vec2 goal, Action a, double t_end) {
  if (a.v == 0) return 0;
  if (std::abs(a.omega) < kStraight) return std::clamp(goal.x / a.v, 0.0, t_end);
  const double r = a.v / a.omega;
  const Vec2 c{0, r};
  const Vec2 to = goal - c;
  const double d = Norm(to);
  double best_t = 0, best = Norm(goal - PositionAt(a, 0));
  const auto consider = [&](double t) {
    const double dist = Norm(goal - PositionAt(a, t));
    if (dist < best) best = dist, best_t = t;
  };
  consider(t_end);
  if (d > 1e-12) {
    // The closest point of the circle lies on the ray from the centre through the goal:
    // r (sin phi, -cos phi) = |r| to / d.
    const double sgn = r > 0 ? 1.0 : -1.0;
    const double phi0 = std::atan2(sgn * to.x / d, -sgn * to.y / d);
    const double period = 2 * kPi / std::abs(a.omega);
    double t0 = std::fmod(phi0 / a.omega, period);
    if (t0 < 0) t0 += period;
    if (t0 <= t_end) consider(t0);
  }
  return best_t;
}

}  // namespace

Pose2 IntegrateArc(Action a, double t) {
  const Vec2 p = PositionAt(a, t);
  return {p.x, p.y, a.omega * t};
}

double ReachTime(Vec2 goal, Action a, double t_end, double reach) {
  const auto dist = [&](double t) { return Norm(goal - PositionAt(a, t)); };
  // The robot moves at most |v| t_end: farther goals cannot be reached (most of them; no hypot).
  const double bound = std::abs(a.v) * t_end + reach + 1e-9;
  if (goal.x * goal.x + goal.y * goal.y > bound * bound) return -1;
  // Nor can goals farther than reach from the whole line or circle the path lies on.
  if (a.v != 0) {
    if (std::abs(a.omega) < kStraight) {
      if (std::abs(goal.y) > reach + 1e-9) return -1;
    } else {
      const double r = a.v / a.omega, dy = goal.y - r;
      if (std::abs(std::sqrt(goal.x * goal.x + dy * dy) - std::abs(r)) > reach + 1e-9) return -1;
    }
  }
  if (dist(0) <= reach) return 0;
  const double tc = ClosestTime(goal, a, t_end);
  if (dist(tc) > reach) return -1;
  // First crossing of the reach circle before the closest approach: coarse scan, then bisection.
  constexpr int kScan = 16;
  double lo = 0, hi = tc;
  for (int i = 1; i <= kScan; ++i) {
    const double t = tc * i / kScan;
    if (dist(t) <= reach) {
      hi = t;
      break;
    }
    lo = t;
  }
  for (int i = 0; i < 40; ++i) {
    const double mid = 0.5 * (lo + hi);
    (dist(mid) <= reach ? hi : lo) = mid;
  }
  return hi;
}

StepResult Step(const StateGrid& states, const ActionGridDef& actions, Vec2 goal, Action a) {
  return SameMotion(states, actions, goal, a, IntegrateArc(a, actions.duration));
}

StepResult SameMotion(const StateGrid& states, const ActionGridDef& actions, Vec2 goal, Action a, const Pose2& motion) {
  StepResult r;
  const double t_hit = ReachTime(goal, a, actions.duration, states.Def().reach);
  if (t_hit >= 0) {
    r.outcome = Outcome::kReached;
    r.time = t_hit;
    r.next = states.Terminal();
    return r;
  }
  r.motion = motion;
  r.goal = motion.ToLocal(goal);
  r.time = actions.duration;
  r.next = states.StateOf(r.goal);
  // Reached was excluded above, so Terminal() here can only be rounding at the reach circle.
  if (r.next == states.Terminal()) {
    r.outcome = Outcome::kReached;
  } else if (r.next == StateGrid::kOutside) {
    r.outcome = Outcome::kLeft;
  }
  return r;
}

}  // namespace mbl::learn
