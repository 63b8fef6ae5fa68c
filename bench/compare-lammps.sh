#!/usr/bin/env bash
# bench/compare-lammps.sh: shakedem against LAMMPS (GRANULAR package) on the same vibrated column.
#
#   bench/compare-lammps.sh            # defaults: N = 20 balls, A = 1 mm, 3 timing repetitions
#   BALLS=20 AMPLITUDE=1e-3 TIMING_FREQ=10 REPS=3 ONSET=1 KEEP=0 bench/compare-lammps.sh
#
# What it does
#   1. Installs Debian's lammps with apt-get if `lmp` is missing (as root), checks for the
#      GRANULAR styles, builds shakedem (target shakedem_cli) if build/release/shakedem is missing.
#   2. Reads every physical parameter from shakedem's own default scenario (`shakedem scenario`,
#      the paper's Table 1) and maps it onto LAMMPS' parameters (mapping below). The mapping is
#      not trusted blindly: `run 0` probes of one pair contact and one wall contact measure the
#      force the installed LAMMPS computes and the script rescales its E and eta_n0 inputs until
#      LAMMPS' normal force equals shakedem's law to 1e-9 (elastic part, damping part, the clamp)
#      and its tangential force equals gamma_t v_t at the reference overlap (see below).
#   3. Timing: the same column (N balls at the analytic static equilibrium, plate driven by
#      wiggle A (1 - cos w t) at TIMING_FREQ), 1 s = 1e6 steps at dt = 1e-6 s, run by both
#      programs back to back, REPS times, whole processes timed. Prints time per step, the ratio
#      (LAMMPS / shakedem) per repetition and min / median, plus the top ball's height in both
#      runs every 0.1 s (the two programs must simulate the same motion).
#   4. Onset: `shakedem onset SCENARIO --protocol wiggle --json`, and the same search driven from
#      here with one LAMMPS process per frequency, settings from the scenario's [onset] section:
#      abrupt wiggle start, run length abrupt_periods = 3 drive periods, scan upward from
#      fmin = 6 Hz in scan_step = 0.5 Hz steps, then bisection to tolerance = 0.01 Hz; a run "separates" when the gap between the top two balls,
#      |r_N - r_(N-1)| - 2R, becomes > 0 (fix halt on an equal-style variable). The two onsets
#      must agree within 0.1 Hz.
#   Exit code 0 when both checks pass (same motion within MOTION_TOL_NM = 10 nm, onsets within
#   0.1 Hz), 1 when one fails, 2 on a setup error. Options (environment): BALLS, AMPLITUDE,
#   TIMING_FREQ, TIMING_DURATION, REPS, ONSET (0 = timings only), LMP_SCAN_START (shortcut:
#   start LAMMPS' scan there; printed), SHAKEDEM (binary), KEEP (1 = keep the work folder).
# Output: the results on stdout, progress and the calibration on stderr. Apart from building
#   shakedem when it is missing, the script writes only into its temporary work folder; to keep a
#   log, redirect it outside bench/, e.g.
#   mkdir -p build/bench-logs && bench/compare-lammps.sh 2>&1 | tee build/bench-logs/column.txt
#   The current numbers are in bench/RESULTS.md.
#
# Parameter mapping (shakedem -> LAMMPS 29Sep2021 as packaged by Debian bookworm; derivation in
# bench/RESULTS.md). Symbols: Y Young's modulus, nu Poisson ratio, R radius, m = (4/3) pi R^3 density,
# E* = Y / (2 (1 - nu^2)) (two grains of one material; shakedem also uses it grain-plate),
# A_d dissipative constant [s], gamma_t tangential damping [kg/s], mu friction.
#
#   shakedem (docs/model.md)                      LAMMPS
#   F_n = rho (xi^(3/2) + A_d sqrt(xi) dxi/dt),   pair_style granular
#   rho = (4/3) E* sqrt(R_eff), clamped >= 0      pair_coeff * * hertz/material E eta_n0 nu
#                                                   tangential linear_nohistory x_gt mu
#                                                   damping viscoelastic limit_damping
#     LAMMPS doc (pair_granular): F_ne = (4/3) E_eff R_eff^(1/2) delta^(3/2),
#       E_eff = ((1-nu_i^2)/E_i + (1-nu_j^2)/E_j)^(-1)          -> E = Y gives E_eff = E*
#     damping viscoelastic: F_n,damp = -eta_n v_n,rel, eta_n = eta_n0 a m_eff, a = sqrt(R_eff delta)
#       -> eta_n0 m_eff sqrt(R_eff) sqrt(xi) dxi/dt = (4/3) E* sqrt(R_eff) A_d sqrt(xi) dxi/dt
#       -> eta_n0 = (4/3) E* A_d / m_eff          [1/(s m)]; R_eff cancels.
#          grain-grain m_eff = m/2:  eta_n0 = (8/3) E* A_d / m
#     limit_damping: total normal force clamped at 0 = shakedem's clamp_attractive = true.
#   wall (plate, tube): fix wall/gran granular with the same model, R_eff = R, m_eff = m
#       -> eta_n0,wall = (4/3) E* A_d / m  (half the pair value)
#     E: the installed LAMMPS computes the wall's E_eff as E / (2 (1 - nu)) (fix_wall_gran.cpp:
#       normal_coeffs[0] = Emod/(2*(1-poiss))*FOURTHIRDS), not E / (2 (1 - nu^2)) as for a pair
#       and as later LAMMPS documents. To get E_eff = E* the wall needs E_wall = Y / (1 + nu).
#       The probes below measure this instead of assuming it (a newer LAMMPS gives E_wall = Y).
#   Haff-Werner F_t = -sign(v_t) min(gamma_t |v_t|, mu F_n+)
#     LAMMPS linear_nohistory: F_t = -min(mu F_n0, |eta_t v_t,rel|) t, eta_t = x_gt eta_n
#       (the tangential damping is x_gt times the normal damping coefficient of the chosen
#       damping model). With damping viscoelastic, eta_t = x_gt rho A_d sqrt(xi) grows with the
#       overlap, so a constant gamma_t has NO exact LAMMPS equivalent. x_gt is chosen so that
#       eta_t = gamma_t at a reference overlap: the static overlap of the top contact (pairs) and
#       of the plate contact (walls). In this benchmark every centre is on x = 0, gravity and
#       the drive are along y: tangential velocities and rotations stay exactly 0 in both codes
#       (checked below: max |x| and |omega| in LAMMPS), so the tangential law does not act.
#   mass, inertia: set mass m (the sphere's, also in 2D), fix nve/sphere (I = 2/5 m R^2).
#   integrator: shakedem Gear-5 (c0 = 19/90); LAMMPS velocity Verlet (fix nve/sphere).
#     The only intended difference; both at the same dt.
#   plate: fix wall/gran ... yplane 0 NULL wiggle y A 1/f  (position A - A cos(w t), the wall's
#     velocity A w sin(w t)) = shakedem's `wiggle` drive. Tube: xplane -(R+c) (R+c), c = 0.1 mm.
set -euo pipefail

ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
SHAKEDEM=${SHAKEDEM:-$ROOT/build/release/shakedem}
BALLS=${BALLS:-20}
AMPLITUDE=${AMPLITUDE:-1e-3}      # plate amplitude [m]
TIMING_FREQ=${TIMING_FREQ:-10}    # drive frequency of the timing runs [Hz] (below the onset)
TIMING_DURATION=${TIMING_DURATION:-1}  # [s]: 1e6 steps at 1e-6 s
REPS=${REPS:-3}
ONSET=${ONSET:-1}                 # 0: timings only
LMP_SCAN_START=${LMP_SCAN_START:-}  # shortcut: start LAMMPS' scan here instead of FMIN (printed)
KEEP=${KEEP:-0}                   # 1: keep the work folder
NPROC=$(nproc --all 2>/dev/null || getconf _NPROCESSORS_ONLN)
export OMP_NUM_THREADS=1   # LAMMPS is run serially (1 MPI rank, 1 thread)

say() { printf '[compare-lammps] %s\n' "$*" >&2; }
die() { say "ERROR: $*"; exit 2; }
calc() { awk "BEGIN { $1 }"; }                       # calc 'printf "%.17g", 1/3'
num() { awk -v a="$1" -v op="$2" -v b="$3" 'BEGIN { exit !((op == "<" && a < b) || (op == "<=" && a <= b) || (op == ">" && a > b) || (op == ">=" && a >= b)) }'; }
now() { date +%s.%N; }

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
for style in granular wall/gran nve/sphere enforce2d halt; do
  grep -qw -- "$style" <<<"$LMP_HELP" || die "this lmp lacks the style $style (GRANULAR package)"
done
LMP_VERSION=$(sed -n 's/.*Parallel Simulator - \(.*\)$/\1/p' <<<"$LMP_HELP" | head -1)
if [ ! -x "$SHAKEDEM" ]; then
  say "building shakedem ($SHAKEDEM missing)"
  [ "$(id -u)" -eq 0 ] && make -C "$ROOT" deps >&2
  (cd "$ROOT" && cmake --preset release >&2 && cmake --build --preset release -j "$NPROC" --target shakedem_cli >&2)
  [ -x "$SHAKEDEM" ] || die "could not build $SHAKEDEM"
fi
command -v awk >/dev/null || die "awk is missing"

WORK=$(mktemp -d "${TMPDIR:-/tmp}/compare-lammps.XXXXXX")
if [ "$KEEP" = 1 ]; then say "work folder: $WORK"; else trap 'rm -rf "$WORK"' EXIT; fi

say "machine: $NPROC cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2- | sed 's/^ *//'); $(date -u '+%Y-%m-%d %H:%M UTC'); load average $(cut -d' ' -f1-3 /proc/loadavg)"
say "lammps: ${LMP_VERSION:-unknown version} ($(command -v lmp)); shakedem: $SHAKEDEM ($("$SHAKEDEM" --version 2>/dev/null || echo '?'))"

# ---------------------------------------------------------------- 2. parameters from shakedem
SCEN=$WORK/scenario.toml
"$SHAKEDEM" scenario | sed -e 's/^interval_s = .*/interval_s = 0.1  # run: time between rows of series.csv/' >"$SCEN"
get() {  # get SECTION KEY
  awk -v s="[$1]" -v k="$2" '
    /^\[/ { sec = $1 } 
    sec == s && $1 == k { v = $3; gsub(/"/, "", v); print v; exit }' "$SCEN"
}
R=$(get grains radius_m); DENS=$(get grains density_kg_m3); Y=$(get grains young_pa); NU=$(get grains poisson)
AD=$(get contact dissipation_s); MU=$(get contact friction); GT=$(get contact tangential_damping_kg_s)
DT=$(get integrator dt_s); G=$(get gravity g_m_s2); CLEAR=$(get tube clearance_m)
[ "$(get contact normal)" = hertz_brilliantov ] || die "scenario normal law is not hertz_brilliantov"
[ "$(get contact tangential)" = haff_werner ] || die "scenario tangential law is not haff_werner"
[ "$(get contact clamp_attractive)" = true ] || die "scenario clamp_attractive is not true"
[ "$(get contact restitution)" = 0 ] || die "scenario sets A_d by a restitution; this script maps dissipation_s"
[ "$(get grains inertia)" = sphere ] || die "scenario inertia is not sphere"
[ "$(get tube enabled)" = true ] || die "scenario has no tube"
INTEGRATOR=$(get integrator kind)
# The onset search settings, the same for both programs (shakedem gets the same scenario file).
FMIN=$(get onset fmin_hz); FMAX=$(get onset fmax_hz); TOL=$(get onset tolerance_hz)
SCAN_STEP=$(get onset scan_step_hz); PERIODS=$(get onset abrupt_periods)
[ -n "$PERIODS" ] || die "scenario has no [onset] abrupt_periods"
[ "$(get onset duration_s)" = 0 ] || die "scenario sets [onset] duration_s; this script uses abrupt_periods"
[ "$BALLS" -ge 2 ] || die "BALLS must be >= 2 (the separation is that of the top two balls)"
grep -q '^interval_s = 0.1 ' "$SCEN" || die "could not set [output] interval_s in the scenario"

# Derived numbers (awk, double precision). m, E*, rho, eta_n0 (analytic), equilibrium.
eval "$(awk -v R="$R" -v D="$DENS" -v Y="$Y" -v nu="$NU" -v Ad="$AD" -v g="$G" -v N="$BALLS" 'BEGIN {
  pi = atan2(0, -1); m = 4 / 3 * pi * R ^ 3 * D; Es = Y / (2 * (1 - nu * nu))
  rp = 4 / 3 * Es * sqrt(R / 2); rw = 4 / 3 * Es * sqrt(R)
  printf "MASS=%.17g ESTAR=%.17g RHO_P=%.17g RHO_W=%.17g\n", m, Es, rp, rw
  printf "ETA_P0=%.17g ETA_W0=%.17g\n", 4 / 3 * Es * Ad / (m / 2), 4 / 3 * Es * Ad / m
  y = 0; pos = ""
  for (k = 0; k < N; k++) {
    load = (N - k) * m * g; rho = (k == 0) ? rw : rp; xi = exp(2 / 3 * log(load / rho))
    if (k == 0) XI0 = xi; if (k == N - 1) XITOP = xi
    y += (k == 0 ? R : 2 * R) - xi; pos = pos sprintf(" %.17g", y)
  }
  printf "XI_PLATE=%.17g XI_TOP=%.17g YPOS=\"%s\"\n", XI0, XITOP, pos
}')"
say "column: N = $BALLS (shakedem integrator $INTEGRATOR), R = $R m, m = $(calc "printf \"%.6g\", $MASS") kg, E* = $(calc "printf \"%.6g\", $ESTAR") Pa, A_d = $AD s, gamma_t = $GT kg/s, mu = $MU, dt = $DT s, g = $G"
say "static overlaps: plate $(calc "printf \"%.4g\", $XI_PLATE") m, top contact $(calc "printf \"%.4g\", $XI_TOP") m"

# ---------------------------------------------------------------- 3. probes: calibrate the mapping
# One contact, `run 0`, no gravity: the force LAMMPS computes on the upper body. Several probes
# go into one LAMMPS process, separated by `clear`; each prints "PROBE TAG fx fy".
# probe_block TAG KIND E ETA X XI U VT ; KIND = pair (two balls) or wall (a ball on a yplane wall)
probe_block() {
  local tag=$1 kind=$2 e=$3 eta=$4 x=$5 xi=$6 u=$7 vt=$8 id
  echo "clear"; echo "units si"; echo "dimension 2"; echo "atom_style sphere"; echo "atom_modify map array"
  echo "boundary f f p"; echo "newton off"; echo "comm_modify vel yes"
  echo "region box block -0.1 0.1 -0.1 0.2 -0.5 0.5"; echo "create_box 1 box"
  if [ "$kind" = pair ]; then
    echo "create_atoms 1 single 0 0 0"
    echo "create_atoms 1 single 0 $(calc "printf \"%.17g\", 2 * $R - $xi") 0"
    echo "pair_style granular"
    echo "pair_coeff * * hertz/material $e $eta $NU tangential linear_nohistory $x $MU damping viscoelastic limit_damping"
    id=2
  else
    echo "create_atoms 1 single 0 $(calc "printf \"%.17g\", $R - $xi") 0"
    echo "pair_style granular"
    echo "pair_coeff * * hertz/material $Y $ETA_P0 $NU tangential linear_nohistory 0 $MU damping viscoelastic limit_damping"
    echo "fix w all wall/gran granular hertz/material $e $eta $NU tangential linear_nohistory $x $MU damping viscoelastic limit_damping yplane 0 NULL"
    id=1
  fi
  echo "set atom * diameter $(calc "printf \"%.17g\", 2 * $R")"; echo "set atom * mass $MASS"
  echo "velocity all set 0 0 0"; echo "set atom $id vx $vt vy $(calc "printf \"%.17g\", -($u)")"
  echo "neighbor $(calc "printf \"%.17g\", 0.2 * $R") bin"
  echo "fix nve all nve/sphere"; echo "fix 2d all enforce2d"; echo "timestep $DT"
  echo "thermo_style custom step"; echo "run 0"
  echo "print \"PROBE $tag \$(fx[$id]:%.17g) \$(fy[$id]:%.17g)\""
}
run_probes() {  # run_probes FILE -> PROBE lines, stored in PROBES
  local out
  out=$(lmp -in "$1" -log none -echo none -nocite 2>&1) || true
  PROBES=$(grep '^PROBE' <<<"$out") || die "LAMMPS probe failed: $(grep -m2 -E 'ERROR|Illegal' <<<"$out")"
}
pf() { awk -v t="$1" -v c="$2" '$2 == t { print $(c + 2) }' <<<"$PROBES"; }   # pf TAG 1|2 -> fx|fy
relerr() { calc "a = $1; b = $2; d = a - b; if (d < 0) d = -d; if (b < 0) b = -b; printf \"%.3g\", d / b"; }
XI_P=1e-6 U_P=0.05 VT_P=1e-3
# Targets: shakedem's forces at overlap XI_P, approach speed U_P; tangential at the reference overlap.
EL_pair=$(calc "printf \"%.17g\", $RHO_P * $XI_P ^ 1.5"); D_pair=$(calc "printf \"%.17g\", $RHO_P * $AD * sqrt($XI_P) * $U_P")
EL_wall=$(calc "printf \"%.17g\", $RHO_W * $XI_P ^ 1.5"); D_wall=$(calc "printf \"%.17g\", $RHO_W * $AD * sqrt($XI_P) * $U_P")
FT=$(calc "printf \"%.17g\", $GT * $VT_P")
say "calibrating the LAMMPS parameters against shakedem's force law (run 0 probes)"
# Pass 1, the analytic mapping with E = Y and x = 1: elastic, elastic + damping, tangential.
{
  probe_block pe pair "$Y" "$ETA_P0" 1 "$XI_P" 0 0; probe_block pd pair "$Y" "$ETA_P0" 1 "$XI_P" "$U_P" 0
  probe_block pt pair "$Y" "$ETA_P0" 1 "$XI_TOP" 0 "$VT_P"
  probe_block we wall "$Y" "$ETA_W0" 1 "$XI_P" 0 0; probe_block wd wall "$Y" "$ETA_W0" 1 "$XI_P" "$U_P" 0
  probe_block wt wall "$Y" "$ETA_W0" 1 "$XI_PLATE" 0 "$VT_P"
} >"$WORK/probe1.in"
run_probes "$WORK/probe1.in"
for k in pair wall; do
  c=${k:0:1}; el=EL_$k d=D_$k eta0=$([ $k = pair ] && echo "$ETA_P0" || echo "$ETA_W0")
  # Linear in E (elastic part) and in eta_n0 (damping part), and the tangential force in x.
  printf -v "E_$k" '%s' "$(calc "printf \"%.17g\", $Y * ${!el} / $(pf ${c}e 2)")"
  printf -v "ETA_$k" '%s' "$(calc "printf \"%.17g\", $eta0 * ${!d} / ($(pf ${c}d 2) - $(pf ${c}e 2))")"
  printf -v "X_$k" '%s' "$(calc "f = $(pf ${c}t 1); if (f < 0) f = -f; printf \"%.17g\", $FT / f")"
done
# Pass 2, the calibrated values: normal force with damping, tangential force, and the clamp
# (separating at 1 m/s the raw force is attractive: both force components must be exactly 0).
{
  probe_block pn pair "$E_pair" "$ETA_pair" "$X_pair" "$XI_P" "$U_P" 0
  probe_block pt pair "$E_pair" "$ETA_pair" "$X_pair" "$XI_TOP" 0 "$VT_P"
  probe_block pc pair "$E_pair" "$ETA_pair" "$X_pair" "$XI_P" -1 "$VT_P"
  probe_block wn wall "$E_wall" "$ETA_wall" "$X_wall" "$XI_P" "$U_P" 0
  probe_block wt wall "$E_wall" "$ETA_wall" "$X_wall" "$XI_PLATE" 0 "$VT_P"
  probe_block wc wall "$E_wall" "$ETA_wall" "$X_wall" "$XI_P" -1 "$VT_P"
} >"$WORK/probe2.in"
run_probes "$WORK/probe2.in"
for k in pair wall; do
  c=${k:0:1}; el=EL_$k d=D_$k e=E_$k eta=ETA_$k x=X_$k
  t=$(relerr "$(pf ${c}n 2)" "$(calc "printf \"%.17g\", ${!el} + ${!d}")")
  num "$t" "<" 1e-9 || die "$k normal force after calibration off by $t (relative)"
  t2=$(relerr "$(pf ${c}t 1 | tr -d -)" "$FT")
  num "$t2" "<" 1e-9 || die "$k tangential force after calibration off by $t2 (relative)"
  [ "$(pf ${c}c 1)" = 0 ] && [ "$(pf ${c}c 2)" = 0 ] || die "$k: LAMMPS does not clamp the attractive normal force"
  eta0=$([ $k = pair ] && echo "$ETA_P0" || echo "$ETA_W0")
  say "$k: E = ${!e} Pa (= Y x $(calc "printf \"%.10g\", ${!e} / $Y")), eta_n0 = ${!eta} 1/(s m) (analytic (4/3) E* A_d / m_eff = $eta0), x_gamma_t = ${!x}; check: normal force off by $t, tangential by $t2, clamp ok"
done

# ---------------------------------------------------------------- 4. the column in LAMMPS
# column_input FILE FREQ STEPS HALT THERMO_EVERY
column_input() {
  local file=$1 f=$2 steps=$3 halt=$4 every=$5 half ymax k=0 y
  half=$(calc "printf \"%.17g\", $R + $CLEAR")
  ymax=$(calc "printf \"%.17g\", 2 * $R * $BALLS + 0.2")
  {
    echo "# shakedem column: N = $BALLS, wiggle A = $AMPLITUDE m at f = $f Hz, $steps steps of $DT s"
    echo "units si"; echo "dimension 2"; echo "atom_style sphere"; echo "atom_modify map array"
    echo "boundary f f p"; echo "newton off"; echo "comm_modify vel yes"
    echo "region box block $(calc "printf \"%.17g %.17g\", -2 * $half, 2 * $half") -0.05 $ymax -0.5 0.5"
    echo "create_box 1 box"
    for y in $YPOS; do echo "create_atoms 1 single 0 $y 0"; done
    echo "set atom * diameter $(calc "printf \"%.17g\", 2 * $R")"; echo "set atom * mass $MASS"
    echo "velocity all set 0 0 0"
    echo "pair_style granular"
    echo "pair_coeff * * hertz/material $E_pair $ETA_pair $NU tangential linear_nohistory $X_pair $MU damping viscoelastic limit_damping"
    local wall="granular hertz/material $E_wall $ETA_wall $NU tangential linear_nohistory $X_wall $MU damping viscoelastic limit_damping"
    echo "fix plate all wall/gran $wall yplane 0 NULL wiggle y $AMPLITUDE $(calc "printf \"%.17g\", 1 / $f")"
    echo "fix tube all wall/gran $wall xplane -$half $half"
    echo "fix grav all gravity $G vector 0 -1 0"
    echo "fix nve all nve/sphere"; echo "fix 2d all enforce2d"
    echo "neighbor $(calc "printf \"%.17g\", 0.2 * $R") bin"; echo "neigh_modify delay 0 every 1 check yes"
    echo "timestep $DT"
    echo "variable gap equal sqrt((x[$BALLS]-x[$((BALLS - 1))])^2+(y[$BALLS]-y[$((BALLS - 1))])^2)-$(calc "printf \"%.17g\", 2 * $R")"
    echo "variable ytop equal y[$BALLS]"
    echo "variable ax atom abs(x)"; echo "compute om all property/atom omegaz"; echo "variable aw atom abs(c_om)"
    echo "compute xabs all reduce max v_ax"; echo "compute wabs all reduce max v_aw"
    echo "thermo_style custom step v_ytop v_gap c_xabs c_wabs"; echo "thermo_modify format float %.12g"
    echo "thermo $every"
    [ "$halt" = 1 ] && echo "fix halt all halt 1 v_gap > 0.0 error soft message no"
    echo "run $steps"
    echo "print \"RESULT step=\$(step) gap=\$(v_gap:%.6g)\""
  } >"$file"
}
steps_for() {  # shakedem's Simulation::steps_for: nearest integer if within 1e-9, else ceil
  calc "q = $1 / $DT; r = int(q + 0.5); d = q - r; if (d < 0) d = -d; m = r > 1 ? r : 1; if (d <= 1e-9 * m) printf \"%d\", r; else { c = int(q); if (c < q) c++; printf \"%d\", c }"
}

# ---------------------------------------------------------------- 5. timing
TSTEPS=$(steps_for "$TIMING_DURATION")
column_input "$WORK/timing.in" "$TIMING_FREQ" "$TSTEPS" 0 100000
TIMEFORMAT='%R %U %S'
timed() {  # timed OUT CMD... -> "wall user sys" on stdout, output of CMD to OUT
  local out=$1; shift
  { time "$@" >"$out" 2>&1; } 2>&1 | tail -1
}
SD_CMD=("$SHAKEDEM" run "$SCEN" --balls "$BALLS" --amplitude "$AMPLITUDE" --frequency "$TIMING_FREQ"
        --duration "$TIMING_DURATION" --protocol wiggle)
# `shakedem run` can draw figures with gnuplot: not part of the simulation, so it gets
# --no-figures when the binary has that option.
SD_RUN_HELP=$("$SHAKEDEM" run --help 2>/dev/null || true)
if grep -q -- '--no-figures' <<<"$SD_RUN_HELP"; then SD_CMD+=(--no-figures); fi
LMP_CMD=(lmp -in "$WORK/timing.in" -log none -echo none -nocite)
say "timing: $TSTEPS steps, N = $BALLS, wiggle A = $AMPLITUDE m at $TIMING_FREQ Hz; $REPS repetitions, shakedem then LAMMPS"
say "  shakedem: ${SD_CMD[*]} --out DIR"
say "  lammps:   lmp -in timing.in -log none -echo none -nocite"
RATIOS=() CPU_RATIOS=() LOOP_RATIOS=() SD_US=() LMP_US=() SD_CPU=() LMP_CPU=()
for rep in $(seq 1 "$REPS"); do
  rm -rf "$WORK/sd$rep"
  read -r sw su ss < <(timed "$WORK/sd$rep.out" "${SD_CMD[@]}" --out "$WORK/sd$rep")
  grep -q 'rows to' "$WORK/sd$rep.out" || die "shakedem run failed: $(cat "$WORK/sd$rep.out")"
  read -r lw lu ls < <(timed "$WORK/lmp$rep.out" "${LMP_CMD[@]}")
  grep -q '^RESULT' "$WORK/lmp$rep.out" || die "LAMMPS run failed: $(grep -m3 -E 'ERROR|Illegal' "$WORK/lmp$rep.out")"
  sd=$(calc "printf \"%.4f\", $sw / $TSTEPS * 1e6"); lm=$(calc "printf \"%.4f\", $lw / $TSTEPS * 1e6")
  sdc=$(calc "printf \"%.4f\", ($su + $ss) / $TSTEPS * 1e6"); lmc=$(calc "printf \"%.4f\", ($lu + $ls) / $TSTEPS * 1e6")
  r=$(calc "printf \"%.2f\", $lw / $sw")
  loop=$(awk '/^Loop time of/ { print $4 }' "$WORK/lmp$rep.out")
  SD_US+=("$sd") LMP_US+=("$lm") RATIOS+=("$r") SD_CPU+=("$sdc") LMP_CPU+=("$lmc")
  CPU_RATIOS+=("$(calc "printf \"%.2f\", ($lu + $ls) / ($su + $ss)")") LOOP_RATIOS+=("$(calc "printf \"%.2f\", $loop / $sw")")
  printf 'rep %d: shakedem %s us/step (cpu %s), LAMMPS %s us/step (cpu %s; its own loop time %s us/step), ratio LAMMPS/shakedem %s (cpu %s)\n' \
    "$rep" "$sd" "$sdc" "$lm" "$lmc" "$(calc "printf \"%.4f\", $loop / $TSTEPS * 1e6")" "$r" "${CPU_RATIOS[-1]}"
done
stats() { printf '%s\n' "$@" | sort -g | awk '{ v[NR] = $1 } END { printf "min %s, median %s", v[1], (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2 }'; }
echo "time per step, whole process, wall [us]: shakedem $(stats "${SD_US[@]}"); LAMMPS $(stats "${LMP_US[@]}")"
echo "time per step, whole process, cpu (user+sys) [us]: shakedem $(stats "${SD_CPU[@]}"); LAMMPS $(stats "${LMP_CPU[@]}")"
echo "ratio LAMMPS/shakedem, whole processes, wall, same repetition: $(stats "${RATIOS[@]}")"
echo "ratio LAMMPS/shakedem, whole processes, cpu, same repetition: $(stats "${CPU_RATIOS[@]}")"
echo "ratio LAMMPS' own loop time / shakedem whole process, wall: $(stats "${LOOP_RATIOS[@]}")"
# Same motion? The top ball's height every 0.1 s in both (shakedem series.csv, LAMMPS thermo).
# Gear-5 and velocity Verlet differ by < 1 nm here; a factor 2 in the wall's damping gives 37 nm,
# E_wall = Y (the documented convention, wrong for this LAMMPS) 2.6 um: tolerance 10 nm.
MOTION_TOL_NM=${MOTION_TOL_NM:-10}
STATUS=0
MOTION=$(paste <(awk -F, -v c=$((BALLS + 2)) 'NR > 1 { printf "%.9g %.12g\n", $1, $c }' "$WORK/sd1/series.csv") \
      <(awk '/^ *Step/ { on = 1; next } /^Loop/ { on = 0 } on && NF >= 3 { print $2, $3 }' "$WORK/lmp1.out") |
  awk '{ d = ($2 - $3) * 1e9; if (d < 0) d = -d; if (d >= mx) { mx = d; at = $1 } n++ } END { printf "%d %.3g %s", n, mx, at }')
read -r n mx at <<<"$MOTION"
if num "$mx" "<=" "$MOTION_TOL_NM"; then verdict=PASS; else verdict=FAIL; STATUS=1; fi
echo "same motion: top ball height at $n times (every 0.1 s): max |shakedem - LAMMPS| = $mx nm (t = $at s), tolerance $MOTION_TOL_NM nm: $verdict"
awk '/^ *Step/ { on = 1; next } /^Loop/ { on = 0 } on && NF >= 5 { if ($4 > x) x = $4; if ($5 > w) w = $5 }
  END { printf "LAMMPS symmetry check (must be 0): max |x| = %g m, max |omega_z| = %g rad/s over the samples\n", x, w }' "$WORK/lmp1.out"

# ---------------------------------------------------------------- 6. onsets
[ "$ONSET" = 1 ] || exit "$STATUS"
say "onset, shakedem: $SHAKEDEM onset scenario.toml --protocol wiggle --balls $BALLS --amplitude $AMPLITUDE --json"
t0=$(now)
SD_JSON=$("$SHAKEDEM" onset "$SCEN" --protocol wiggle --balls "$BALLS" --amplitude "$AMPLITUDE" --json 2>/dev/null)
SD_WALL=$(calc "printf \"%.1f\", $(now) - $t0")
jget() { sed -n "s/.*\"$1\": \([^,}]*\).*/\1/p" <<<"$SD_JSON"; }
SD_FC=$(jget critical_frequency_hz); SD_LO=$(jget bracket_low_hz)
say "shakedem: onset $SD_FC Hz (bracket [$SD_LO, $SD_FC]), $(jget runs) runs, $(jget steps) steps, ${SD_WALL} s"

LMP_RUNS=0 LMP_STEPS=0
lmp_at() {  # lmp_at F -> sets DETACHED (0/1)
  local f=$1 steps file=$WORK/onset.in line st
  steps=$(steps_for "$(calc "printf \"%.17g\", $PERIODS / $f")")
  column_input "$file" "$f" "$steps" 1 0
  line=$(lmp -in "$file" -log none -echo none -nocite 2>&1 | grep '^RESULT') || die "LAMMPS failed at $f Hz"
  st=$(sed 's/.*step=\([0-9]*\).*/\1/' <<<"$line")
  LMP_RUNS=$((LMP_RUNS + 1)) LMP_STEPS=$((LMP_STEPS + st))
  if [ "$st" -lt "$steps" ]; then DETACHED=1; else DETACHED=0; fi
  say "  lammps f = $f Hz: $([ $DETACHED = 1 ] && echo "separates at t = $(calc "printf \"%.6f\", $st * $DT") s" || echo "no separation in $steps steps")"
}
t0=$(now)
start=${LMP_SCAN_START:-$FMIN}
[ -n "$LMP_SCAN_START" ] && say "SHORTCUT: LAMMPS scan starts at $start Hz instead of fmin = $FMIN Hz"
say "onset, LAMMPS: scan from $start Hz in $SCAN_STEP Hz steps, then bisection to $TOL Hz (runs of $PERIODS periods)"
LMP_FC="" LMP_LO=""
prev=$start
lmp_at "$prev"
if [ "$DETACHED" = 1 ]; then
  say "LAMMPS already separates at $prev Hz: onset below the scan start"
else
  while :; do
    if num "$prev" ">=" "$FMAX"; then say "LAMMPS: no separation up to $FMAX Hz"; break; fi
    f=$(calc "a = $prev + $SCAN_STEP; printf \"%.17g\", a < $FMAX ? a : $FMAX")
    lmp_at "$f"
    if [ "$DETACHED" = 1 ]; then
      lo=$prev hi=$f
      while num "$(calc "printf \"%.17g\", $hi - $lo")" ">" "$TOL"; do
        mid=$(calc "printf \"%.17g\", 0.5 * ($lo + $hi)")
        lmp_at "$mid"
        if [ "$DETACHED" = 1 ]; then hi=$mid; else lo=$mid; fi
      done
      LMP_FC=$hi LMP_LO=$lo
      break
    fi
    prev=$f
  done
fi
LMP_WALL=$(calc "printf \"%.1f\", $(now) - $t0")
echo "onset (wiggle, N = $BALLS, A = $AMPLITUDE m): shakedem $SD_FC Hz [bracket $SD_LO-$SD_FC], $(jget runs) runs, $(jget steps) steps, ${SD_WALL} s wall"
echo "onset (wiggle, N = $BALLS, A = $AMPLITUDE m): LAMMPS   ${LMP_FC:-none} Hz [bracket ${LMP_LO:-?}-${LMP_FC:-?}], $LMP_RUNS runs, $LMP_STEPS steps, ${LMP_WALL} s wall"
if [ -z "$LMP_FC" ] || [ -z "$SD_FC" ]; then echo "onsets: FAIL (one search found no onset)"; exit 1; fi
DIFF=$(calc "d = $LMP_FC - $SD_FC; printf \"%.4f\", d < 0 ? -d : d")
if num "$DIFF" "<=" 0.1; then echo "onsets agree: |difference| = $DIFF Hz <= 0.1 Hz: PASS"
else echo "onsets differ: |difference| = $DIFF Hz > 0.1 Hz: FAIL"; STATUS=1; fi
say "load average at the end: $(cut -d' ' -f1-3 /proc/loadavg)"
exit "$STATUS"
