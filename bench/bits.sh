#!/usr/bin/env bash
# The bits a redesign must keep: the bench bed's final state (5184 grains
# dropped on the wiggling floor, dt = 2.5e-7 s, 24000 + 2000 steps: the bottom
# layer in contact; at 1 and 2 threads) and `shakedem reproduce`'s onset.csv
# without its wall-time column. Prints one md5 per line.
#   bench/bits.sh [BUILD_DIR]    (default build/release)
#   SKIP_REPRODUCE=1 bench/bits.sh   (the bed only)
#   THREADS="1" bench/bits.sh        (only these thread counts)
set -euo pipefail
B=${1:-build/release}
W=$(mktemp -d)
trap 'rm -rf "$W"' EXIT
for t in ${THREADS:-1 2}; do
  "$B/bench/bench_bed" --grains 5184 --settle-steps 24000 --steps 2000 --dt 2.5e-7 --typical-speed 0.1 \
    --threads "$t" \
    --write-final-data "$W/final-$t.data" > "$W/bed-$t.json"
  contacts=$(python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["contacts"])' "$W/bed-$t.json")
  echo "bench_bed threads=$t contacts=$contacts $(md5sum < "$W/final-$t.data" | cut -c1-32)"
done
if [ -z "${SKIP_REPRODUCE:-}" ]; then
  "$B/shakedem" reproduce --out "$W/paper" --no-figures >/dev/null 2>&1 ||
    "$B/shakedem" reproduce --out "$W/paper" >/dev/null
  col=$(head -1 "$W/paper/onset.csv" | tr ',' '\n' | grep -n 'wall' | cut -d: -f1 | head -1)
  if [ -n "$col" ]; then cut -d, -f"$col" --complement "$W/paper/onset.csv" > "$W/onset.csv"
  else cp "$W/paper/onset.csv" "$W/onset.csv"; fi
  echo "reproduce onset.csv (no wall time) $(md5sum < "$W/onset.csv" | cut -c1-32)"
fi
