# shakedem: the bifurcation diagram of a column past its onset (`shakedem states`),
# from takeoff.csv: the phase of the bottom grain's first take-off from the plate
# in each observed drive period, against Gamma = A w^2 / g, for the column and for
# the completely inelastic ball on the same drive.
#
# Run in the folder (shakedem copies this script to DIR/plots/):
#   gnuplot -c plots/states.gp "2 20" "f = 20 Hz"
# ARG1 the numbers of grains N of the grid (space-separated), ARG2 the fixed
# drive parameter (for the title), ARG3 the system: column or bed (its rows in
# takeoff.csv)
# Writes states_bifurcation.{png,svg}: one colour per N.

NS = (ARGC >= 1 && ARG1 ne "") ? ARG1 : "0"
FIXED = (ARGC >= 2) ? ARG2 : ""
MODEL = (ARGC >= 3 && ARG3 eq "bed") ? "bed" : "column"
TITLE = sprintf("take-off phase per drive period: %s of N = %s grains, %s", MODEL, NS, FIXED)
array COLOURS[6] = ["#d1495b", "#2e86ab", "#66a182", "#edae49", "#8d6a9f", "#444444"]
suffix = exists("tmp_suffix") ? tmp_suffix : ""
prefix = exists("tmp_prefix") ? tmp_prefix : ""
load "plots/style.gp"

set encoding utf8
set datafile separator comma
set datafile columnheaders

set grid back lt 1 lw 0.5 lc rgb "#dedede"
set border lw 1.2 front
set key outside top center horizontal Left reverse nobox samplen 1 spacing KEY_SPACING
set offsets graph 0.03, graph 0.03, 0, 0
set xlabel "Γ = A ω² / g [-]"
set ylabel PAPER ? "take-off phase ωt mod 2π [rad]" : "take-off phase ωt mod 2π [rad] (plate at its top at 0)"
set yrange [-pi:pi]
set ytics ("-π" -pi, "-π/2" -pi/2, "0" 0, "π/2" pi/2, "π" pi)

do for [fmt in "png svg"] {
  eval term(fmt, 1100, 700)
  set output prefix . "states_bifurcation." . fmt . suffix
  set title fig_title(TITLE)
  plot for [i = 1:words(NS)] 'takeoff.csv' \
         using "gamma":(strcol("model") eq MODEL && column("grains") == word(NS, i) + 0 ? column("takeoff_phase_rad") : NaN) \
         with points pt 6 ps 0.8 lc rgb COLOURS[(i - 1) % 6 + 1] title sprintf("%s of N = %s", MODEL, word(NS, i)), \
       'takeoff.csv' using "gamma":(strcol("model") eq "inelastic_ball" ? column("takeoff_phase_rad") : NaN) \
         with points pt 7 ps 0.6 lc rgb "#111111" title "completely inelastic ball"
  set output
}
