#pragma once
// NavConfig: every angle, step length, speed and threshold of the navigation goal-module, with
// defaults; tables/navigation.yaml documents and overrides them (degrees and metres there).
#include <string>

#include "robot/geometry.h"

namespace mbl {

struct NavConfig {
  // Camera actions (CL, CC, CR) and monitors.
  double camera_side_pan = DegToRad(60);  ///< rad, CL/CR pan angle
  double camera_recent = 0.6;             ///< s, CAM_RECENT holds this long after a camera action
  double camera_side_min = DegToRad(25);  ///< rad, |pan| beyond which CAM_LEFT/CAM_RIGHT hold
  // Rotations.
  double small_turn = DegToRad(20);  ///< rad, RL/RR
  double large_turn = DegToRad(50);  ///< rad, RLL/RRR
  // Steps and moves.
  double step_length = 0.35;         ///< m, SL/SC/SR
  double step_angle = DegToRad(35);  ///< rad, SL/SR bearing
  double max_move = 1.2;             ///< m, furthest point goal of MG/MC/MM
  double min_move = 0.15;            ///< m, MM/MC ignore closer points
  // Interim goals.
  double heading_tolerance = DegToRad(4);  ///< rad, a heading goal is reached within this
  double point_tolerance = 0.06;           ///< m, a point goal is reached within this
  double keep_clearance = 0.01;            ///< m, a point goal is cancelled when an obstacle comes
                                           ///< within the robot's radius plus this of its way
  double near_interim = 0.20;              ///< m, NEAR_INTERIM holds within this of a point goal
  double suspend_time = 0.5;               ///< s, SUSPEND holds still this long
  // The end goal.
  double goal_reached_distance = 0.45;       ///< m, GOAL_REACHED: the goal's base is seen this close
  double goal_reached_width = DegToRad(28);  ///< rad, ... or it looks at least this wide
  double goal_memory = 1.5;                  ///< s, a goal sighting counts this long for MG
  // Cautious driver.
  double cautious_speed = 0.25;          ///< m/s
  double cautious_turn = DegToRad(120);  ///< rad/s
  double face_tolerance = DegToRad(10);  ///< rad, drive only when facing the point this well
  // Monitor thresholds.
  double unknown_fraction = 0.35;        ///< UNKNOWN_*: fraction of unknown bins in the sector
  double side_access = 0.25;             ///< m, ACCESS_LEFT/RIGHT: accessible this far at +-90 deg
  double dead_end_length = 0.8;          ///< m of thread without interest ahead: DEAD_END
  double heading_window = 3.0;           ///< s, TURNED_*/STRAIGHT look back this far
  double heading_change = DegToRad(30);  ///< rad, TURNED_LEFT/RIGHT beyond this change
  double novel_visit = 3.0;              ///< s, NOVEL_*: less time than this spent near the area
  double linger_window = 12.0;           ///< s, LINGERING looks back this far ...
  double linger_radius = 0.25;           ///< m, ... for a robot that never left this radius
  // Memory.
  bool correct_drift = true;  ///< match each frame against the explorer's grid to correct odometry (Localizer)
  // Goal-module.
  double stuck_time = 20;      ///< s without progress while commanding motion: stuck
  double stuck_radius = 0.15;  ///< m, "progress" is leaving this radius
  double time_limit = 900;     ///< s, timed out after this
};

/// Reads a YAML config (keys as in tables/navigation.yaml, degrees and metres); keys not given
/// keep their defaults. InputError with file:line for unknown keys and bad numbers.
NavConfig LoadNavConfig(const std::string& path);
NavConfig ParseNavConfig(const std::string& text, const std::string& filename);

}  // namespace mbl
