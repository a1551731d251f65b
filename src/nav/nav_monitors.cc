#include "nav/nav_monitors.h"

#include "nav/nav_actions.h"

#include <algorithm>
#include <cmath>

namespace mbl {

Sector LeftSector() { return {DegToRad(20), DegToRad(80)}; }
Sector AheadSector() { return {DegToRad(-20), DegToRad(20)}; }
Sector RightSector() { return {DegToRad(-80), DegToRad(-20)}; }

double AccessibleAlong(const SpatialMap& map, double bearing) {
  const int centre = BinOf(bearing);
  int32_t least = map.AccessibleMm()[centre];
  for (int d = -2; d <= 2; ++d) least = std::min(least, map.AccessibleMm()[(centre + d + kBins) % kBins]);
  return least / 1000.0;
}

bool NearingMxGoal(const NavState& state, const NavConfig& config) {
  return state.goal.kind == GoalKind::kPoint && state.goal.action == Id(NavAction::kMX) &&
         Norm(state.goal.point - state.odometry.Position()) < config.near_interim;
}

WayStep NextWayStep(const NavState& state, const SpatialMap& map, const NavConfig& config) {
  WayStep step;
  const std::vector<Vec2>& way = state.explore.Path();
  const Vec2 here = state.odometry.Position();
  for (size_t k = way.size(); k-- > 1;) {
    const double want = Norm(way[k] - here);
    if (want > config.max_move || want < 2 * config.point_tolerance ||
        !state.explore.StraightTraversable(here, way[k])) {
      continue;
    }
    const Vec2 local = state.odometry.ToLocal(way[k]);
    const double bearing = std::atan2(local.y, local.x);
    if (!step.straight) step.straight = way[k], step.straight_bearing = bearing;
    const double accessible = AccessibleAlong(map, bearing);
    if (accessible >= std::min(want, config.min_move)) {
      step.bearing = bearing;
      step.distance = std::min(want, accessible);
      break;
    }
  }
  return step;
}

bool WayGoesOn(const NavState& state, const SpatialMap& map, const NavConfig& config) {
  const std::vector<Vec2>& way = state.explore.Path();
  if (way.empty() || Norm(way.back() - state.odometry.Position()) < 2 * config.min_move) return false;
  const WayStep step = NextWayStep(state, map, config);
  return step.bearing && step.distance > config.near_interim;
}

namespace {

using C = NavContext;
using V = MonitorValues;

// The goal's bearing from the robot (rad) when it was seen recently enough to act on.
bool GoalKnown(const C& c) { return c.state.time - c.state.goal_seen_time <= c.config.goal_memory; }
double GoalBearing(const C& c) { return WrapAngle(c.state.goal_seen_bearing - c.state.odometry.theta); }

bool GoalOn(const C& c, Side side) {
  return GoalKnown(c) && SideOf(GoalBearing(c), c.perception.Map().Config().ahead_half_width) == side;
}

// An area of interest counts only when the robot can actually move into it (MC would do nothing
// otherwise, and the rule would win again and again).
bool Interest(const C& c, Side side) {
  const auto a = c.perception.Map().Interest(side);
  return a && AccessibleAlong(c.perception.Map(), a->bearing) >= c.config.min_move;
}
double InterestSize(const C& c, Side side) {
  const auto a = c.perception.Map().Interest(side);
  return a ? a->size : 0.0;
}

// Seconds the robot has spent near where the area of interest on `side` leads (its point, at most
// 1 m away); a large number when there is none, so "no area" never looks novel.
double InterestVisits(const C& c, Side side) {
  const auto a = c.perception.Map().Interest(side);
  if (!a) return 1e3;
  const double d = std::min(a->distance, 1.0);
  return c.state.visits.Around(c.state.odometry.ToWorld({d * std::cos(a->bearing), d * std::sin(a->bearing)}));
}

bool StepPossible(const C& c, double bearing) {
  return AccessibleAlong(c.perception.Map(), bearing) >= c.config.step_length;
}

// Thread points ahead of the robot (within +-30 deg and 1.5 m) that were passed without any area
// of interest in view: the robot is facing a trail that probably ends in a dead end.
bool DeadEnd(const C& c) {
  const Thread& trail = c.perception.Trail();
  const Pose2& pose = c.state.odometry;
  // Runs every tick over up to 512 points, so branch-free: the frame's cos and sin once, squared
  // distances, and |bearing| <= 30 deg as x >= 0 and x^2 >= cos^2(30 deg) |p|^2.
  const double cs = std::cos(pose.theta), sn = std::sin(pose.theta);
  const double cos30_sq = 0.75;
  int ahead = 0, tea = 0;
  const std::span<const double> xs = trail.StoredX(), ys = trail.StoredY();
  const std::span<const uint8_t> interest = trail.StoredInterest();
  for (size_t i = 0; i < xs.size(); ++i) {  // (counting needs no order)
    const double dx = xs[i] - pose.x, dy = ys[i] - pose.y;
    const double x = cs * dx + sn * dy, y = -sn * dx + cs * dy;
    const double d2 = x * x + y * y;
    const int in = (d2 >= 0.25 * 0.25) & (d2 <= 1.5 * 1.5) & (x >= 0) & (x * x >= cos30_sq * d2);
    ahead += in;
    tea += in & !interest[i];
  }
  const double tea_length = 0.05 * tea;  // m, the thread's point spacing
  return ahead >= 4 && tea * 10 >= ahead * 7 && tea_length + 0.2 >= c.config.dead_end_length * 0.5;
}

double Psd(const C& c, const char* name) {
  const auto& psds = c.perception.Spec().psds;
  for (size_t i = 0; i < psds.size() && i < c.data.psd.size(); ++i) {
    if (psds[i].name == name) {
      const double d = c.data.psd[i].distance;
      return std::isfinite(d) ? d * 1000.0 : psds[i].max_range * 1000.0;
    }
  }
  return 0;
}

MonitorRegistry<C> MakeNavigationMonitors() {
  MonitorRegistry<C> r;
  const auto add = [&r](const char* name, const char* description, auto fn) {
    r.Add(MonitorInfo{name, MonitorKind::kBool, description, "", {}},
          [fn](const C& c, const V&) { return fn(c) ? 1.0 : 0.0; });
  };
  const auto scalar = [&r](const char* name, const char* unit, const char* description, auto fn) {
    r.Add(MonitorInfo{name, MonitorKind::kScalar, description, unit, {}},
          [fn](const C& c, const V&) { return static_cast<double>(fn(c)); });
  };

  add("PURSUING", "Pursuing an interim goal (moving or turning)", [](const C& c) { return c.state.Pursuing(); });
  add("SUSPENDED", "Motion is suspended (SUSPEND)", [](const C& c) { return c.state.Suspended(); });
  add("GOAL_LEFT", "The goal is visible on the left", [](const C& c) { return GoalOn(c, Side::kLeft); });
  add("GOAL_AHEAD", "The goal is visible straight ahead", [](const C& c) { return GoalOn(c, Side::kAhead); });
  add("GOAL_RIGHT", "The goal is visible on the right", [](const C& c) { return GoalOn(c, Side::kRight); });
  add("GOAL_PATH", "There is a direct path towards the goal", [](const C& c) {
    // Only with the goal's base in view: walls are lower than the goal, so its top can show
    // over a wall that blocks the way (and then its distance is unknown).
    if (!GoalKnown(c) || c.state.goal_seen_distance <= 0) return false;
    const double along = AccessibleAlong(c.perception.Map(), GoalBearing(c));
    const double needed = std::min(c.state.goal_seen_distance - c.config.goal_reached_distance, 0.6);
    return along >= std::max(needed, c.config.min_move);  // what MG needs to move at all
  });
  add("GOAL_REACHED", "The goal has been reached", [](const C& c) { return c.state.end_goal_reached; });
  add("AOI_LEFT", "There is an area of interest to the left", [](const C& c) { return Interest(c, Side::kLeft); });
  add("AOI_AHEAD", "There is an area of interest directly ahead", [](const C& c) { return Interest(c, Side::kAhead); });
  add("AOI_RIGHT", "There is an area of interest to the right", [](const C& c) { return Interest(c, Side::kRight); });
  add("UNKNOWN_LEFT", "There is not enough data from the left",
      [](const C& c) { return c.perception.Map().UnknownFraction(LeftSector()) >= c.config.unknown_fraction; });
  add("UNKNOWN_AHEAD", "There is not enough data in the forward direction",
      [](const C& c) { return c.perception.Map().UnknownFraction(AheadSector()) >= c.config.unknown_fraction; });
  add("UNKNOWN_RIGHT", "There is not enough data from the right",
      [](const C& c) { return c.perception.Map().UnknownFraction(RightSector()) >= c.config.unknown_fraction; });
  add("STEP_LEFT", "A short step forward and left is possible",
      [](const C& c) { return StepPossible(c, c.config.step_angle); });
  add("STEP_AHEAD", "A short step forward is possible", [](const C& c) { return StepPossible(c, 0); });
  add("STEP_RIGHT", "A short step forward and right is possible",
      [](const C& c) { return StepPossible(c, -c.config.step_angle); });
  add("CANCELLED", "The point interim goal was cancelled (no longer accessible)",
      [](const C& c) { return c.state.cancelled; });
  add("CAM_LEFT", "The camera is pointing to the left",
      [](const C& c) { return c.data.camera_pan >= c.config.camera_side_min; });
  add("CAM_AHEAD", "The camera is aimed forward",
      [](const C& c) { return std::abs(c.data.camera_pan) < c.config.camera_side_min; });
  add("CAM_RIGHT", "The camera is aimed to the right",
      [](const C& c) { return c.data.camera_pan <= -c.config.camera_side_min; });
  add("CAM_RECENT", "The camera has been turned very recently",
      [](const C& c) { return c.state.time - c.state.camera_command_time < c.config.camera_recent; });
  // A late frame taken in the last moment of a motion is as good as one after it (perception
  // moves what it saw to the pose of now), so a motion's end waits as long as it would with
  // frames that arrive at once; a new pan still needs a frame taken after it settled.
  add("STALE_VIEW", "No camera frame has been processed since the robot last moved or turned the camera",
      [](const C& c) {
        return c.state.last_frame_time <
               std::max(c.state.motion_end_time - c.state.frame_latency, c.state.camera_settle_time);
      });
  add("PREV_FL", "Previous interim goal was: turn to the area of interest on the left",
      [](const C& c) { return c.state.previous_goal == Id(NavAction::kFL); });
  add("PREV_MC", "Previous interim goal was: move to the central area of interest",
      [](const C& c) { return c.state.previous_goal == Id(NavAction::kMC); });
  add("PREV_FR", "Previous interim goal was: turn to the area of interest on the right",
      [](const C& c) { return c.state.previous_goal == Id(NavAction::kFR); });
  add("PREV_MX", "Previous interim goal was: along the remembered map's way to the unexplored",
      [](const C& c) { return c.state.previous_goal == Id(NavAction::kMX); });
  add("PREV_MG", "Previous interim goal was: proceed to the end goal",
      [](const C& c) { return c.state.previous_goal == Id(NavAction::kMG); });
  add("PREV_ROT_LEFT", "Previous movement goal was a left rotation",
      [](const C& c) { return c.state.previous_rotation > 0; });
  add("PREV_ROT_RIGHT", "Previous movement goal was a right rotation",
      [](const C& c) { return c.state.previous_rotation < 0; });
  add("NEAR_INTERIM", "We are very close to the interim goal", [](const C& c) {
    return c.state.goal.kind == GoalKind::kPoint &&
           Norm(c.state.goal.point - c.state.odometry.Position()) < c.config.near_interim;
  });
  add("DEAD_END", "We are facing a trail which is a probable dead end", DeadEnd);
  add("ACCESS_LEFT", "There is some accessibility directly to the left",
      [](const C& c) { return AccessibleAlong(c.perception.Map(), kPi / 2) >= c.config.side_access; });
  add("ACCESS_RIGHT", "There is some accessibility directly to the right",
      [](const C& c) { return AccessibleAlong(c.perception.Map(), -kPi / 2) >= c.config.side_access; });
  add("TURNED_LEFT", "In the recent past our heading changed to the left",
      [](const C& c) { return c.state.heading_change >= c.config.heading_change; });
  add("STRAIGHT", "In the recent past our heading did not change",
      [](const C& c) { return std::abs(c.state.heading_change) < c.config.heading_change; });
  add("TURNED_RIGHT", "In the recent past our heading changed to the right",
      [](const C& c) { return c.state.heading_change <= -c.config.heading_change; });
  add("GOAL_KNOWN", "The goal was seen recently", GoalKnown);
  add("NOVEL_LEFT", "The area of interest on the left leads where we have hardly been",
      [](const C& c) { return InterestVisits(c, Side::kLeft) < c.config.novel_visit; });
  add("NOVEL_AHEAD", "The area of interest ahead leads where we have hardly been",
      [](const C& c) { return InterestVisits(c, Side::kAhead) < c.config.novel_visit; });
  add("NOVEL_RIGHT", "The area of interest on the right leads where we have hardly been",
      [](const C& c) { return InterestVisits(c, Side::kRight) < c.config.novel_visit; });
  add("NO_EFFECT", "The action chosen on the previous tick could do nothing (e.g. MM with nothing accessible)",
      [](const C& c) { return c.state.no_effect; });
  add("LINGERING", "We have not left a small circle for a while (turning on the spot, dithering)", [](const C& c) {
    return c.state.positions.StayedWithin(c.state.time, c.config.linger_window, c.state.odometry.Position(),
                                          c.config.linger_radius);
  });

  // (Only the rule that chains MX points reads it, and only while nearing one: checking the
  // way's straight legs is too dear for every tick.)
  add("WAY_ON", "Nearing an MX point, the remembered map's way goes on well past here, open ahead",
      [](const C& c) { return NearingMxGoal(c.state, c.config) && WayGoesOn(c.state, c.perception.Map(), c.config); });
  add("FRONTIER_KNOWN",
      "The remembered map shows a way to an unexplored place, or with none left to where the robot has not been "
      "(planned while not pursuing or nearing an MX point)",
      [](const C& c) { return !c.state.explore.Path().empty(); });

  scalar("FRONTIER_DISTANCE", "mm", "Length of the way FRONTIER_KNOWN found on the remembered map (0: none)",
         [](const C& c) { return c.state.explore.PathLength() * 1000.0; });
  scalar("GOAL_BEARING", "deg", "Bearing of the goal, anticlockwise from ahead (0 when unknown)",
         [](const C& c) { return GoalKnown(c) ? RadToDeg(GoalBearing(c)) : 0.0; });
  scalar("GOAL_DISTANCE", "mm", "Distance to the goal's base (0 when unknown)",
         [](const C& c) { return GoalKnown(c) ? c.state.goal_seen_distance * 1000.0 : 0.0; });
  scalar("PSD_FRONT", "mm", "Front PSD distance (its range when nothing is seen)",
         [](const C& c) { return Psd(c, "PSD_FRONT"); });
  scalar("PSD_LEFT", "mm", "Left PSD distance", [](const C& c) { return Psd(c, "PSD_LEFT"); });
  scalar("PSD_RIGHT", "mm", "Right PSD distance", [](const C& c) { return Psd(c, "PSD_RIGHT"); });
  scalar("AOI_LEFT_SIZE", "deg", "Angular size of the largest area of interest on the left",
         [](const C& c) { return InterestSize(c, Side::kLeft); });
  scalar("AOI_AHEAD_SIZE", "deg", "Angular size of the area of interest ahead",
         [](const C& c) { return InterestSize(c, Side::kAhead); });
  scalar("AOI_RIGHT_SIZE", "deg", "Angular size of the largest area of interest on the right",
         [](const C& c) { return InterestSize(c, Side::kRight); });
  scalar("AOI_LEFT_VISITS", "s", "Time spent near where the area of interest on the left leads (1000: none)",
         [](const C& c) { return InterestVisits(c, Side::kLeft); });
  scalar("AOI_AHEAD_VISITS", "s", "Time spent near where the area of interest ahead leads (1000: none)",
         [](const C& c) { return InterestVisits(c, Side::kAhead); });
  scalar("AOI_RIGHT_VISITS", "s", "Time spent near where the area of interest on the right leads (1000: none)",
         [](const C& c) { return InterestVisits(c, Side::kRight); });
  scalar("ACCESS_AHEAD", "mm", "Accessible distance straight ahead",
         [](const C& c) { return AccessibleAlong(c.perception.Map(), 0) * 1000.0; });
  scalar("FRAME_AGE", "s", "Time since the newest processed camera frame was taken", [](const C& c) {
    return std::isfinite(c.state.last_frame_time) ? c.state.time - c.state.last_frame_time : 1e3;
  });
  scalar("PURSUIT_TIME", "s", "Time since the current interim goal was set (0 when none)",
         [](const C& c) { return c.state.Pursuing() ? c.state.time - c.state.goal.set_time : 0.0; });
  scalar("TRAIL_NO_AOI", "m", "Length of the recent path along which no area of interest was visible",
         [](const C& c) { return c.perception.Trail().LengthWithoutInterest(); });
  scalar("CAM_PAN", "deg", "Camera pan angle, anticlockwise positive",
         [](const C& c) { return RadToDeg(c.data.camera_pan); });
  return r;
}

}  // namespace

const MonitorRegistry<NavContext>& NavigationMonitors() {
  static const MonitorRegistry<NavContext> registry = MakeNavigationMonitors();
  return registry;
}

}  // namespace mbl
