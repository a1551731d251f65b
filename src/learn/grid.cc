#include "learn/grid.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace mbl::learn {

ProblemDef DefaultProblem(const RobotSpec& robot) {
  ProblemDef def;
  def.actions.max_speed = robot.max_speed;
  def.actions.max_turn = robot.max_turn;
  if (robot.camera) {
    const CameraSpec& c = *robot.camera;
    const double regard = c.pan_servo ? (c.pan_max - c.pan_min) + c.hfov : c.hfov;
    def.states.span = std::clamp(regard, DegToRad(10), 2 * kPi);
  }
  return def;
}

void ValidateProblem(const ProblemDef& d, const std::string& where) {
  const auto fail = [&](const std::string& what) { throw InputError({where, 0, 0}, what); };
  const StateGridDef& s = d.states;
  const ActionGridDef& a = d.actions;
  if (s.rings < 1 || s.rings > 200) fail("rings must be 1..200");
  if (s.sectors < 1 || s.sectors > 360) fail("sectors must be 1..360");
  if (!(s.reach > 0) || !(s.horizon > s.reach) || s.horizon > 100) fail("need 0 < reach < horizon <= 100 m");
  if (!(s.span > 0) || s.span > 2 * kPi + 1e-9) fail("span must be in (0, 360] degrees");
  if (!(s.growth > 0) || s.growth > 1000) fail("growth must be in (0, 1000]");
  if (a.speeds < 1 || a.speeds > 101 || a.turns < 1 || a.turns > 101) fail("speeds and turns must be 1..101");
  if (!(a.max_speed > 0) || a.max_speed > 100 || !(a.max_turn > 0) || a.max_turn > 100)
    fail("max_speed and max_turn must be positive");
  if (!(a.duration > 0) || a.duration > 100) fail("duration must be in (0, 100] s");
  if (!(d.leave_penalty >= 0) || d.leave_penalty > 1e6) fail("leave_penalty must be >= 0");
  if (!std::isfinite(d.q_init)) fail("init must be finite");
}

StateGrid::StateGrid(const StateGridDef& def) : def_(def) {
  // Widths w_i = w_0 (1 + k i), k chosen so w_{n-1} = growth * w_0, scaled to fill reach..horizon.
  const int n = def_.rings;
  const double k = n > 1 ? (def_.growth - 1) / (n - 1) : 0.0;
  double total = 0;
  for (int i = 0; i < n; ++i) total += 1 + k * i;
  const double w0 = (def_.horizon - def_.reach) / total;
  edges_.push_back(def_.reach);
  for (int i = 0; i < n; ++i) edges_.push_back(edges_.back() + w0 * (1 + k * i));
  edges_.back() = def_.horizon;
}

int StateGrid::StateOf(Vec2 goal) const {
  const double d = std::sqrt(goal.x * goal.x + goal.y * goal.y);  // not hypot: the learner's hot path
  if (!(d < def_.horizon)) return kOutside;                       // (and a goal that is not a number)
  if (d <= def_.reach) return Terminal();
  const double bearing = std::atan2(goal.y, goal.x);
  const double from = bearing + 0.5 * def_.span;  // 0 at the right edge of the span
  if (from < 0 || from >= def_.span) return kOutside;
  const int sector = std::min(def_.sectors - 1, static_cast<int>(from / def_.span * def_.sectors));
  const int ring = static_cast<int>(std::upper_bound(edges_.begin(), edges_.end(), d) - edges_.begin()) - 1;
  return Index(std::clamp(ring, 0, def_.rings - 1), sector);
}

Vec2 StateGrid::PointIn(int s, double fr, double fa) const {
  const int ring = Ring(s), sector = Sector(s);
  const double r = Inner(ring) + fr * (Outer(ring) - Inner(ring));
  const double a = -0.5 * def_.span + (sector + fa) * def_.span / def_.sectors;
  return {r * std::cos(a), r * std::sin(a)};
}

std::vector<int> StateGrid::Neighbours(int s) const {
  std::vector<int> out;
  const int ring = Ring(s), sector = Sector(s);
  for (int dr = -1; dr <= 1; ++dr) {
    for (int ds = -1; ds <= 1; ++ds) {
      if (dr == 0 && ds == 0) continue;
      const int r = ring + dr, q = sector + ds;
      if (r < 0 || r >= def_.rings || q < 0 || q >= def_.sectors) continue;
      out.push_back(Index(r, q));
    }
  }
  return out;
}

ActionGrid::ActionGrid(const ActionGridDef& def) : def_(def) {}

double ActionGrid::Speed(int iv) const {
  const double lo = def_.reverse ? -def_.max_speed : 0.0;
  if (def_.speeds == 1) return def_.max_speed;
  return lo + (def_.max_speed - lo) * iv / (def_.speeds - 1);
}

double ActionGrid::Turn(int iw) const {
  if (def_.turns == 1) return 0;
  return -def_.max_turn + 2 * def_.max_turn * iw / (def_.turns - 1);
}

int ActionGrid::Nearest(double v, double omega) const {
  int best = 0;
  double best_d = 1e300;
  for (int iv = 0; iv < def_.speeds; ++iv) {
    for (int iw = 0; iw < def_.turns; ++iw) {
      const double dv = (Speed(iv) - v) / def_.max_speed, dw = (Turn(iw) - omega) / def_.max_turn;
      const double d = dv * dv + dw * dw;
      if (d < best_d - 1e-12) {
        best_d = d;
        best = Index(iv, iw);
      }
    }
  }
  return best;
}

std::vector<int> ActionGrid::Neighbours(int a) const {
  std::vector<int> out;
  const int iv = a / def_.turns, iw = a % def_.turns;
  for (int dv = -1; dv <= 1; ++dv) {
    for (int dw = -1; dw <= 1; ++dw) {
      if (dv == 0 && dw == 0) continue;
      const int v = iv + dv, w = iw + dw;
      if (v < 0 || v >= def_.speeds || w < 0 || w >= def_.turns) continue;
      out.push_back(Index(v, w));
    }
  }
  return out;
}

}  // namespace mbl::learn
