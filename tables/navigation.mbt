# navigation.mbt: the navigation goal-module's behaviour table (application A1, dissertation
# 2.4 and 3.1): find the red goal in a maze never seen before.
#   ACTION LEVEL WEIGHT SUPPORT... ; comment
# Levels: 150 hold for fresh data, 120 no dithering, 100 camera control, 80 the way to the goal,
# 50 areas of interest and the remembered map, 0 back-up rules. `mbl monitors` / `mbl actions` list the vocabulary; the settings behind the
# actions (angles, steps, speeds) are in navigation.yaml.

# --- Level 150: never decide on a stale view -------------------------------------------------
- 150 1 STALE_VIEW !PURSUING ; wait for a camera frame taken after the last motion or camera turn

# --- Level 100: camera control ----------------------------------------------------------------
CL 100 5 !PURSUING CAM_AHEAD UNKNOWN_LEFT !CAM_RECENT !GOAL_PATH ; not enough data on the left: look there
CR 100 5 !PURSUING CAM_AHEAD UNKNOWN_RIGHT !CAM_RECENT !GOAL_PATH ; not enough data on the right: look there
CC 100 5 !PURSUING CAM_LEFT UNKNOWN_RIGHT !CAM_RECENT ; looked left, the right is still unknown: back to the centre first
CC 100 5 !PURSUING CAM_RIGHT UNKNOWN_LEFT !CAM_RECENT ; looked right, the left is still unknown: back to the centre first
CC 100 5 !PURSUING CAM_LEFT !UNKNOWN_LEFT !CAM_RECENT ; the left is known now: look ahead again
CC 100 5 !PURSUING CAM_RIGHT !UNKNOWN_RIGHT !CAM_RECENT ; the right is known now: look ahead again
CC 100 5 PURSUING !CAM_AHEAD !CAM_RECENT ; moving: look where we are going
CC 100 5 GOAL_PATH !CAM_AHEAD !CAM_RECENT ; the way to the goal is free: keep the camera on the way ahead

# --- Level 120: never dither ------------------------------------------------------------------
MC 120 4 LINGERING AOI_AHEAD !PURSUING !NO_EFFECT ; we have not left this spot for a while: take the opening ahead
MM 120 2 LINGERING !PURSUING !NO_EFFECT ; we have not left this spot for a while: go anywhere accessible
RLL 120 1 LINGERING NO_EFFECT !PURSUING ; lingering with nowhere to go: turn to see more
RRR 120 1 LINGERING NO_EFFECT !PURSUING ; lingering with nowhere to go: turn to see more

# --- Level 80: the goal ----------------------------------------------------------------------
MG 80 20 GOAL_KNOWN GOAL_PATH !PURSUING ; the goal is in sight and the way is free: go to it
MG 80 20 GOAL_KNOWN GOAL_PATH PURSUING !PREV_MG ; the goal came into sight while exploring: go to it

# --- Level 50: areas of interest, the goal when it is blocked -------------------------------
# Weights fall with the time already spent where an opening leads (AOI_*_VISITS, s): the robot
# prefers corridors it has not explored. A goal that shows over a wall only turns the robot a
# little: edging towards it would trap the robot under it (the way round is what it must find).
MC 50 =AOI_AHEAD_VISITS:20@0,2@12 AOI_AHEAD !PURSUING !DEAD_END ; an opening ahead: go into it
MC 50 10 AOI_AHEAD NOVEL_AHEAD !PURSUING PREV_FL ; faced the opening on the left: now go into it
MC 50 10 AOI_AHEAD NOVEL_AHEAD !PURSUING PREV_FR ; faced the opening on the right: now go into it
MC 50 4 AOI_AHEAD !PURSUING STRAIGHT !DEAD_END ; keep following the corridor
FL 50 =AOI_LEFT_VISITS:14@0,1@12 AOI_LEFT !PURSUING !PREV_FL !PREV_FR ; an opening on the left: face it
FR 50 =AOI_RIGHT_VISITS:14@0,1@12 AOI_RIGHT !PURSUING !PREV_FL !PREV_FR ; an opening on the right: face it
FL 50 2 AOI_LEFT !AOI_AHEAD !PURSUING PREV_FR ; faced right but nothing ahead now: try the left
FR 50 2 AOI_RIGHT !AOI_AHEAD !PURSUING PREV_FL ; faced left but nothing ahead now: try the right
FL 50 6 AOI_LEFT NOVEL_LEFT !PURSUING DEAD_END ; ahead is a dead end we came from: the opening on the left
FR 50 6 AOI_RIGHT NOVEL_RIGHT !PURSUING DEAD_END ; ahead is a dead end we came from: the opening on the right
FL 50 3 AOI_LEFT NOVEL_LEFT !PURSUING TURNED_RIGHT ; we turned right lately: balance with the left opening
FR 50 3 AOI_RIGHT NOVEL_RIGHT !PURSUING TURNED_LEFT ; we turned left lately: balance with the right opening
MC 50 3 AOI_AHEAD !PURSUING DEAD_END AOI_LEFT ; facing a dead end: the opening ahead is still worth it
MC 50 3 AOI_AHEAD !PURSUING DEAD_END AOI_RIGHT ; facing a dead end: the opening ahead is still worth it
SC 50 2 AOI_AHEAD !PURSUING DEAD_END STEP_AHEAD ; facing a dead end with only an opening ahead: step
RL90 50 3 DEAD_END !AOI_AHEAD !AOI_LEFT !AOI_RIGHT !PURSUING ACCESS_LEFT ; nothing of interest, facing our own trail: turn left
RR90 50 3 DEAD_END !AOI_AHEAD !AOI_LEFT !AOI_RIGHT !PURSUING ACCESS_RIGHT ; nothing of interest, facing our own trail: turn right
SL 50 2 AOI_LEFT !AOI_AHEAD STEP_LEFT !PURSUING PREV_FL ; could not face it: step towards the left opening
SR 50 2 AOI_RIGHT !AOI_AHEAD STEP_RIGHT !PURSUING PREV_FR ; could not face it: step towards the right opening
MC 50 5 AOI_AHEAD !PURSUING CANCELLED ; the last goal was cancelled: pick the opening ahead
FL 50 3 AOI_LEFT !PURSUING CANCELLED ; the last goal was cancelled: face the left opening
FR 50 3 AOI_RIGHT !PURSUING CANCELLED ; the last goal was cancelled: face the right opening
RL 50 2 GOAL_LEFT !GOAL_PATH !PURSUING !PREV_ROT_RIGHT ; the goal shows on the left over a wall: turn a little towards it
RR 50 2 GOAL_RIGHT !GOAL_PATH !PURSUING !PREV_ROT_LEFT ; the goal shows on the right over a wall: turn a little towards it

# The radial map forgets what is behind the robot; the explorer's grid (MX, FRONTIER_*) keeps the
# whole maze seen so far. Where it shows a way to an unexplored place, that usually wins over the
# openings in view (which may lead back where the robot has been); the openings still get a turn.
MX 50 200 FRONTIER_KNOWN !PURSUING ; the map shows unexplored floor: go along the way to the nearest
MX 50 200 WAY_ON PURSUING PREV_MX NEAR_INTERIM ; nearly at the last point of the way: on along it without stopping

# --- Level 0: back-up rules, no area of interest in view --------------------------------------
SC 0 =ACCESS_AHEAD:0@300,10@1000 STEP_AHEAD !PURSUING !DEAD_END ; nothing of interest: follow the free way ahead
SL 0 3 STEP_LEFT !PURSUING ; nothing of interest: a step forward and left
SR 0 3 STEP_RIGHT !PURSUING ; nothing of interest: a step forward and right
RL90 0 3 !STEP_AHEAD ACCESS_LEFT !PURSUING ; blocked ahead, room on the left: turn left
RR90 0 3 !STEP_AHEAD ACCESS_RIGHT !PURSUING ; blocked ahead, room on the right: turn right
SC 0 =ACCESS_AHEAD:0@199,4@200 !STEP_AHEAD !ACCESS_LEFT !ACCESS_RIGHT !PURSUING !DEAD_END ; the end of a corridor: creep up to it first, an opening beside may show
RL180 0 2 !STEP_AHEAD !ACCESS_LEFT !ACCESS_RIGHT !PURSUING ; a dead end: turn around
RR180 0 2 !STEP_AHEAD !ACCESS_LEFT !ACCESS_RIGHT !PURSUING ; a dead end: turn around the other way
RL180 0 3 DEAD_END !PURSUING ; facing our own trail without interest: turn around
MM 0 1 !PURSUING ; anything accessible, when all else fails
RLL 0 1 !PURSUING ; look around to the left
RRR 0 1 !PURSUING ; look around to the right
