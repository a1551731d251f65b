#!/bin/sh
# The default scene over loopback DDS against in-process, per seed: `mbl serve --ros2 --speed K`
# and `mbl run --robot ros2` as two processes (docs/ros2.md reports the table). Prints per run
# the status, simulated time to the goal, true distance, the camera-frame-to-cmd_vel latency
# (median, p95) and the server's CPU; then the same seeds in-process.
# Usage: scripts/measure-ros2.sh [MBL] [SEEDS] [SPEEDS]   e.g. scripts/measure-ros2.sh build/release/src/app/mbl 5 "1 4"
set -eu
MBL=${1:-build/release/src/app/mbl}
SEEDS=${2:-5}
SPEEDS=${3:-1}
DOMAIN=${MBL_MEASURE_DOMAIN:-90}
log=$(mktemp)
trap 'rm -f "$log"' EXIT
summary() {
  python3 -c "import json,sys; j=json.load(sys.stdin); r=j.get('ros2',{}); \
print('$1', $2, j['status'], round(j['sim_time_s'],2), round(j['ground_truth_goal_distance_m'] or -1,2), \
round(r.get('camera_to_cmd_vel_median_ms',0),2), round(r.get('camera_to_cmd_vel_p95_ms',0),2), end=' ')"
}
for speed in $SPEEDS; do
  for seed in $(seq 1 "$SEEDS"); do
    "$MBL" serve --ros2 --domain "$DOMAIN" --speed "$speed" --seed "$seed" >"$log" 2>&1 &
    serve=$!
    "$MBL" run worlds/default.sim --robot ros2 --domain "$DOMAIN" --seed "$seed" --json 2>/dev/null | summary "dds@${speed}x" "$seed"
    kill -INT "$serve"; wait "$serve" || true
    # The server's summary: CPU seconds (all threads) and of publishing, per wall second.
    sed -n 's/.* in \([0-9.e-]*\) s (\([0-9.e-]*\) s CPU, \([0-9.e-]*\) s of it publishing).* \([0-9]*\) ticks late.*/\1 \2 \3 \4/p' "$log" |
      awk '{printf "cpu %.2f%% publish %.2f%% late %d\n", 100*$2/$1, 100*$3/$1, $4}'
  done
done
for seed in $(seq 1 "$SEEDS"); do
  "$MBL" run worlds/default.sim --seed "$seed" --json 2>/dev/null | summary in-process "$seed"
  echo
done
