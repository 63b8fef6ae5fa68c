#!/usr/bin/env bash
# ABBA timing of two bench_bed binaries on one settled bed: A B B A, ROUNDS
# times, one-thread runs pinned to CPU (default 1); prints the median ns per
# particle-step of each and the median and quartiles of the per-round ratios
# B / A (below 1: B faster).
#   bench/abba-bed.sh BENCH_BED_A BENCH_BED_B DATA [ROUNDS]
#   DATA: a settled bed (bench/compare-lammps-bed.sh caches them in build/bed-cache/)
#   THREADS=2 (unpinned), STEPS=5000, SETTLE=1000, DT=1e-7, EXTRA="--integrator velocity_verlet"
set -euo pipefail
A=$1 B=$2 DATA=$3
ROUNDS=${4:-6}
CPU=${CPU:-1}
THREADS=${THREADS:-1}
run() {  # binary
  local pin=(taskset -c "$CPU")
  [ "$THREADS" != 1 ] && pin=()
  "${pin[@]}" "$1" --read-lammps-data "$DATA" --threads "$THREADS" --settle-steps "${SETTLE:-1000}" \
    --steps "${STEPS:-5000}" --dt "${DT:-1e-7}" ${EXTRA:-} |
    python3 -c 'import json,sys; print(json.load(sys.stdin)["ns_per_particle_step"])'
}
T=$(mktemp)
trap 'rm -f "$T"' EXIT
for r in $(seq 1 "$ROUNDS"); do
  if [ $((r % 2)) -eq 1 ]; then a=$(run "$A"); b=$(run "$B"); else b=$(run "$B"); a=$(run "$A"); fi
  echo "$a $b" >> "$T"
  echo "round $r: A $a ns, B $b ns" >&2
done
python3 - "$T" <<'PY'
import statistics, sys
rows = [tuple(map(float, l.split())) for l in open(sys.argv[1])]
a = [x for x, _ in rows]; b = [y for _, y in rows]
r = sorted(y / x for x, y in rows)
q = statistics.quantiles(r, n=4) if len(r) > 1 else [r[0]] * 3
print(f"A median {statistics.median(a):.2f} ns, B median {statistics.median(b):.2f} ns, "
      f"B/A median {statistics.median(r):.3f} (quartiles {q[0]:.3f} / {q[2]:.3f}), {len(r)} rounds")
PY
