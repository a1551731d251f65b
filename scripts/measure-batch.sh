#!/usr/bin/env bash
# The cost of a batch on this machine (docs/cluster.md): the shipped evaluation set on one rank,
# on two MPI ranks and on two threads of one process — wall and CPU time, speed-up, efficiency,
# the scheduling wait per run — with a check that the three give the same JSON; then, from the
# measured run lengths, the efficiency that handing them out longest first allows at 64 and
# 1,024 ranks (the evaluation as run, and with 100 times as many seeds).
#   scripts/measure-batch.sh MBL [SEEDS]
set -euo pipefail
mbl=$(realpath "$1")
seeds=${2:-10}
cd "$(dirname "$0")/.."
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
T=worlds/third_party/micromouse
scenes=(worlds/eval/*.sim worlds/default.sim $T/50.txt $T/AAMC15Maze.txt $T/apec2012.txt $T/uk2017f.txt)
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
TIMEFORMAT="%R %U %S"
run() {  # NAME COMMAND...: wall, user and system s into $out/NAME.time, the JSON into NAME.json
  local name=$1
  shift
  { time "$@" --seeds "$seeds" --json --results "$out/$name.jsonl" >"$out/$name.json" 2>"$out/$name.err"; } 2>"$out/$name.time"
}
run one "$mbl" eval "${scenes[@]}"
run mpi2 mpirun -n 2 "$mbl" eval "${scenes[@]}"
run threads2 "$mbl" eval "${scenes[@]}" --jobs 2
cmp -s "$out/one.json" "$out/mpi2.json" && cmp -s "$out/one.json" "$out/threads2.json" ||
  { echo "measure-batch: the JSON differs between the runs" >&2; exit 1; }
python3 - "$out" "$seeds" <<'PY'
import heapq, json, sys
out, seeds = sys.argv[1], int(sys.argv[2])
def times(name):
    wall, user, system = (float(x) for x in open(f"{out}/{name}.time").read().split())
    return wall, user + system
def line(name):
    return [l for l in open(f"{out}/{name}.err") if l.startswith("eval:")][-1]
def wait(name):
    return line(name).split("(mean / median / p95 / max) ")[1].split(";")[0].strip()
def handling(name):  # rank 0's mean time per result of another rank, s
    part = line(name).split("rank 0 per result of another rank ")
    return float(part[1].split(" /")[0]) / 1e3 if len(part) > 1 else None
lengths = [json.loads(l)["wall_s"] for l in open(f"{out}/one.jsonl") if '"result"' in l]
def efficiency(jobs, workers):  # longest first, each worker takes the next when free
    free = [0.0] * workers
    for l in sorted(jobs, reverse=True):
        heapq.heapreplace(free, free[0] + l)
    return sum(jobs) / (workers * max(free))
one_wall, one_cpu = times("one")
print("| run | wall s | CPU s | speed-up | efficiency | scheduling wait per run (mean / median / p95 / max) |")
print("|---|---|---|---|---|---|")
for name, label, workers in (("one", "1 rank", 1), ("mpi2", "2 MPI ranks", 2), ("threads2", "1 rank x 2 threads", 2)):
    wall, cpu = times(name)
    print(f"| {label} | {wall:.1f} | {cpu:.1f} | {one_wall / wall:.2f}x | {100 * one_wall / (workers * wall):.0f} % | {wait(name)} |")
print()
mean = sum(lengths) / len(lengths)
print(f"{len(lengths)} runs: {sum(lengths):.1f} s in all, longest {max(lengths):.2f} s, "
      f"median {sorted(lengths)[len(lengths)//2]:.3f} s, mean {mean:.3f} s")
for k, label in ((1, f"these {len(lengths)} runs"), (100, f"{100 * seeds} seeds ({100 * len(lengths)} runs of the same lengths)")):
    jobs = lengths * k
    print(f"- projected efficiency of {label}, handed out longest first: " +
          ", ".join(f"{w} ranks {100 * efficiency(jobs, w):.1f} %" for w in (2, 64, 1024)))
h = handling("mpi2")
if h:
    print(f"- rank 0 took {1e3 * h:.3f} ms per result of another rank: at 1,024 ranks these runs bring it "
          f"{1024 / mean:.0f} results/s, {100 * 1024 / mean * h:.0f} % of its time; it is saturated at {mean / h:.0f} ranks")
PY
