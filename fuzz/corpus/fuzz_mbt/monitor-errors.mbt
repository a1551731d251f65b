monitor A1 = B1 & C
monitor B1 = A1
monitor C = ((((DIST_AHEAD
