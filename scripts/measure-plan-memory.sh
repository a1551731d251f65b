#!/bin/sh
# The plan's shared world memory against none: simulated time of return_to_start after find_goal
# (tables/find-and-return.yaml) on the evaluation scenes, per seed, and the medians
# (docs/push.md reports them). Usage: scripts/measure-plan-memory.sh [MBL] [SEEDS]
set -eu
MBL=${1:-build/release/src/app/mbl}
SEEDS=${2:-5}
for scene in worlds/default.sim worlds/eval/*.sim; do
  for seed in $(seq 1 "$SEEDS"); do
    for memory in shared none; do
      flag=""; [ "$memory" = none ] && flag=--no-memory
      "$MBL" plan tables/find-and-return.yaml "$scene" --seed "$seed" $flag --json |
        python3 -c "import json,sys; j=json.load(sys.stdin); s=[x for x in j['steps'] if x['module']=='return_to_start']; \
print('$scene', $seed, '$memory', j['succeeded'], round(s[-1]['end_time_s']-s[-1]['start_time_s'],1) if s else 'nan')"
    done
  done
done | python3 -c "
import sys, statistics
rows=[l.split() for l in sys.stdin]
for l in rows: print(*l)
for m in ('shared','none'):
  ok=sum(1 for r in rows if r[2]==m and r[3]=='True'); n=sum(1 for r in rows if r[2]==m)
  print(f'{m}: plans succeeded {ok}/{n}')
runs={(r[0],r[1],r[2]):r for r in rows}
pairs=[(float(runs[(s,k,'shared')][4]),float(r[4])) for (s,k,m),r in runs.items() if m=='none' and r[3]=='True' and runs[(s,k,'shared')][3]=='True']
print(f'both succeeded: {len(pairs)} plans; return_to_start median {statistics.median(p[0] for p in pairs):.1f} s shared, {statistics.median(p[1] for p in pairs):.1f} s none; median ratio none/shared {statistics.median(p[1]/p[0] for p in pairs):.2f}')
"
