# shakedem: restitution of a head-on collision of two equal grains against the
# impact speed, from collision.csv (the simulated collisions) and
# collision_theory.csv (the theory's curve) (`shakedem run COLLISION.toml --out DIR`).
#
# Run in the folder (shakedem copies this script to DIR/plots/):
#   gnuplot -c plots/collision.gp hertz_brilliantov 0.0125 3e-06 clamped 1
# ARG1  normal law, ARG2 grain radius R [m], ARG3 A_d [s] ("" for a law without
#       one), ARG4 clamped or unclamped: for the title
# ARG5  1: draw the theory curve of collision_theory.csv; 0: the law has no theory
# Writes collision_restitution.{png,svg}: the simulated restitution at each
# impact speed (points) and the theory's (line: viscoelastic Hertz, Schwager
# and Pöschel 1998), speed on a log axis.

LAW = (ARGC >= 1) ? ARG1 : ""
RAD = (ARGC >= 2 && ARG2 ne "") ? ARG2 + 0.0 : NaN
AD = (ARGC >= 3 && ARG3 ne "") ? ARG3 + 0.0 : NaN
CLAMP = (ARGC >= 4) ? ARG4 : ""
THEORY = (ARGC >= 5 && ARG5 ne "") ? int(ARG5 + 0) : 0
TITLE = sprintf("head-on collision of two grains, R = %g mm, %s (%s)%s", RAD * 1e3, LAW, CLAMP, \
                AD == AD ? sprintf(", A_d = %g s", AD) : "")
suffix = exists("tmp_suffix") ? tmp_suffix : ""
prefix = exists("tmp_prefix") ? tmp_prefix : ""
load "plots/style.gp"

set encoding utf8
set datafile separator comma
set datafile columnheaders

set grid back lt 1 lw 0.5 lc rgb "#dedede"
set border lw 1.2 front
# The restitution falls with the speed: the lower left corner is free.
set key inside left bottom Left reverse nobox samplen 2 spacing KEY_SPACING
set logscale x
set autoscale fix
set offsets graph 0.03, graph 0.03, graph 0.06, graph 0.06
set format x "%g"
set xlabel "impact speed v [m/s]"
set ylabel "coefficient of restitution ε [-]"

do for [fmt in "png svg"] {
  eval term(fmt, 1100, 700)
  set output prefix . "collision_restitution." . fmt . suffix
  set title fig_title(TITLE) noenhanced
  if (THEORY) {
    plot 'collision_theory.csv' using "speed_m_s":"restitution_theory" with lines lc rgb "#444444" lw 1.5 \
           title "viscoelastic theory", \
         'collision.csv' using "speed_m_s":"restitution" with points pt 7 ps 1.3 lc rgb "#c8322b" \
           title "simulated"
  } else {
    plot 'collision.csv' using "speed_m_s":"restitution" with points pt 7 ps 1.3 lc rgb "#c8322b" \
           title "simulated"
  }
  set output
}
