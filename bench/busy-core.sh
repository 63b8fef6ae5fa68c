#!/usr/bin/env bash
# Threads beside a busy core (issue 21): the 3D bed of bench_bed, 1 thread
# against 2 threads with the thread governor off (always threads) and on
# (SimulationOptions::adaptive_threads), on a calm machine and with BUSY
# spinning threads taking cores (bench_bed --busy) for the timed steps.
# Interleaved REPS times; prints the median ns per particle-step of each, the
# median ratio to one thread in the same round, and the threads in use at the end.
#   bench/busy-core.sh [BUILD] [GRAINS] [STEPS] [REPS] [BUSY]
set -euo pipefail
BUILD=${1:-build/release}
GRAINS=${2:-1000}
STEPS=${3:-100000}
REPS=${4:-3}
BUSY=${5:-1}
B="$BUILD/bench/bench_bed"
[ -x "$B" ] || { echo "busy-core.sh: $B not built (cmake --build --preset release --target bench_bed)" >&2; exit 2; }
W=$(mktemp -d)
trap 'rm -rf "$W"' EXIT
for r in $(seq 1 "$REPS"); do
  for busy in 0 "$BUSY"; do
    for cfg in "1 -1" "2 0" "2 1"; do
      set -- $cfg
      "$B" --grains "$GRAINS" --threads "$1" --adaptive "$2" --busy "$busy" --settle-steps 5000 --steps "$STEPS" |
        python3 -c 'import json,sys; j=json.load(sys.stdin); print(sys.argv[1], j["busy"], j["threads"], j["adaptive"], j["ns_per_particle_step"], j["threads_in_use_at_end"], sep=",")' "$r" \
        >> "$W/times.csv"
    done
  done
done
python3 - "$W/times.csv" <<'PY'
import csv, statistics, sys
rows = list(csv.reader(open(sys.argv[1])))
one = {(r[0], r[1]): float(r[4]) for r in rows if r[2] == "1"}
t = {}
for rnd, busy, threads, adaptive, ns, in_use in rows:
    name = "1 thread" if threads == "1" else f"2 threads, governor {'on' if adaptive == '1' else 'off'}"
    t.setdefault((busy, name), []).append((float(ns), float(ns) / one[(rnd, busy)], in_use))
print(f"{'busy spinners':>13s}  {'run':26s} {'ns/particle-step':>16s} {'vs 1 thread':>11s}  threads in use at the end")
for (busy, name), v in t.items():
    print(f"{busy:>13s}  {name:26s} {statistics.median(x[0] for x in v):16.1f} {statistics.median(x[1] for x in v):11.2f}  {' '.join(x[2] for x in v)}")
PY
