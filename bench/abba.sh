#!/usr/bin/env bash
# ABBA timing of two builds on the same benchmarks: A B B A, ROUNDS times,
# each run pinned to one CPU; prints per benchmark the median real time of
# each build and the median of the per-round ratios B / A (below 1: B faster).
#   bench/abba.sh BUILD_A BUILD_B [FILTER] [ROUNDS]
#   e.g. bench/abba.sh /tmp/base/build/release build/release 'BM_ColumnStepGear5/20$|BM_Box3DStep/5000' 6
set -euo pipefail
A=$1 B=$2
FILTER=${3:-'BM_ColumnStepGear5/20$|BM_Box3DStep/5000/1/'}
ROUNDS=${4:-6}
CPU=${CPU:-1}
W=$(mktemp -d)
trap 'rm -rf "$W"' EXIT
run() {  # build tag round
  taskset -c "$CPU" "$1/bench/shakedem_bench" --benchmark_filter="$FILTER" --benchmark_min_time=0.5 \
    --benchmark_format=json 2>/dev/null > "$W/run.json"
  python3 -c 'import json,sys
for b in json.load(open(sys.argv[1]))["benchmarks"]: print(sys.argv[2], sys.argv[3], b["name"], b["real_time"], sep=",")' \
    "$W/run.json" "$2" "$3" >> "$W/times.csv"
}
for r in $(seq 1 "$ROUNDS"); do
  if [ $((r % 2)) -eq 1 ]; then run "$A" A "$r"; run "$B" B "$r"; else run "$B" B "$r"; run "$A" A "$r"; fi
done
python3 - "$W/times.csv" <<'PY'
import csv, statistics, sys
t = {}
for tag, rnd, name, real in csv.reader(open(sys.argv[1])):
    t.setdefault(name, {}).setdefault(rnd, {})[tag] = float(real)
print(f"{'benchmark':40s} {'A median':>12s} {'B median':>12s} {'B/A median':>10s} {'quartiles':>15s} rounds")
for name, rounds in t.items():
    a = [v['A'] for v in rounds.values() if 'A' in v and 'B' in v]
    b = [v['B'] for v in rounds.values() if 'A' in v and 'B' in v]
    r = sorted(y / x for x, y in zip(a, b))
    q = statistics.quantiles(r, n=4) if len(r) > 1 else [r[0], r[0], r[0]]
    print(f"{name:40s} {statistics.median(a):12.1f} {statistics.median(b):12.1f} {statistics.median(r):10.3f} {q[0]:7.3f}/{q[2]:7.3f} {len(r)}")
PY
