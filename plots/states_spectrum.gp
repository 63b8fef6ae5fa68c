# shakedem: the centre of mass's response at the subharmonics past the onset
# (`shakedem states`), from states.csv: |c(f/2)| / |c(f)| and |c(f/4)| / |c(f)|
# of the centre-of-mass height against Gamma, one colour per number of grains
# N, beside the period of the completely inelastic ball on the same drive (right
# axis): a period doubling of the centre of mass shows as the f/2 line rising
# to the f line's size.
#
# Run in the folder (shakedem copies this script to DIR/plots/):
#   gnuplot -c plots/states_spectrum.gp "50" "bed, f = 25 Hz"
# ARG1 the numbers of grains N of the grid (space-separated), ARG2 the system
# and drive (for the title).
# Writes states_spectrum.{png,svg}.

NS = (ARGC >= 1 && ARG1 ne "") ? ARG1 : "0"
WHAT = (ARGC >= 2) ? ARG2 : ""
suffix = exists("tmp_suffix") ? tmp_suffix : ""
prefix = exists("tmp_prefix") ? tmp_prefix : ""
load "plots/style.gp"
array COLOURS[6] = ["#d1495b", "#2e86ab", "#66a182", "#edae49", "#8d6a9f", "#444444"]

set encoding utf8
set datafile separator comma
set datafile columnheaders

set grid back lt 1 lw 0.5 lc rgb "#dedede"
set border lw 1.2 front
set key outside top center horizontal Left reverse nobox samplen 1 spacing KEY_SPACING maxrows 2
set offsets graph 0.03, graph 0.03, 0, 0
set xlabel "Γ = A ω² / g [-]"
set ylabel PAPER ? "|c(f/n)| / |c(f)| [-]" : "centre of mass: |c(f/n)| / |c(f)| [-]"
set logscale y
set y2label PAPER ? "ball's take-off period [periods]" : "inelastic ball: period of its take-off [drive periods]"
set y2range [0:9]
set y2tics 1
set ytics nomirror
ratio(a, b) = (column(b) > 0 && column(a) > 0) ? column(a) / column(b) : NaN

do for [fmt in "png svg"] {
  eval term(fmt, 1100, 700)
  set output prefix . "states_spectrum." . fmt . suffix
  set title fig_title("response at the subharmonics: " . WHAT)
  plot for [i = 1:words(NS)] 'states.csv' \
         using "gamma":(column("grains") == word(NS, i) + 0 ? ratio("com_amplitude_f2_m", "com_amplitude_f_m") : NaN) \
         with points pt 7 ps 1.0 lc rgb COLOURS[(i - 1) % 6 + 1] title sprintf("f/2, N = %s", word(NS, i)), \
       for [i = 1:words(NS)] 'states.csv' \
         using "gamma":(column("grains") == word(NS, i) + 0 ? ratio("com_amplitude_f4_m", "com_amplitude_f_m") : NaN) \
         with points pt 6 ps 1.0 lc rgb COLOURS[(i - 1) % 6 + 1] title sprintf("f/4, N = %s", word(NS, i)), \
       'states.csv' using "gamma":(column("inelastic_ball_period") > 0 ? column("inelastic_ball_period") : NaN) \
         axes x1y2 with points pt 5 ps 0.5 lc rgb "#111111" title "inelastic ball's period (right)"
  set output
}
