#pragma once
// The navigation monitors (dissertation 2.4.3): small, visually checkable functions of the
// robot's own perception and the goal-module's memory. `mbl monitors` lists them.
#include <optional>

#include "core/monitor.h"
#include "nav/nav_config.h"
#include "nav/nav_state.h"
#include "perception/perception.h"

namespace mbl {

/// What a navigation monitor reads each tick.
struct NavContext {
  const Perception& perception;
  const SensorData& data;
  const NavState& state;
  const NavConfig& config;
};

const MonitorRegistry<NavContext>& NavigationMonitors();

/// Robot-frame sectors the left / ahead / right monitors look at.
Sector LeftSector();
Sector AheadSector();
Sector RightSector();

/// Accessible distance (m) along a bearing: the least of the bins within +-2 degrees.
double AccessibleAlong(const SpatialMap& map, double bearing);

/// The robot is within near_interim of an MX point goal: the goal-module plans the remembered
/// map's way again, so that MX can set the next point before the robot stops at this one.
bool NearingMxGoal(const NavState& state, const NavConfig& config);

/// MX's next step along the remembered map's way (as last planned). Of the way's points within
/// max_move that the grid shows in a straight line from the robot (`straight`: the farthest of
/// them, nullopt when none), the farthest that the radial map lets the robot go towards, at
/// least min_move or all the way to a nearer point (`bearing`, robot frame, and `distance`;
/// nullopt when it allows none). Points within 2 point_tolerance, reached at once, are skipped.
struct WayStep {
  std::optional<Vec2> straight;
  double straight_bearing = 0;
  std::optional<double> bearing;
  double distance = 0;
};
WayStep NextWayStep(const NavState& state, const SpatialMap& map, const NavConfig& config);
/// WAY_ON: the way goes on well past here (it ends more than 2 min_move off) and its next step
/// is open and longer than near_interim, so MX can set a point beyond the one being neared.
bool WayGoesOn(const NavState& state, const SpatialMap& map, const NavConfig& config);

}  // namespace mbl
