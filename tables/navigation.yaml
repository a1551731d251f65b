# Navigation goal-module settings (src/nav/nav_config.h): every angle, step length, speed and
# threshold the navigation monitors, actions, driver and goal-module use. Units are in the key
# names (deg, m, s). Keys left out keep their built-in defaults; unknown keys are an error.

# Camera actions CL / CC / CR and the camera monitors.
camera_side_pan_deg: 60      # CL / CR turn the camera this far left / right
camera_recent_s: 0.6         # CAM_RECENT holds this long after a camera action
camera_side_min_deg: 25      # CAM_LEFT / CAM_RIGHT hold beyond this pan

# Rotations.
small_turn_deg: 20           # RL / RR
large_turn_deg: 50           # RLL / RRR (RL90/RR90 and RL180/RR180 are what they say)

# Steps and moves.
step_length_m: 0.35          # SL / SC / SR step this far ...
step_angle_deg: 35           # ... ahead, or this far to the left / right
max_move_m: 1.2              # MG / MC / MM never set a point further than this
min_move_m: 0.15             # MM / MC / steps give up when less is accessible

# Interim goals.
heading_tolerance_deg: 4     # a heading goal is reached within this
point_tolerance_m: 0.06      # a point goal is reached within this
keep_clearance_m: 0.01       # ... and cancelled once an obstacle is within the robot's radius
                             # plus this of its way (setting it needs the map's 0.03 m clearance)
near_interim_m: 0.20         # NEAR_INTERIM
suspend_time_s: 0.5          # SUSPEND holds still this long

# The end goal (the red can): reached when its base is seen this close, or it looks this wide.
goal_reached_distance_m: 0.45
goal_reached_width_deg: 28
goal_memory_s: 1.5           # a sighting of the goal counts this long

# The cautious driver: rotate to face the point, then drive.
cautious_speed_m_s: 0.35
cautious_turn_deg_s: 160
face_tolerance_deg: 10

# Monitor thresholds.
unknown_fraction: 0.35       # UNKNOWN_*: this fraction of the sector's bins unknown
side_access_m: 0.25          # ACCESS_LEFT / ACCESS_RIGHT
dead_end_length_m: 0.8       # DEAD_END: this much tea-coloured thread ahead
heading_window_s: 3.0        # TURNED_* / STRAIGHT look back this far ...
heading_change_deg: 30       # ... for a change of at least this

# Memory.
correct_drift: true          # match each camera frame against the explorer's grid to correct odometry drift

# Goal-module failure.
stuck_time_s: 20             # stuck: this long commanding motion without leaving ...
stuck_radius_m: 0.15         # ... a circle of this radius
time_limit_s: 900            # timed out (mbl run --time-limit overrides)
