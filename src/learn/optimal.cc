#include "learn/optimal.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "learn/kinematics.h"

namespace mbl::learn {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Full-speed left arc (radius V/W) then straight, from the origin heading +x; inf when the
// goal is inside the turning circle.
double ArcStraight(Vec2 g, double v, double w) {
  const double r = v / w;
  const Vec2 to{g.x, g.y - r};
  const double d = Norm(to);
  if (d < r * (1 - 1e-12)) return kInf;
  const double psi = std::atan2(to.y, to.x);
  double beta = std::fmod(psi + kPi / 2 - std::acos(std::min(1.0, r / d)) + 4 * kPi, 2 * kPi);
  if (beta > 2 * kPi - 1e-9) beta = 0;  // straight ahead up to rounding
  return beta / w + std::sqrt(std::max(0.0, d * d - r * r)) / v;
}

Vec2 Rotate(Vec2 p, double a) {
  const double c = std::cos(a), s = std::sin(a);
  return {c * p.x - s * p.y, s * p.x + c * p.y};
}

// Turn on the spot left by alpha in [0, bearing], then arc-straight; minimised over alpha.
double TurnArcStraight(Vec2 g, double v, double w) {
  const double bearing = std::atan2(g.y, g.x);  // in [0, pi] for goals on the left
  const auto cost = [&](double alpha) { return alpha / w + ArcStraight(Rotate(g, -alpha), v, w); };
  constexpr int kSamples = 96;
  double best = cost(bearing), best_alpha = bearing;
  for (int i = 0; i < kSamples; ++i) {
    const double alpha = bearing * i / kSamples;
    const double c = cost(alpha);
    if (c < best) best = c, best_alpha = alpha;
  }
  // Golden-section refinement around the best sample (the cost is smooth there).
  double lo = std::max(0.0, best_alpha - bearing / kSamples), hi = std::min(bearing, best_alpha + bearing / kSamples);
  constexpr double kG = 0.6180339887498949;
  for (int i = 0; i < 40 && hi - lo > 1e-12; ++i) {
    const double a = hi - kG * (hi - lo), b = lo + kG * (hi - lo);
    if (cost(a) < cost(b)) {
      hi = b;
    } else {
      lo = a;
    }
  }
  return std::min(best, cost(0.5 * (lo + hi)));
}

}  // namespace

double TimeOptimalForward(Vec2 goal, double max_speed, double max_turn) {
  if (Norm(goal) == 0) return 0;
  // Mirror goals on the right to the left: the problem is symmetric.
  return TurnArcStraight({goal.x, std::abs(goal.y)}, max_speed, max_turn);
}

double TimeOptimal(Vec2 goal, double max_speed, double max_turn, bool reverse) {
  const double forward = TimeOptimalForward(goal, max_speed, max_turn);
  // Driving backwards to g is driving forwards to -g (the frame turned by pi).
  return reverse ? std::min(forward, TimeOptimalForward({-goal.x, -goal.y}, max_speed, max_turn)) : forward;
}

double TimeOptimalToDisc(Vec2 goal, double radius, double max_speed, double max_turn, bool reverse) {
  if (Norm(goal) <= radius) return 0;
  constexpr int kPoints = 180;
  double best = kInf;
  for (int i = 0; i < kPoints; ++i) {
    const double a = 2 * kPi * i / kPoints;
    best = std::min(best, TimeOptimal({goal.x + radius * std::cos(a), goal.y + radius * std::sin(a)}, max_speed,
                                      max_turn, reverse));
  }
  return best;
}

GridValues ValueIteration(const ProblemDef& def, int samples) {
  const StateGrid states(def.states);
  const ActionGrid actions(def.actions);
  const int ns = states.Count(), na = actions.Count();
  // Sampled model: for each (s, a), the outcomes from samples^2 stratified points of cell s.
  struct Sample {
    int next;     // state, Terminal() or kOutside
    double cost;  // s
  };
  const int k = samples * samples;
  std::vector<Sample> model(static_cast<size_t>(ns) * na * k);
  for (int s = 0; s < ns; ++s) {
    for (int a = 0; a < na; ++a) {
      for (int i = 0; i < k; ++i) {
        const Vec2 g = states.PointIn(s, (i / samples + 0.5) / samples, (i % samples + 0.5) / samples);
        const StepResult r = Step(states, def.actions, g, actions.Get(a));
        const double cost = r.time + (r.outcome == Outcome::kLeft ? def.leave_penalty : 0.0);
        model[(static_cast<size_t>(s) * na + a) * k + i] = {r.next, cost};
      }
    }
  }
  GridValues out;
  // Start from "leave at once" everywhere: values only fall from there (costs are positive).
  out.value.assign(ns + 1, def.actions.duration + def.leave_penalty);
  out.value[ns] = 0;
  out.policy.assign(ns, 0);
  for (out.iterations = 1; out.iterations <= 100000; ++out.iterations) {
    double change = 0;
    for (int s = 0; s < ns; ++s) {
      double best = kInf;
      int best_a = 0;
      for (int a = 0; a < na; ++a) {
        double sum = 0;
        const Sample* m = &model[(static_cast<size_t>(s) * na + a) * k];
        for (int i = 0; i < k; ++i) sum += m[i].cost + (m[i].next >= 0 ? out.value[m[i].next] : 0.0);
        if (sum < best) best = sum, best_a = a;
      }
      best /= k;
      change = std::max(change, std::abs(best - out.value[s]));
      out.value[s] = best;
      out.policy[s] = best_a;
    }
    if (change < 1e-9) break;
  }
  return out;
}

}  // namespace mbl::learn
