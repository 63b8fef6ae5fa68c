#!/usr/bin/env bash
# The cost of a state diagram of a 2D bed: `shakedem states` on SCENARIO (default: the
# default bed in a box W = 1 m wide; WIDTH sets W of any scenario, empty keeps its own),
# over GAMMAS x GRAINS (a list of depths: N discs each) at FREQ, JOBS points
# at a time, into OUT (default: a fresh temporary folder, removed after; the settled
# beds cached in CACHE). Prints the settling, the wall time of the points, each point's
# time and state, and the mean cost per point of each depth.
# Each point: RAMP + TRANSIENT + OBSERVE drive periods.
#   bench/states-bed.sh [BUILD]     GRAINS=2000 WIDTH=1.0 GAMMAS=2:9:1 FREQ=25 JOBS=2 CACHE=build/bed-cache OUT=
#                                   RAMP=10 TRANSIENT=40 OBSERVE=64 SCENARIO=examples/bed.toml
#   SCENARIO=examples/bed_fluidized.toml GRAINS=600,1200,2000 GAMMAS=2:10:1 FREQ=15 bench/states-bed.sh
set -euo pipefail
BUILD=${1:-build/release}
GRAINS=${GRAINS:-2000}
if [ -z "${SCENARIO:-}" ]; then WIDTH=${WIDTH-1.0}; else WIDTH=${WIDTH-}; fi
SCENARIO=${SCENARIO:-$(dirname "$0")/../examples/bed.toml}
GAMMAS=${GAMMAS:-2:9:1}
FREQ=${FREQ:-25}
JOBS=${JOBS:-2}
CACHE=${CACHE:-build/bed-cache}
RAMP=${RAMP:-10}
TRANSIENT=${TRANSIENT:-40}
OBSERVE=${OBSERVE:-64}
S=$BUILD/shakedem
[ -x "$S" ] || { echo "states-bed.sh: $S not built (make build)" >&2; exit 2; }
WORK=$(mktemp -d "${TMPDIR:-/tmp}/states-bed.XXXXXX")
trap 'rm -rf "$WORK"' EXIT
DEST=${OUT:-$WORK/out}
FIGURES=--no-figures
[ -n "${OUT:-}" ] && FIGURES=
[ -r "$SCENARIO" ] || { echo "states-bed.sh: SCENARIO = $SCENARIO: no such file" >&2; exit 2; }
if [ -n "$WIDTH" ]; then sed -e "s/^width_m = .*/width_m = $WIDTH/" "$SCENARIO" >"$WORK/bed.toml"
else cp "$SCENARIO" "$WORK/bed.toml"; fi
echo "machine: $(nproc) cores, load $(cut -d' ' -f1-3 /proc/loadavg); shakedem $("$S" --version)"
echo "bed: $(basename "$SCENARIO"), $GRAINS discs, W = $(sed -n 's/^width_m = \([^ ]*\).*/\1/p' "$WORK/bed.toml") m; Gamma $GAMMAS at $FREQ Hz; $RAMP + $TRANSIENT + $OBSERVE periods; $JOBS jobs"
t0=$(date +%s.%N)
"$S" states "$WORK/bed.toml" --gamma "$GAMMAS" --grains "$GRAINS" --frequency "$FREQ" --jobs "$JOBS" $FIGURES \
  --ramp-periods "$RAMP" --transient-periods "$TRANSIENT" --observe-periods "$OBSERVE" \
  --cache-dir "$CACHE" --out "$DEST" 2>"$WORK/err" >/dev/null ||
  { grep -v 'settling, ' "$WORK/err" | tail -5 >&2; exit 1; }
t1=$(date +%s.%N)
grep -o 'bed: 2D, [0-9]* grains.*settled in [^;]*; [0-9.]* s wall' "$WORK/err" || echo "settled beds: from the cache"
awk -F, -v wall="$(awk -v a="$t0" -v b="$t1" 'BEGIN { print b - a }')" '
  NR == 1 { for (k = 1; k <= NF; k++) c[$k] = k; next }
  { n++; t = $(c["wall_time_s"]); s += t; g = $(c["grains"]); ng[g]++; sg[g] += t
    printf "  N %s (%s layers), Gamma %s: %s %s, %.1f s\n", g, $(c["layers"]), $1, $(c["state"]), $(c["period_drive_periods"]), t }
  END { for (g in ng) printf "N = %s: %d points, %.1f s per point on one core (mean)\n", g, ng[g], sg[g] / ng[g]
        printf "%d points in %.1f s wall (settling included); %.1f s per point on one core (mean)\n", n, wall, s / n }' \
  "$DEST/states.csv"
