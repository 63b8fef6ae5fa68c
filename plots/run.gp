# shakedem: one driven column vs time, from series.csv (`shakedem run`).
#
# Run in the run's folder (shakedem copies this script to DIR/plots/):
#   gnuplot -c plots/run.gp 19 0.00147 0.002 15 paper 1.81
# ARG1  index of the top grain, N - 1        (default: the last y<k>_m column is not found by itself: 1)
# ARG2  time of the first separation [s], "" if none
# ARG3  amplitude A [m], ARG4 frequency f [Hz], ARG5 protocol, ARG6 Gamma: for the title only
# Writes run_heights.{png,svg}: above, the displacement of the plate and of the
# top two grains from their resting positions at t = 0 (if the column moved as
# one body the curves would lie on each other; the top grain's flight shows as
# its curve rising above the one below); beneath, the gap between the top two
# grains (the top grain and the plate for N = 1), positive = no contact.
# Grains are numbered from 0 at the bottom, as series.csv (y0_m ...) and frames.csv (id).

TOP = (ARGC >= 1 && ARG1 ne "") ? int(ARG1 + 0) : 1
TSEP = (ARGC >= 2 && ARG2 ne "") ? ARG2 + 0.0 : NaN
TITLE = (ARGC >= 6) ? sprintf("N = %d, A = %g mm, f = %g Hz (Γ = %.3g), protocol %s", \
                              TOP + 1, (ARG3 + 0.0) * 1e3, ARG4 + 0.0, ARG6 + 0.0, ARG5) : ""
suffix = exists("tmp_suffix") ? tmp_suffix : ""
prefix = exists("tmp_prefix") ? tmp_prefix : ""

set encoding utf8
set datafile separator comma
set datafile columnheaders

top = sprintf("y%d_m", TOP)
below = sprintf("y%d_m", TOP - 1)
stats 'series.csv' every ::0::0 using (column("plate_y_m")) nooutput name "P0"
stats 'series.csv' every ::0::0 using (column(top)) nooutput name "T0"
if (TOP > 0) { stats 'series.csv' every ::0::0 using (column(below)) nooutput name "B0" }

set grid lt 1 lw 0.5 lc rgb "#d4d4d4"
set border lw 1.2
set key outside right top box opaque samplen 3
set lmargin 12
set rmargin 34

load "plots/style.gp"  # --style: screen or paper (plots/style.gp)
# One journal column: taller than the screen's figure, the key inside, no titles.
if (PAPER) { set key outside top center horizontal nobox samplen 2; unset lmargin; unset rmargin }
FIG_H = PAPER ? 1500 : 800

do for [fmt in "png svg"] {
  eval term(fmt, 1200, FIG_H)
  set output prefix . "run_heights." . fmt . suffix
  set multiplot layout 2,1 title fig_title(TITLE)

  unset arrow
  unset label
  if (TSEP == TSEP) {
    set arrow 1 from TSEP, graph 0 to TSEP, graph 1 nohead lc rgb "#444444" dt 2 lw 1.5
    set label 1 sprintf(" first separation, t = %.4g s", TSEP) at TSEP, graph 0.93 left tc rgb "#444444"
  }
  set title fig_title("displacement from the resting column at t = 0")
  set ylabel "y - y(0) [mm]"
  unset xlabel
  set format x ""
  if (TOP > 0) {
    plot 'series.csv' using "time_s":((column("plate_y_m") - P0_min) * 1e3) with lines lc rgb "#777777" lw 1.5 \
           title "plate", \
         '' using "time_s":((column(below) - B0_min) * 1e3) with lines lc rgb "#1f5fa8" lw 1.5 \
           title sprintf("grain %d (second from top, y%d\\_m)", TOP - 1, TOP - 1), \
         '' using "time_s":((column(top) - T0_min) * 1e3) with lines lc rgb "#c8322b" lw 1.5 \
           title sprintf("grain %d (top, y%d\\_m)", TOP, TOP)
  } else {
    plot 'series.csv' using "time_s":((column("plate_y_m") - P0_min) * 1e3) with lines lc rgb "#777777" lw 1.5 \
           title "plate", \
         '' using "time_s":((column(top) - T0_min) * 1e3) with lines lc rgb "#c8322b" lw 1.5 title "the grain"
  }

  set title fig_title(TOP > 0 ? "gap between the top two grains (> 0: the top grain is in flight)" \
                              : "gap between the grain and the plate (> 0: in flight)")
  set ylabel "gap [µm]"
  set xlabel "time t [s]"
  set format x "% g"
  if (TSEP == TSEP) { set label 1 at TSEP, graph 0.93 }
  plot 'series.csv' using "time_s":(-column("top_overlap_m") * 1e6) with lines lc rgb "#c8322b" lw 1.5 \
         title "gap = -overlap", \
       0 with lines lc rgb "black" lw 1 notitle
  unset multiplot
  unset output
}
