# push.mbt: the push goal-module's behaviour table (application A2, dissertation 2.1.1): push the
# blue box into the target zone that the green post marks. `mbl monitors --module push_box` lists
# the C++ monitors (src/push/push.cc); the ones below are defined here.
#   ACTION LEVEL WEIGHT SUPPORT... ; comment
# Levels: 200 done, 150 recover, 100 push, 80 get behind the box, 50 find the box and the target.
monitor BOX_AHEAD = abs(BOX_VIEW_BEARING) < 15          ; the box is in the middle of the view
monitor ON_LINE = abs(PUSH_ANGLE) < 20                  ; the robot is behind the box, seen from the target
monitor OFF_LINE = abs(PUSH_ANGLE) > 45                 ; pushing now would take the box elsewhere
monitor NEAR_BOX = BOX_DISTANCE < 450                   ; within reach of the box
monitor AT_TARGET = BOX_TARGET_GAP < 220 for 200ms      ; the box is at the target, both in view (no odometry in it)
monitor BLOCKED = PSD_FRONT < 90 & !BOX_CLOSE & !BOX_AHEAD ; a wall, not the box, right in front
monitor STUCK = STALLED for 1s                          ; driving and getting nowhere
monitor KNOW_BOTH = BOX_KNOWN & TARGET_KNOWN

# --- Level 200: done --------------------------------------------------------------------------
DONE 200 1 AT_TARGET ; the box is at the target: report success

# --- Level 150: recover -----------------------------------------------------------------------
BACK_OFF 150 1 STUCK ; the box (or a wall too low for the PSDs) does not give: back off, to come again
BACK_OFF 150 1 BOX_CLOSE OFF_LINE KNOW_BOTH ; touching the box on the wrong side: get clear of it first
AVOID 140 1 BLOCKED ; a wall in the way: turn away

# --- Level 100: push --------------------------------------------------------------------------
PUSH 100 1 KNOW_BOTH ON_LINE BOX_AHEAD ; right behind the box and facing it: push towards the target
- 100 1 KNOW_BOTH BOX_SEEN NEAR_BOX !OFF_LINE !BACKED_OFF !BOX_AHEAD ; pushing, the box slid a little: keep pushing (PUSH recentres it)

# --- Level 80: get behind the box ---------------------------------------------------------------
FACE_BOX 80 1 KNOW_BOTH ON_LINE !BOX_AHEAD ; behind the box: face it
GO_BEHIND 80 1 KNOW_BOTH !ON_LINE ; round the box to its far side from the target

# --- Level 50: find the box and the target ---------------------------------------------------------
SEARCH 50 1 !KNOW_BOTH !LOOKED_AROUND ; turn on the spot and look
WANDER 50 1 !KNOW_BOTH LOOKED_AROUND ; not all found from here: move on and look again
