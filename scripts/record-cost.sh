#!/usr/bin/env bash
# What `--record` costs, robust to a machine whose speed drifts: PAIRS pairs of the same 15
# simulated minutes (mbl_bench_nav's RecordCost15Min: 50.txt without its can), plain and
# recorded back to back (in alternating order), the other core busy or free; prints every pair's
# wall and process-CPU ratios and their medians. A ratio within a pair compares two runs a few
# seconds apart, where medians of separate runs mix the machine's fast and slow spells.
#   scripts/record-cost.sh [PAIRS=7] [busy|free] [view|render|jpeg|raw]
set -euo pipefail
pairs=${1:-7}
core=${2:-busy}
camera=${3:-view}
bench=${BENCH:-build/release/bench/mbl_bench_nav}
[[ -x $bench ]] || { echo "record-cost: no $bench (scripts/build.sh release mbl_bench_nav)" >&2; exit 2; }
suffix=$([[ $core == busy ]] && echo _busy || echo "")
recorded=recorded$([[ $camera == view ]] && echo "" || echo "_${camera}_camera")$suffix
run() {  # prints "wall_ms cpu_ms" of one variant
  "$bench" --benchmark_filter="RecordCost15Min/$1/" 2>/dev/null |
    awk '/^BM_RecordCost15Min/ { print $2, $4 }'
}
walls=() cpus=()
for ((i = 0; i < pairs; ++i)); do
  if ((i % 2)); then
    r=$(run "$recorded"); p=$(run "plain$suffix")
  else
    p=$(run "plain$suffix"); r=$(run "$recorded")
  fi
  read -r pw pc <<<"$p"
  read -r rw rc <<<"$r"
  w=$(awk -v a="$rw" -v b="$pw" 'BEGIN { printf "%.3f", a / b }')
  c=$(awk -v a="$rc" -v b="$pc" 'BEGIN { printf "%.3f", a / b }')
  echo "pair $((i + 1)): plain $pw ms (CPU $pc ms), $recorded $rw ms (CPU $rc ms): wall x$w, CPU x$c"
  walls+=("$w") cpus+=("$c")
done
median() { printf '%s\n' "$@" | sort -g | awk '{ v[NR] = $1 } END { print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2 }'; }
echo "median of $pairs pairs, other core $core, camera $camera: wall x$(median "${walls[@]}"), process CPU x$(median "${cpus[@]}")"
