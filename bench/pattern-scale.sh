#!/usr/bin/env bash
# Beds at pattern scale (issue 32): ns per particle-step of bench_bed on the
# settled 5184-sphere bed and its tilings (--tile: 20736, 62208 and 186624
# spheres, the same contacts per grain), on 1 thread (pinned to CPU 1) and 2
# threads, the same beds numbered at random (--order shuffled), and the host's
# capacity measured beside them: two one-thread runs at once, one per CPU,
# against one alone (capacity = t_alone / t_cpu0 + t_alone / t_cpu1).
# Prints a markdown table.
#   bench/pattern-scale.sh [DATA]    DATA: default the cache of bench/compare-lammps-bed.sh
#   TILES="1,1 2,2 3,4 6,6" BENCH_BED=build/release/bench/bench_bed
set -euo pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
B=${BENCH_BED:-$ROOT/build/release/bench/bench_bed}
DATA=${1:-$ROOT/build/bed-cache/settled-5184-shake2x25-100000x1e-6-10000x1e-7.data}
[ -f "$DATA" ] || { echo "pattern-scale: no $DATA (run bench/compare-lammps-bed.sh once: SIZES=5184 REPS=1 TRIPLES=0)" >&2; exit 2; }
TILES=${TILES:-"1,1 2,2 3,4 6,6"}
ns() { python3 -c 'import json,sys; print(json.load(sys.stdin)["ns_per_particle_step"])'; }
run() {  # tile steps threads order [cpu]
  local pin=()
  [ -n "${5:-}" ] && pin=(taskset -c "$5")
  OMP_NUM_THREADS=$3 "${pin[@]}" "$B" --read-lammps-data "$DATA" --tile "$1" --steps "$2" --settle-steps 100 \
    --threads "$3" --order "$4" --dt 1e-7 | ns
}
echo "| spheres | 1 thread [ns] | 2 threads [ns] | speed-up | capacity | efficiency | shuffled, 1 thread [ns] | shuffled / spatial |"
echo "|---|---|---|---|---|---|---|---|"
for t in $TILES; do
  k=$(( ${t%,*} * ${t#*,} ))
  n=$((5184 * k))
  steps=$(( 3000 / k > 100 ? 3000 / k : 100 ))
  one=$(run "$t" "$steps" 1 spatial 1)
  two=$(run "$t" "$steps" 2 spatial)
  f0=$(mktemp); f1=$(mktemp)
  run "$t" "$steps" 1 spatial 0 > "$f0" & run "$t" "$steps" 1 spatial 1 > "$f1"; wait
  c0=$(cat "$f0"); c1=$(cat "$f1"); rm -f "$f0" "$f1"
  alone=$(run "$t" "$steps" 1 spatial 1)
  shuf=$(run "$t" "$steps" 1 shuffled 1)
  python3 - "$n" "$one" "$two" "$c0" "$c1" "$alone" "$shuf" <<'PY'
import sys
n, one, two, c0, c1, alone, shuf = sys.argv[1], *map(float, sys.argv[2:])
cap = alone / c0 + alone / c1
sp = one / two
print(f"| {n} | {one:.1f} | {two:.1f} | {sp:.2f} | {cap:.2f} | {sp / cap:.2f} | {shuf:.1f} | {shuf / one:.2f} |")
PY
done
