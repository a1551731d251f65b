#include "nav/nav_actions.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>

#include "nav/nav_monitors.h"

namespace mbl {
namespace {

void SetGoal(NavState& s, InterimGoal goal, int rotation) {
  goal.set_time = s.time;
  s.goal = goal;
  s.cancelled = false;
  s.previous_goal = goal.action;
  s.previous_rotation = rotation;
  s.motion_decision_time = s.time;
}

bool Turn(NavState& s, double delta, NavAction action) {
  InterimGoal g;
  g.kind = GoalKind::kHeading;
  g.heading = WrapAngle(s.odometry.theta + delta);
  g.action = Id(action);
  SetGoal(s, g, delta > 0 ? 1 : -1);
  return true;
}

// A point goal `distance` along robot-frame `bearing`.
bool MoveTo(NavState& s, double bearing, double distance, NavAction action, double speed = 1) {
  InterimGoal g;
  g.kind = GoalKind::kPoint;
  g.point = s.odometry.ToWorld({distance * std::cos(bearing), distance * std::sin(bearing)});
  g.action = Id(action);
  g.speed = speed;
  SetGoal(s, g, 0);
  return true;
}

bool Camera(NavState& s, const Perception& p, double pan) {
  const CameraSpec* cam = p.Spec().camera ? &*p.Spec().camera : nullptr;
  if (!cam || !cam->pan_servo) return false;
  pan = std::clamp(pan, cam->pan_min, cam->pan_max);
  const double travel = std::abs(pan - s.camera_target);
  s.camera_target = pan;
  s.camera_command_time = s.time;
  s.camera_settle_time = std::max(s.camera_settle_time, s.time + travel / std::max(cam->pan_speed, 1e-3));
  return true;
}

bool Face(NavState& s, const Perception& p, Side side, NavAction action) {
  const auto area = p.Map().Interest(side);
  if (!area) return false;
  return Turn(s, area->bearing, action);
}

// Move along `bearing` as far as is accessible, up to `wanted`; false when not even min_move.
bool MoveAlong(NavState& s, const Perception& p, const NavConfig& c, double bearing, double wanted, NavAction action,
               double speed = 1) {
  const double along = AccessibleAlong(p.Map(), bearing);
  const double distance = std::min(wanted, along);
  if (distance < c.min_move) return false;
  return MoveTo(s, bearing, distance, action, speed);
}

constexpr double kMxSideStep = DegToRad(30);  // rad: how far off the way MX may step aside

// MX: along the remembered map's way to the nearest frontier (with none left, to the nearest
// sweep cell). Of the way's points within max_move that the map shows in a straight line, the
// farthest that the radial map lets the robot go towards (at least min_move, or all the way to
// a nearer point; points that would count as reached at once are skipped): hugging a wall, the
// robot may not go straight along it but can angle back to the middle. When the radial map
// allows none of them, the nearest direction it allows within kMxSideStep of the way, else face
// the way first (the camera will look); when already facing it, the way's first leg is avoided
// (the next plan goes round it, or to another frontier). With no straight leg at all the
// frontier is given up, so the next plan picks another. At the way's end the robot turns to face
// the frontier; if it is still there when faced, the sensors cannot see it from here and it is
// given up. Chosen while still pursuing an MX point (WAY_ON), it only sets the next point
// along the way: the robot drives on instead of stopping at every point.
bool Explore(NavState& s, const Perception& p, const NavConfig& c) {
  const std::vector<Vec2>& path = s.explore.Path();
  if (path.empty()) return false;
  // Still on the way to the last point: only a point further along, never a turn or a stop.
  if (s.Pursuing() && !WayGoesOn(s, p.Map(), c)) return false;
  const Vec2 here = s.odometry.Position();
  const auto bearing_to = [&](Vec2 q) {
    const Vec2 local = s.odometry.ToLocal(q);
    return std::atan2(local.y, local.x);
  };
  if (Norm(path.back() - here) < c.min_move) {  // there, and the frontier did not go away
    const double bearing = bearing_to(s.explore.PathFrontier());
    if (std::abs(bearing) > c.face_tolerance) return Turn(s, bearing, NavAction::kMX);
    s.explore.GiveUp(s.explore.PathFrontier());
    return false;
  }
  const WayStep step = NextWayStep(s, p.Map(), c);
  if (step.bearing) return MoveTo(s, *step.bearing, step.distance, NavAction::kMX);
  // The way runs a cell off a corridor's middle, too near a wall for the radial map: go the
  // nearest way it allows, if close to the way's (the next plan starts from nearer the middle).
  if (step.straight) {
    if (const auto q = p.Map().NearestAccessiblePoint(step.straight_bearing, c.min_move)) {
      const double bearing = std::atan2(q->y, q->x);
      if (std::abs(WrapAngle(bearing - step.straight_bearing)) <= kMxSideStep) {
        return MoveTo(s, bearing, std::min(Norm(*q), Norm(*step.straight - here)), NavAction::kMX);
      }
    }
  }
  const double bearing = step.straight ? step.straight_bearing : bearing_to(path[1]);
  if (std::abs(bearing) > c.face_tolerance) return Turn(s, bearing, NavAction::kMX);
  if (step.straight) {
    // Blocked here although the grid shows the way open: the way, not the frontier, is at fault
    // (a near frontier given up here may be an opening just round a corner).
    s.explore.Avoid(here, *step.straight);
    return false;
  }
  s.explore.GiveUp(s.explore.PathFrontier());
  return false;
}

// MC: the centremost area of interest that is accessible (as the AOI_* monitors judge it).
bool MoveToCentre(NavState& s, const Perception& p, const NavConfig& c) {
  std::optional<AreaOfInterest> best;
  for (Side side : {Side::kAhead, Side::kLeft, Side::kRight}) {
    const auto a = p.Map().Interest(side);
    if (!a || AccessibleAlong(p.Map(), a->bearing) < c.min_move) continue;
    if (!best || std::abs(a->bearing) < std::abs(best->bearing)) best = a;
  }
  if (!best) return false;
  return MoveAlong(s, p, c, best->bearing, std::min(best->distance, c.max_move), NavAction::kMC);
}

bool MoveToGoal(NavState& s, const Perception& p, const NavConfig& c) {
  if (s.time - s.goal_seen_time > c.goal_memory) return false;
  const double bearing = WrapAngle(s.goal_seen_bearing - s.odometry.theta);
  if (std::abs(bearing) > c.face_tolerance * 2) return Turn(s, bearing, NavAction::kMG);
  // Stop short of the goal: reaching it is seeing it close, not touching it.
  const double wanted = s.goal_seen_distance > 0
                            ? std::max(s.goal_seen_distance - 0.6 * c.goal_reached_distance, c.min_move)
                            : c.max_move;
  return MoveAlong(s, p, c, bearing, std::min(wanted, c.max_move), NavAction::kMG, 0.8);
}

// MM and LEARN: a random accessible place among the bins that allow at least min_move (LEARN
// keeps to the camera's field of view, where the learner's states are). MM draws a bin with
// probability falling with the time already spent where it leads (1 / (1 + seconds)), so the
// random move of last resort still prefers the unexplored; LEARN draws uniformly.
bool MoveAtRandom(NavState& s, const Perception& p, const NavConfig& c, Rng& rng, NavAction action) {
  const bool learn = action == NavAction::kLearn;
  const double half_fov = p.Spec().camera ? p.Spec().camera->hfov / 2 : kPi;
  int candidates[kBins];
  double cumulative[kBins];
  int n = 0;
  double total = 0;
  for (int bin = 0; bin < kBins; ++bin) {
    if (learn && std::abs(BearingOf(bin)) > half_fov) continue;
    const int32_t access = p.Map().AccessibleMm()[bin];
    if (access < c.min_move * 1000 + 50) continue;
    double weight = 1;
    if (!learn) {
      const double d = std::min(access / 1000.0, c.max_move);
      const double bearing = BearingOf(bin);
      weight = 1 / (1 + s.visits.Around(s.odometry.ToWorld({d * std::cos(bearing), d * std::sin(bearing)})));
    }
    total += weight;
    candidates[n] = bin;
    cumulative[n++] = total;
  }
  if (n == 0) return false;
  const double draw = rng.Uniform01() * total;
  const int pick = static_cast<int>(std::upper_bound(cumulative, cumulative + n, draw) - cumulative);
  const int bin = candidates[std::min(pick, n - 1)];
  const double far = std::min(p.Map().AccessibleMm()[bin] / 1000.0, c.max_move);
  const double distance = c.min_move + rng.Uniform01() * (far - c.min_move);
  return MoveTo(s, BearingOf(bin), distance, action);
}

using Execute = bool (*)(const ActionContext&);

struct Registered {
  NavAction id;
  const char* name;
  const char* description;
  bool motion;  // false for camera / suspend / continue actions (not "pursuing")
  Execute execute;
};

// The registry, in NavAction order (checked when the ActionSet is built).
constexpr std::array<Registered, kNavActionCount> kActions = {{
    {NavAction::kMG, "MG", "Move towards the end goal", true,
     [](const ActionContext& x) { return MoveToGoal(x.state, x.perception, x.config); }},
    {NavAction::kCL, "CL", "Turn the camera to the left", false,
     [](const ActionContext& x) { return Camera(x.state, x.perception, x.config.camera_side_pan); }},
    {NavAction::kCC, "CC", "Turn the camera directly forward", false,
     [](const ActionContext& x) { return Camera(x.state, x.perception, 0); }},
    {NavAction::kCR, "CR", "Turn the camera to the right", false,
     [](const ActionContext& x) { return Camera(x.state, x.perception, -x.config.camera_side_pan); }},
    {NavAction::kRL180, "RL180", "Turn around, anticlockwise", true,
     [](const ActionContext& x) { return Turn(x.state, kPi - 1e-6, NavAction::kRL180); }},
    {NavAction::kRL90, "RL90", "Turn 90 degrees to the left", true,
     [](const ActionContext& x) { return Turn(x.state, kPi / 2, NavAction::kRL90); }},
    {NavAction::kRLL, "RLL", "Large rotation to the left", true,
     [](const ActionContext& x) { return Turn(x.state, x.config.large_turn, NavAction::kRLL); }},
    {NavAction::kRL, "RL", "Small rotation to the left", true,
     [](const ActionContext& x) { return Turn(x.state, x.config.small_turn, NavAction::kRL); }},
    {NavAction::kRR, "RR", "Small rotation to the right", true,
     [](const ActionContext& x) { return Turn(x.state, -x.config.small_turn, NavAction::kRR); }},
    {NavAction::kRRR, "RRR", "Large rotation to the right", true,
     [](const ActionContext& x) { return Turn(x.state, -x.config.large_turn, NavAction::kRRR); }},
    {NavAction::kRR90, "RR90", "Turn 90 degrees to the right", true,
     [](const ActionContext& x) { return Turn(x.state, -kPi / 2, NavAction::kRR90); }},
    {NavAction::kRR180, "RR180", "Turn around, clockwise", true,
     [](const ActionContext& x) { return Turn(x.state, -(kPi - 1e-6), NavAction::kRR180); }},
    {NavAction::kFL, "FL", "Rotate to face the area of interest on the left", true,
     [](const ActionContext& x) { return Face(x.state, x.perception, Side::kLeft, NavAction::kFL); }},
    {NavAction::kMC, "MC", "Move to the centremost area of interest", true,
     [](const ActionContext& x) { return MoveToCentre(x.state, x.perception, x.config); }},
    {NavAction::kFR, "FR", "Rotate to face the area of interest on the right", true,
     [](const ActionContext& x) { return Face(x.state, x.perception, Side::kRight, NavAction::kFR); }},
    {NavAction::kSL, "SL", "A small step forward and to the left", true,
     [](const ActionContext& x) {
       return MoveAlong(x.state, x.perception, x.config, x.config.step_angle, x.config.step_length, NavAction::kSL);
     }},
    {NavAction::kSC, "SC", "A small step directly forward", true,
     [](const ActionContext& x) {
       return MoveAlong(x.state, x.perception, x.config, 0, x.config.step_length, NavAction::kSC);
     }},
    {NavAction::kSR, "SR", "A small step forward and to the right", true,
     [](const ActionContext& x) {
       return MoveAlong(x.state, x.perception, x.config, -x.config.step_angle, x.config.step_length, NavAction::kSR);
     }},
    {NavAction::kMM, "MM", "Pick a random accessible location", true,
     [](const ActionContext& x) { return MoveAtRandom(x.state, x.perception, x.config, x.rng, NavAction::kMM); }},
    {NavAction::kMX, "MX", "Move along the remembered map towards the nearest unexplored place", true,
     [](const ActionContext& x) { return Explore(x.state, x.perception, x.config); }},
    {NavAction::kStop, "STOP", "Stop motion and other actions", true,
     [](const ActionContext& x) {
       EndMotionGoal(x.state);
       x.state.suspend_until = -std::numeric_limits<double>::infinity();
       return true;
     }},
    {NavAction::kSuspend, "SUSPEND", "Suspend motion", false,
     [](const ActionContext& x) {
       x.state.suspend_until = x.state.time + x.config.suspend_time;
       return true;
     }},
    {NavAction::kLearn, "LEARN", "Select a random learning goal; set the highest learning rate", true,
     [](const ActionContext& x) { return MoveAtRandom(x.state, x.perception, x.config, x.rng, NavAction::kLearn); }},
    {NavAction::kContinue, "-", "Continue", false, [](const ActionContext&) { return true; }},
}};

ActionSet MakeActionSet() {
  ActionSet set;
  for (const Registered& a : kActions) {
    if (set.Add({a.name, a.description, a.motion}) != Id(a.id)) throw std::logic_error("nav actions out of order");
  }
  return set;
}

}  // namespace

const ActionSet& NavigationActions() {
  static const ActionSet actions = MakeActionSet();
  return actions;
}

std::string_view ActionName(int id) {
  return id >= 0 && id < kNavActionCount ? std::string_view(kActions[static_cast<size_t>(id)].name)
                                         : std::string_view();
}

void EndMotionGoal(NavState& state) {
  state.goal.kind = GoalKind::kNone;
  state.motion_end_time = state.time;
}

bool ExecuteAction(int id, const ActionContext& context) {
  if (id < 0 || id >= kNavActionCount) return false;
  return kActions[static_cast<size_t>(id)].execute(context);
}

}  // namespace mbl
