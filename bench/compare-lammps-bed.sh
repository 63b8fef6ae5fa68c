#!/usr/bin/env bash
# bench/compare-lammps-bed.sh: shakedem (bench_bed) against LAMMPS on the 3D vibrated bed (issue 6).
#
#   bench/compare-lammps-bed.sh                       # defaults: ~20 min the first time on this shared 2-core machine
#                                                     # (LAMMPS prepares and caches the settled beds), ~4 min after
#   SIZES="5184 10000 20000" REPS=3 STEPS=5000 STEPS_LARGE=2000 SETTLE=1000 bench/compare-lammps-bed.sh
#   LMP_ONLY=1 bench/compare-lammps-bed.sh            # LAMMPS figures only (bench_bed still writes the lattice)
#
# Output: the results on stdout, progress on stderr. Besides its temporary work folder the script
# writes only the settled beds' cache (CACHE); to keep a log, redirect it outside bench/, e.g.
#   mkdir -p build/bench-logs && bench/compare-lammps-bed.sh 2>&1 | tee build/bench-logs/bed.txt
# The current numbers and what they mean are in bench/RESULTS.md.
#
# What it does
#   1. Installs Debian's lammps if `lmp` is missing; builds bench_bed (target bench_bed of the release
#      preset) unless BENCH_BED points at one.
#   2. The bed is defined once, by bench_bed: `bench_bed --grains N --steps 0 --settle-steps 0
#      --write-lammps-data lattice.data` writes the seeded loose lattice and prints every physical
#      parameter in its JSON line; this script maps them onto LAMMPS (mapping below).
#   3. Preparation, once per N, LAMMPS only, cached in CACHE (default build/bed-cache): the lattice
#      falls onto the floor, which wiggles (A = 1 mm) for PREP_SHAKE_PERIODS = 2 periods at
#      PREP_SHAKE_HZ = 25 Hz (Gamma 2.5; without it the loose cubic lattice stays a stack of columns,
#      packing 0.50, 2 contacts per grain), then settles on the fixed floor for PREP_STEPS = 100000 steps,
#      all at PREP_DT = 1e-6 s (coarse, ~6 steps per contact, but velocity Verlet is stable there:
#      dt c / m_eff < 0.5 at these speeds), then PREP_FINE = 10000 steps at DT; `write_data settled.data`.
#      Checked: no atom lost, kinetic energy small, bulk packing fraction. The timed runs of BOTH
#      engines start from settled.data: the same state, at rest, dense (coordination about 4.4).
#   4. Timed runs, from settled.data, the floor driven by wiggle z = A (1 - cos w t) from t = 0 of the
#      run (A = 1 mm, f = 30 Hz, Gamma = A w^2 / g = 3.6), dt = DT (default 1e-7 s): SETTLE untimed
#      steps, then K timed steps (K = STEPS for N <= 5184, STEPS_LARGE above). REPS repetitions,
#      interleaved: in each repetition every engine/N/thread case runs once, LAMMPS first.
#      LAMMPS: its own `Loop time` of the second `run` (the K timed steps) / (K N).
#      shakedem: bench_bed's ns_per_particle_step (steady_clock around Simulation::run(K)).
#      Printed: medians, LAMMPS / shakedem at N = 5184 (1 thread), shakedem's 1 -> 2 thread speed-up,
#      shakedem's per-step time ratio 20000 / 10000, bytes per particle (LAMMPS: its "Per MPI rank
#      memory allocation" max / N; shakedem: RSS growth / N), load average before each run.
#   5. Then TRIPLES (default 6) back-to-back triples at THREAD_N: LAMMPS, shakedem 1 thread, shakedem
#      2 threads, the order reversed every other triple; each triple gives its own LAMMPS / shakedem
#      and 1 -> 2 thread ratios (printed: median, quartiles, how many meet the goal), which the host's
#      drift between runs a minute apart does not enter. Each triple also runs shakedem on 1 thread
#      on the other CPU (OTHER_CPU), next to the pinned one: the two vCPUs of a shared host can
#      differ by 30 % at the same moment, and a 2-thread run needs both. From the two one-thread
#      times t_pin and t_other: the capacity of the two CPUs in units of the pinned one,
#      1 + t_pin / t_other (the speed-up a perfectly parallel run would reach against t_pin), the
#      speed-up against the faster CPU, min(t_pin, t_other) / t_2, and the measured speed-up over
#      the capacity (the parallel efficiency on the CPU time the host gave).
#
# Parameter mapping (bench_bed -> LAMMPS 29Sep2021 as packaged by Debian bookworm; bench/RESULTS.md
# has the derivation, on the column, and this bed's table):
#   m = (4/3) pi R^3 density (LAMMPS: atom_style sphere, density in the data file), I = 2/5 m R^2.
#   E* = Y / (2 (1 - nu^2)).  pair_style granular, pair_coeff * * hertz/material E eta_n0 nu
#     tangential linear_nohistory x_gt mu damping viscoelastic limit_damping
#   pair: E = Y; eta_n0 = (4/3) E* A_d / m_eff, m_eff = m / 2 (monodisperse: one m_eff for all pairs).
#   wall (floor and the four side walls: fix wall/gran granular, R_eff = R, m_eff = m):
#     eta_n0 = (4/3) E* A_d / m; E_wall = Y / (1 + nu): this LAMMPS' fix wall/gran computes
#     E_eff = E / (2 (1 - nu)) instead of E / (2 (1 - nu^2)) (see bench/RESULTS.md, lammps#4141).
#   Haff-Werner F_t = -min(gamma_t |v_t|, mu F_n) t: LAMMPS' linear_nohistory has eta_t = x_gt eta_n,
#     which grows as sqrt(overlap) under viscoelastic damping; x_gt makes eta_t = gamma_t at the
#     static overlap of a contact carrying one grain's weight m g (pair and wall values differ). Both
#     laws are Coulomb-capped; above |v_t| ~ mu F_n / gamma_t (~0.5 mm/s at F_n = m g) they coincide.
#   The mapping is checked by `run 0` probes (one pair, one wall contact, 3D): normal force, damping
#   and tangential force against bench_bed's laws; the E and eta_n0 inputs are rescaled where the
#   installed LAMMPS differs and the rescaled values are verified to 1e-9.
#   Floor: fix wall/gran ... zplane 0 NULL wiggle z A 1/f = bench_bed's `wiggle` drive.
#   Side walls: fix wall/gran ... xplane 0 L and ... yplane 0 L. Gravity: fix gravity g vector 0 0 -1.
#   Integrator: shakedem Gear-5 (its default; INTEGRATOR=velocity_verlet to match LAMMPS'), LAMMPS
#   velocity Verlet (fix nve/sphere). Neighbours: skin 0.2 R in both (neighbor 0.2R bin,
#   neigh_modify delay 0 every 1 check yes = rebuild when a grain moved > skin/2, as shakedem),
#   atom_modify sort 1000 0.0 (LAMMPS' default spatial sort), newton on, comm_modify vel yes;
#   serial LAMMPS: 1 MPI rank, OMP_NUM_THREADS=1.
# Exit code 0 when every run worked (the goals are reported, not enforced), 2 on a setup error.
set -euo pipefail

ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
BENCH_BED=${BENCH_BED:-$ROOT/build/release/bench/bench_bed}
SIZES=${SIZES:-"5184 10000 20000"}
LMP_SIZES=${LMP_SIZES:-$SIZES}     # N at which LAMMPS runs too
THREAD_N=${THREAD_N:-5184}         # N of the 1 -> 2 thread comparison
REPS=${REPS:-3}
DT=${DT:-1e-7}                     # [s]; 0.1 x the damping time m_eff / c at 0.5 m/s is 1.46e-7 s
SETTLE=${SETTLE:-1000}             # untimed steps of every timed run (after the settled start)
STEPS=${STEPS:-5000}               # timed steps, N <= 5184
STEPS_LARGE=${STEPS_LARGE:-2000}   # timed steps, N > 5184
PREP_DT=${PREP_DT:-1e-6}          # preparation only (LAMMPS): coarse, ~6 steps per contact, stable
PREP_SHAKE_HZ=${PREP_SHAKE_HZ:-25}  # preparation: the floor wiggles (A) at this frequency ...
PREP_SHAKE_PERIODS=${PREP_SHAKE_PERIODS:-2}  # ... for this many periods (breaks the lattice's columns) ...
PREP_STEPS=${PREP_STEPS:-100000}   # ... then PREP_STEPS of PREP_DT on the fixed floor: the bed comes to rest
PREP_FINE=${PREP_FINE:-10000}      # then this many steps at DT (the contacts relax at the timed dt)
INTEGRATOR=${INTEGRATOR:-gear5}
LMP_ONLY=${LMP_ONLY:-0}
CACHE=${CACHE:-$ROOT/build/bed-cache}
KEEP=${KEEP:-0}
TRIPLES=${TRIPLES:-6}              # after the repetitions: this many back-to-back triples at THREAD_N (below)
NPROC=$(nproc --all 2>/dev/null || getconf _NPROCESSORS_ONLN)
# One-thread runs of BOTH engines on the same CPU (taskset), by default the last one: on a shared
# host the vCPUs can differ by 20 % in speed at the same moment (a busy neighbour on one of them),
# and an unpinned run lands on either. PIN_CPU= (empty) leaves them unpinned. 2-thread runs are
# never pinned.
PIN_CPU=${PIN_CPU-$((NPROC - 1))}
pin() { if [ -n "$PIN_CPU" ] && command -v taskset >/dev/null 2>&1; then taskset -c "$PIN_CPU" "$@"; else "$@"; fi; }
# The CPU of the triples' extra one-thread run (empty: none): by default CPU 0 when the pinned one is another.
OTHER_CPU=${OTHER_CPU-$([ -n "$PIN_CPU" ] && [ "$PIN_CPU" != 0 ] && command -v taskset >/dev/null 2>&1 && echo 0)}
export OMP_NUM_THREADS=1

say() { printf '[compare-lammps-bed] %s\n' "$*" >&2; }
die() { say "ERROR: $*"; exit 2; }
calc() { awk "BEGIN { $1 }"; }
load() { cut -d' ' -f1-3 /proc/loadavg; }
jget() { sed -n "s/.*\"$1\":\"\{0,1\}\([^,\"}]*\).*/\1/p" <<<"$2"; }   # jget KEY JSON

# ---------------------------------------------------------------- 1. tools
if ! command -v lmp >/dev/null 2>&1; then
  say "lmp not found: installing Debian's lammps"
  if [ "$(id -u)" -eq 0 ]; then
    apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq lammps
  elif command -v sudo >/dev/null 2>&1; then
    sudo apt-get update -qq && sudo DEBIAN_FRONTEND=noninteractive apt-get install -y -qq lammps
  else
    die "lmp is missing; run as root (apt-get install lammps)"
  fi
fi
LMP_HELP=$(lmp -h 2>/dev/null)
for style in granular wall/gran nve/sphere gravity contact/atom; do
  grep -qw -- "$style" <<<"$LMP_HELP" || die "this lmp lacks the style $style (GRANULAR package)"
done
LMP_VERSION=$(sed -n 's/.*Parallel Simulator - \(.*\)$/\1/p' <<<"$LMP_HELP" | head -1)
if [ ! -x "$BENCH_BED" ]; then
  say "building bench_bed ($BENCH_BED missing)"
  (cd "$ROOT" && cmake --preset release >&2 && cmake --build --preset release -j "$NPROC" --target bench_bed >&2)
  [ -x "$BENCH_BED" ] || die "could not build $BENCH_BED"
fi
WORK=$(mktemp -d "${TMPDIR:-/tmp}/compare-lammps-bed.XXXXXX")
if [ "$KEEP" = 1 ]; then say "work folder: $WORK"; else trap 'rm -rf "$WORK"' EXIT; fi
mkdir -p "$CACHE"
say "machine: $NPROC cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2- | sed 's/^ *//'); $(date -u '+%Y-%m-%d %H:%M UTC'); load average $(load)"
say "lammps: ${LMP_VERSION:-unknown} ($(command -v lmp)); bench_bed: $BENCH_BED (git $(git -C "$ROOT" rev-parse --short HEAD 2>/dev/null || echo '?'))"
say "one-thread runs pinned to CPU ${PIN_CPU:-none} (PIN_CPU); load $(load)"

# ---------------------------------------------------------------- 2. the bed's parameters (bench_bed)
P=$("$BENCH_BED" --grains 100 --steps 0 --settle-steps 0 --dt "$DT") || die "bench_bed failed: $P"
R=$(jget radius_m "$P"); DENS=$(jget density_kg_m3 "$P"); Y=$(jget young_pa "$P"); NU=$(jget poisson "$P")
AD=$(jget dissipation_s "$P"); GT=$(jget tangential_damping_kg_s "$P"); MU=$(jget friction "$P")
G=$(jget gravity_m_s2 "$P"); AMP=$(jget amplitude_m "$P"); FREQ=$(jget frequency_hz "$P"); SKIN=$(jget skin_m "$P")
[ "$(jget drive "$P")" = wiggle ] || die "bench_bed's drive is not wiggle"
eval "$(awk -v R="$R" -v D="$DENS" -v Y="$Y" -v nu="$NU" -v Ad="$AD" -v g="$G" -v gt="$GT" 'BEGIN {
  pi = atan2(0, -1); m = 4 / 3 * pi * R ^ 3 * D; Es = Y / (2 * (1 - nu * nu))
  rp = 4 / 3 * Es * sqrt(R / 2); rw = 4 / 3 * Es * sqrt(R)
  xp = exp(2 / 3 * log(m * g / rp)); xw = exp(2 / 3 * log(m * g / rw))   # static overlap under m g
  printf "MASS=%.17g ESTAR=%.17g RHO_P=%.17g RHO_W=%.17g XI_REF_P=%.17g XI_REF_W=%.17g\n", m, Es, rp, rw, xp, xw
  printf "ETA_P0=%.17g ETA_W0=%.17g\n", 4 / 3 * Es * Ad / (m / 2), 4 / 3 * Es * Ad / m
  printf "X_P0=%.17g X_W0=%.17g\n", gt / (rp * Ad * sqrt(xp)), gt / (rw * Ad * sqrt(xw))
}')"
say "bed: steel R = $R m, m = $MASS kg, E* = $ESTAR Pa, A_d = $AD s, gamma_t = $GT kg/s, mu = $MU, g = $G; floor wiggle A = $AMP m, f = $FREQ Hz; skin $SKIN m; dt $DT s"

# ---------------------------------------------------------------- 3. probes: the mapping in this LAMMPS
# probe TAG KIND E ETA X XI U VT: one contact at overlap XI, approach speed U (along z), tangential
# speed VT (along x); prints "PROBE TAG fx fz" (the force on the upper body).
probe() {
  local tag=$1 kind=$2 e=$3 eta=$4 x=$5 xi=$6 u=$7 vt=$8 id
  echo "clear"; echo "units si"; echo "atom_style sphere"; echo "atom_modify map array"; echo "boundary f f f"
  echo "comm_modify vel yes"; echo "region box block -0.01 0.01 -0.01 0.01 -0.01 0.01"; echo "create_box 1 box"
  if [ "$kind" = pair ]; then
    echo "create_atoms 1 single 0 0 0"; echo "create_atoms 1 single 0 0 $(calc "printf \"%.17g\", 2 * $R - $xi")"; id=2
    echo "pair_style granular"
    echo "pair_coeff * * hertz/material $e $eta $NU tangential linear_nohistory $x $MU damping viscoelastic limit_damping"
  else
    echo "create_atoms 1 single 0 0 $(calc "printf \"%.17g\", $R - $xi")"; id=1
    echo "pair_style granular"
    echo "pair_coeff * * hertz/material $Y $ETA_P0 $NU tangential linear_nohistory 0 $MU damping viscoelastic limit_damping"
    echo "fix w all wall/gran granular hertz/material $e $eta $NU tangential linear_nohistory $x $MU damping viscoelastic limit_damping zplane 0 NULL"
  fi
  echo "set atom * diameter $(calc "printf \"%.17g\", 2 * $R")"; echo "set atom * density $DENS"
  echo "velocity all set 0 0 0"; echo "set atom $id vx $vt vz $(calc "printf \"%.17g\", -($u)")"
  echo "neighbor $SKIN bin"; echo "fix nve all nve/sphere"; echo "timestep $DT"
  echo "thermo_style custom step"; echo "run 0"
  echo "print \"PROBE $tag \$(fx[$id]:%.17g) \$(fz[$id]:%.17g) \$(mass[$id]:%.17g)\""
}
run_probes() {
  local out
  out=$(lmp -in "$1" -log none -echo none -nocite 2>&1) || true
  PROBES=$(grep '^PROBE' <<<"$out") || die "LAMMPS probe failed: $(grep -m2 -E 'ERROR|Illegal' <<<"$out")"
}
pf() { awk -v t="$1" -v c="$2" '$2 == t { print $(c + 2) }' <<<"$PROBES"; }   # pf TAG 1|2|3 -> fx|fz|mass
relerr() { calc "a = $1; b = $2; d = a - b; if (d < 0) d = -d; if (b < 0) b = -b; printf \"%.3g\", d / b"; }
XI_P=1e-7 U_P=0.05 VT_P=1e-4   # VT_P: gamma_t VT_P < mu m g, below the Coulomb cap
EL_pair=$(calc "printf \"%.17g\", $RHO_P * $XI_P ^ 1.5"); D_pair=$(calc "printf \"%.17g\", $RHO_P * $AD * sqrt($XI_P) * $U_P")
EL_wall=$(calc "printf \"%.17g\", $RHO_W * $XI_P ^ 1.5"); D_wall=$(calc "printf \"%.17g\", $RHO_W * $AD * sqrt($XI_P) * $U_P")
FT=$(calc "printf \"%.17g\", $GT * $VT_P")
{
  probe pe pair "$Y" "$ETA_P0" "$X_P0" "$XI_P" 0 0; probe pd pair "$Y" "$ETA_P0" "$X_P0" "$XI_P" "$U_P" 0
  probe pt pair "$Y" "$ETA_P0" "$X_P0" "$XI_REF_P" 0 "$VT_P"
  probe we wall "$Y" "$ETA_W0" "$X_W0" "$XI_P" 0 0; probe wd wall "$Y" "$ETA_W0" "$X_W0" "$XI_P" "$U_P" 0
  probe wt wall "$Y" "$ETA_W0" "$X_W0" "$XI_REF_W" 0 "$VT_P"
} >"$WORK/probe1.in"
run_probes "$WORK/probe1.in"
t=$(relerr "$(pf pe 3)" "$MASS"); awk -v t="$t" 'BEGIN { exit !(t < 1e-12) }' || die "LAMMPS mass differs from m by $t"
for k in pair wall; do
  c=${k:0:1}; el=EL_$k d=D_$k
  eta0=$([ $k = pair ] && echo "$ETA_P0" || echo "$ETA_W0"); x0=$([ $k = pair ] && echo "$X_P0" || echo "$X_W0")
  printf -v "E_$k" '%s' "$(calc "printf \"%.17g\", $Y * ${!el} / $(pf ${c}e 2)")"
  printf -v "ETA_$k" '%s' "$(calc "printf \"%.17g\", $eta0 * ${!d} / ($(pf ${c}d 2) - $(pf ${c}e 2))")"
  printf -v "X_$k" '%s' "$(calc "f = $(pf ${c}t 1); if (f < 0) f = -f; printf \"%.17g\", $x0 * $FT / f")"
done
{
  probe pn pair "$E_pair" "$ETA_pair" "$X_pair" "$XI_P" "$U_P" 0; probe pt pair "$E_pair" "$ETA_pair" "$X_pair" "$XI_REF_P" 0 "$VT_P"
  probe wn wall "$E_wall" "$ETA_wall" "$X_wall" "$XI_P" "$U_P" 0; probe wt wall "$E_wall" "$ETA_wall" "$X_wall" "$XI_REF_W" 0 "$VT_P"
} >"$WORK/probe2.in"
run_probes "$WORK/probe2.in"
for k in pair wall; do
  c=${k:0:1}; el=EL_$k d=D_$k e=E_$k eta=ETA_$k x=X_$k
  t=$(relerr "$(pf ${c}n 2)" "$(calc "printf \"%.17g\", ${!el} + ${!d}")")
  awk -v t="$t" 'BEGIN { exit !(t < 1e-9) }' || die "$k normal force after calibration off by $t"
  t2=$(relerr "$(calc "printf \"%.17g\", -($(pf ${c}t 1))")" "$FT")   # the force opposes v_t (+x)
  awk -v t="$t2" 'BEGIN { exit !(t < 1e-9) }' || die "$k tangential force after calibration off by $t2"
  say "$k: E = ${!e} Pa (Y x $(calc "printf \"%.10g\", ${!e} / $Y")), eta_n0 = ${!eta} 1/(s m), x_gamma_t = ${!x}; normal force off by $t, tangential by $t2"
done
PAIR="hertz/material $E_pair $ETA_pair $NU tangential linear_nohistory $X_pair $MU damping viscoelastic limit_damping"
WALL="granular hertz/material $E_wall $ETA_wall $NU tangential linear_nohistory $X_wall $MU damping viscoelastic limit_damping"

# ---------------------------------------------------------------- 4. LAMMPS inputs
# lmp_head DATA SIDE: everything but the floor, the time step and the runs.
lmp_head() {
  echo "units si"; echo "atom_style sphere"; echo "dimension 3"; echo "boundary f f fm"; echo "newton on"
  echo "comm_modify vel yes"; echo "atom_modify sort 1000 0.0"; echo "read_data $1"
  echo "pair_style granular"; echo "pair_coeff * * $PAIR"
  echo "fix sx all wall/gran $WALL xplane 0 $2"; echo "fix sy all wall/gran $WALL yplane 0 $2"
  echo "fix grav all gravity $G vector 0 0 -1"; echo "fix nve all nve/sphere"
  echo "neighbor $SKIN bin"; echo "neigh_modify delay 0 every 1 check yes"
  echo "compute ca all contact/atom"; echo "compute nc all reduce sum c_ca"; echo "variable pc equal c_nc/2"
  echo "thermo_style custom step atoms ke v_pc"; echo "thermo_modify lost error norm no"
}
# Bulk packing fraction of a data file, as bench_bed computes it: centres between 3 R and the median height.
packing() {
  awk '/^Atoms/ { on = 1; next } /^[A-Za-z]/ { on = 0 } on && NF >= 7 { print $7 }' "$1" | sort -g |
    awk -v R="$R" -v L="$2" '{ z[NR] = $1 }
      END { n = NR; hi = z[int(n / 2) + 1]; lo = 3 * R; c = 0
            for (i = 1; i <= n; i++) if (z[i] >= lo && z[i] < hi) c++
            printf "%.4f", c * 4 / 3 * atan2(0, -1) * R ^ 3 / (L * L * (hi - lo)) }'
}

# ---------------------------------------------------------------- 5. preparation (cached)
declare -A SIDE SETTLED
# Whole periods, so that the floor is back at z = 0 at rest when the shaking stops.
SHAKE_STEPS=$(calc "q = $PREP_SHAKE_PERIODS / ($PREP_SHAKE_HZ * $PREP_DT); r = int(q + 0.5); d = q - r; if (d < 0) d = -d; printf \"%d\", (d < 1e-6 * q) ? r : -1")
[ "$SHAKE_STEPS" -ge 0 ] || die "PREP_SHAKE_PERIODS / (PREP_SHAKE_HZ x PREP_DT) is not a whole number of steps"
for n in $SIZES; do
  lat=$CACHE/lattice-$n.data set=$CACHE/settled-$n-shake${PREP_SHAKE_PERIODS}x${PREP_SHAKE_HZ}-${PREP_STEPS}x$PREP_DT-${PREP_FINE}x$DT.data
  J=$("$BENCH_BED" --grains "$n" --steps 0 --settle-steps 0 --dt "$DT" --write-lammps-data "$WORK/lattice-$n.data") ||
    die "bench_bed --write-lammps-data failed: $J"
  SIDE[$n]=$(jget box_side_m "$J")
  if [ -f "$lat" ] && [ -f "$set" ] && cmp -s "$lat" "$WORK/lattice-$n.data"; then
    say "N = $n: settled bed from the cache ($set)"
  else
    cp "$WORK/lattice-$n.data" "$lat"
    say "N = $n: preparing in LAMMPS: floor shaken $PREP_SHAKE_PERIODS periods at $PREP_SHAKE_HZ Hz ($SHAKE_STEPS steps of $PREP_DT s), then $PREP_STEPS steps of $PREP_DT s + $PREP_FINE of $DT s on the fixed floor (box side ${SIDE[$n]} m) ..."
    { lmp_head "$lat" "${SIDE[$n]}"; echo "timestep $PREP_DT"
      echo "fix shake all wall/gran $WALL zplane 0 NULL wiggle z $AMP $(calc "printf \"%.17g\", 1 / $PREP_SHAKE_HZ")"
      echo "thermo $((SHAKE_STEPS / 8))"; echo "run $SHAKE_STEPS"; echo "unfix shake"
      echo "fix floor all wall/gran $WALL zplane 0 NULL"
      echo "thermo $((PREP_STEPS / 10))"; echo "run $PREP_STEPS"
      echo "timestep $DT"; echo "thermo $PREP_FINE"; echo "run $PREP_FINE"; echo "write_data $set.tmp"
    } >"$WORK/prep-$n.in"
    lmp -in "$WORK/prep-$n.in" -log "$WORK/prep-$n.log" -echo none -nocite >/dev/null 2>&1 ||
      die "LAMMPS preparation failed: $(grep -m3 -E 'ERROR|Illegal' "$WORK/prep-$n.log")"
    mv "$set.tmp" "$set"
    cp "$WORK/prep-$n.log" "$set.log"
  fi
  SETTLED[$n]=$set
  # Sanity: atoms kept, kinetic energy per grain vs m g R, packing fraction.
  read -r atoms ke pc < <(awk '/^ *Step/ { on = 1; next } /^Loop/ { on = 0 } on && NF == 4 { a = $2; k = $3; p = $4 } END { print a, k, p }' "$set.log")
  say "N = $n settled: atoms $atoms, kinetic energy / (N m g R) = $(calc "printf \"%.3g\", $ke / ($n * $MASS * $G * $R)"), pair contacts per grain $(calc "printf \"%.2f\", $pc / $n"), bulk packing fraction $(packing "$set" "${SIDE[$n]}")"
  [ "$atoms" = "$n" ] || die "N = $n: LAMMPS lost atoms while settling ($atoms left)"
done

# ---------------------------------------------------------------- 6. timed runs, interleaved
steps_of() { if [ "$1" -le 5184 ]; then echo "$STEPS"; else echo "$STEPS_LARGE"; fi; }
lmp_timed() {  # lmp_timed N REP -> "ns_per_particle_step cpu_ns bytes_per_particle pair_contacts atoms neighbor_builds"
  local n=$1 rep=$2 k in=$WORK/timed-$1.in log=$WORK/timed-$1-$2.log
  k=$(steps_of "$n")
  { lmp_head "${SETTLED[$n]}" "${SIDE[$n]}"
    echo "fix floor all wall/gran $WALL zplane 0 NULL wiggle z $AMP $(calc "printf \"%.17g\", 1 / $FREQ")"
    echo "timestep $DT"; echo "thermo $SETTLE"; echo "run $SETTLE"; echo "thermo $k"; echo "run $k"
  } >"$in"
  pin lmp -in "$in" -log "$log" -echo none -nocite >/dev/null 2>&1 || die "LAMMPS timed run failed: $(grep -m3 -E 'ERROR|Illegal' "$log")"
  awk -v n="$n" -v k="$k" '/^Per MPI rank memory/ { mem = $(NF - 1) } /^Loop time of/ { loop = $4 } / CPU use with / { cpu = $1 + 0 } /^Neighbor list builds/ { nb = $NF }
    /^ *Step/ { on = 1; next } /^Loop/ { on = 0 } on && NF == 4 { a = $2; p = $4 }
    END { printf "%.2f %.2f %.0f %d %d %d\n", loop / (k * n) * 1e9, loop * cpu / 100 / (k * n) * 1e9, mem * 1048576 / n, p, a, nb }' "$log"
}
sd_json() {  # sd_json T N [CPU] -> bench_bed's JSON line (or its error) for T threads at N, from the settled bed
  local run=(); [ "$1" = 1 ] && run=(pin); [ -n "${3:-}" ] && run=(taskset -c "$3")
  "${run[@]}" "$BENCH_BED" --read-lammps-data "${SETTLED[$2]}" --threads "$1" --settle-steps "$SETTLE" \
    --steps "$(steps_of "$2")" --dt "$DT" --integrator "$INTEGRATOR" 2>&1
}
declare -A RES
for rep in $(seq 1 "$REPS"); do
  for n in $SIZES; do
    k=$(steps_of "$n")
    if [[ " $LMP_SIZES " == *" $n "* ]]; then
      l0=$(load); read -r ns cns bpp pc atoms nb < <(lmp_timed "$n" "$rep")
      RES[lmp,$n]+="$ns "; RES[lmpc,$n]+="$cns "; RES[lmpb,$n]=$bpp
      printf 'rep %d  LAMMPS    N = %5d  T = 1: %8s ns/particle-step wall, %8s cpu  (%d + %d steps, pair contacts %d, atoms %d, neighbour builds in the timed run %d, %s B/particle; load %s)\n' \
        "$rep" "$n" "$ns" "$cns" "$SETTLE" "$k" "$pc" "$atoms" "$nb" "$bpp" "$l0"
    fi
    [ "$LMP_ONLY" = 1 ] && continue
    threads="1"; [ "$n" = "$THREAD_N" ] && threads="1 2"
    for t in $threads; do
      l0=$(load)
      if J=$(sd_json "$t" "$n"); then
        ns=$(jget ns_per_particle_step "$J"); cns=$(jget cpu_ns_per_particle_step "$J")
        RES[sd$t,$n]+="$ns "; RES[sdc$t,$n]+="$cns "; RES[sdb$t,$n]=$(jget bytes_per_particle "$J")
        echo "$J" >>"$WORK/bench_bed.jsonl"
        printf 'rep %d  shakedem  N = %5d  T = %d: %8s ns/particle-step wall, %8s cpu  (%d + %d steps, contacts %s, %s B/particle, %s, %s; load %s)\n' \
          "$rep" "$n" "$t" "$ns" "$cns" "$SETTLE" "$k" "$(jget contacts "$J")" "$(jget bytes_per_particle "$J")" \
          "$(jget pair_search "$J")" "$(jget integrator "$J")" "$l0"
      else
        RES[sd$t,$n]="n/a"; RES[sdc$t,$n]="n/a"
        printf 'rep %d  shakedem  N = %5d  T = %d: not measured: %s\n' "$rep" "$n" "$t" "$(head -1 <<<"$J")"
      fi
    done
  done
done

# ---------------------------------------------------------------- 6b. back-to-back triples at THREAD_N
# The medians above compare runs up to a minute apart, and the host's speed drifts on that scale
# (either engine's run can be slowed by 30 %). Here LAMMPS 1 thread, shakedem 1 thread and shakedem
# 2 threads run back to back, TRIPLES times, the order reversed every other triple (ABC CBA ...), and
# each triple gives its own two ratios; printed: their median, quartiles and how many meet the goal.
run_sd() {  # run_sd T [CPU] -> ns_per_particle_step of shakedem at THREAD_N
  local J
  J=$(sd_json "$1" "$THREAD_N" "${2:-}") || die "bench_bed failed: $(head -1 <<<"$J")"
  jget ns_per_particle_step "$J"
}
TRIPLE_ONE="" TRIPLE_TWO="" TRIPLE_CAP="" TRIPLE_BEST="" TRIPLE_EFF=""
if [ "$LMP_ONLY" != 1 ] && [ "$TRIPLES" -gt 0 ] && [[ " $LMP_SIZES " == *" $THREAD_N "* ]]; then
  for tr in $(seq 1 "$TRIPLES"); do
    l0=$(load) S0=""
    if [ $((tr % 2)) = 1 ]; then
      read -r L _ < <(lmp_timed "$THREAD_N" "t$tr"); S1=$(run_sd 1)
      [ -n "$OTHER_CPU" ] && S0=$(run_sd 1 "$OTHER_CPU"); S2=$(run_sd 2)
    else
      S2=$(run_sd 2); [ -n "$OTHER_CPU" ] && S0=$(run_sd 1 "$OTHER_CPU")
      S1=$(run_sd 1); read -r L _ < <(lmp_timed "$THREAD_N" "t$tr")
    fi
    r1=$(calc "printf \"%.3f\", $L / $S1"); r2=$(calc "printf \"%.3f\", $S1 / $S2")
    TRIPLE_ONE+="$r1 "; TRIPLE_TWO+="$r2 "
    other=""
    if [ -n "$S0" ]; then
      cap=$(calc "printf \"%.3f\", 1 + $S1 / $S0"); best=$(calc "printf \"%.3f\", ($S1 < $S0 ? $S1 : $S0) / $S2")
      eff=$(calc "printf \"%.3f\", $r2 / $cap")
      TRIPLE_CAP+="$cap "; TRIPLE_BEST+="$best "; TRIPLE_EFF+="$eff "
      other=$(printf '; T=1 on CPU %s %s: capacity %s, speed-up against the faster CPU %s, efficiency %s' \
        "$OTHER_CPU" "$S0" "$cap" "$best" "$eff")
    fi
    printf 'triple %d  N = %d: LAMMPS %s, shakedem T=1 %s, T=2 %s ns/particle-step: LAMMPS / shakedem %s, 1 -> 2 threads %s%s (load %s)\n' \
      "$tr" "$THREAD_N" "$L" "$S1" "$S2" "$r1" "$r2" "$other" "$l0"
  done
fi

# ---------------------------------------------------------------- 7. summary
median() { [ "$*" = n/a ] || [ -z "$*" ] && { echo n/a; return; }; printf '%s\n' $* | sort -g | awk '{ v[NR] = $1 } END { print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2 }'; }
ratio() { if [ "$1" = n/a ] || [ "$2" = n/a ]; then echo n/a; else calc "printf \"%.2f\", $1 / $2"; fi; }
echo "== medians over $REPS repetitions (dt = $DT s, $SETTLE untimed + K timed steps from the settled bed; load at the end $(load))"
for n in $SIZES; do
  printf 'N = %5d [ns/particle-step, wall / cpu]: LAMMPS %s / %s (%s B/particle)' "$n" "$(median ${RES[lmp,$n]:-})" "$(median ${RES[lmpc,$n]:-})" "${RES[lmpb,$n]:-n/a}"
  [ "$LMP_ONLY" = 1 ] || printf ', shakedem T=1 %s / %s (%s B/particle)' "$(median ${RES[sd1,$n]:-})" "$(median ${RES[sdc1,$n]:-})" "${RES[sdb1,$n]:-n/a}"
  [ "$LMP_ONLY" = 1 ] || [ "$n" != "$THREAD_N" ] || printf ', shakedem T=2 %s / %s' "$(median ${RES[sd2,$n]:-})" "$(median ${RES[sdc2,$n]:-})"
  echo
done
n=$THREAD_N
if [ "$LMP_ONLY" != 1 ]; then
  L=$(median ${RES[lmp,$n]:-}); S1=$(median ${RES[sd1,$n]:-}); S2=$(median ${RES[sd2,$n]:-})
  echo "N = $n: LAMMPS / shakedem (1 thread) = $(ratio "$L" "$S1") wall, $(ratio "$(median ${RES[lmpc,$n]:-})" "$(median ${RES[sdc1,$n]:-})") cpu (goal >= 2); shakedem 1 -> 2 threads speed-up (wall) = $(ratio "$S1" "$S2") (goal >= 1.7)"
  if [[ " $SIZES " == *" 10000 "* && " $SIZES " == *" 20000 "* ]]; then
    a=$(median ${RES[sd1,10000]:-}); b=$(median ${RES[sd1,20000]:-})
    [ "$a" = n/a ] || [ "$b" = n/a ] && echo "shakedem per-step time 20000 / 10000: n/a" ||
      echo "shakedem per-step time 20000 / 10000 = $(calc "printf \"%.2f\", $b * 20000 / ($a * 10000)") (goal <= 2.2)"
  fi
fi
if [[ " $LMP_SIZES " == *" 10000 "* && " $LMP_SIZES " == *" 20000 "* ]]; then
  a=$(median ${RES[lmp,10000]:-}); b=$(median ${RES[lmp,20000]:-})
  echo "LAMMPS per-step time 20000 / 10000 = $(calc "printf \"%.2f\", $b * 20000 / ($a * 10000)")"
fi
quartiles() { printf '%s\n' $* | sort -g | awk '{ v[NR] = $1 } END { q1 = v[int((NR + 3) / 4)]; q3 = v[NR + 1 - int((NR + 3) / 4)]; printf "%.3f (quartiles %.3f / %.3f)", (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2, q1, q3 }'; }
meets() { printf '%s\n' $2 | awk -v g="$1" '$1 >= g { k++ } END { printf "%d of %d", k, NR }'; }
if [ -n "$TRIPLE_ONE" ]; then
  echo "back-to-back triples at N = $THREAD_N: LAMMPS / shakedem (1 thread) $(quartiles $TRIPLE_ONE), >= 2 in $(meets 2 "$TRIPLE_ONE"); 1 -> 2 threads $(quartiles $TRIPLE_TWO), >= 1.7 in $(meets 1.7 "$TRIPLE_TWO")"
  [ -z "$TRIPLE_CAP" ] ||
    echo "the two CPUs in the triples: capacity (1 + t_pin / t_other) $(quartiles $TRIPLE_CAP); speed-up against the faster CPU $(quartiles $TRIPLE_BEST), >= 1.7 in $(meets 1.7 "$TRIPLE_BEST"); efficiency (speed-up / capacity) $(quartiles $TRIPLE_EFF)"
fi
