# table-defined monitors of every form
monitor CLOSE = DIST_AHEAD < 0.2 ; close ahead
monitor SQUEEZED = min(DIST_LEFT, DIST_RIGHT) < 0.3 & !GOAL_VISIBLE
monitor GAP = abs(DIST_LEFT - DIST_RIGHT) * 2 / (1 + DIST_AHEAD)
monitor STILL = BATTERY > 0.5 | (GOAL_BEARING != 0) for 500ms
monitor WIDE = max(-DIST_LEFT, DIST_RIGHT) >= 1e-3 for 2s
RL90 50 =GAP:40@0.05,10@0.3 CLOSE !SQUEEZED ; use them
STOP 10 1 STILL WIDE
