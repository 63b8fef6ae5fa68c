# shakedem: one driven bed, period by period, from bed.csv (`shakedem run --scenario bed`).
#
# Run in the run's folder (shakedem copies this script to DIR/plots/):
#   gnuplot -c plots/bed.gp 100 0.001 20 1.61
# ARG1  number of grains N (the contact count per grain is contacts_mean / N)
# ARG2  amplitude A [m], ARG3 frequency f [Hz], ARG4 Gamma = A w^2 / g: for the title only
# Writes bed_periods.{png,svg}: four panels against time (each point one drive
# period, at its middle): the bed's expansion (centre-of-mass height above the
# settled bed), the fraction of the period in which the top layer is airborne
# (surface fluidization) with the drive's envelope at each period's end, the granular temperature,
# and the contacts per grain.

N = (ARGC >= 1 && ARG1 ne "") ? int(ARG1 + 0) : 1
TITLE = (ARGC >= 4) ? sprintf("bed of N = %d grains, A = %g mm, f = %g Hz (Γ = %.3g)", \
                              N, (ARG2 + 0.0) * 1e3, ARG3 + 0.0, ARG4 + 0.0) : ""
suffix = exists("tmp_suffix") ? tmp_suffix : ""
prefix = exists("tmp_prefix") ? tmp_prefix : ""
load "plots/style.gp"

set encoding utf8
set datafile separator comma
set datafile columnheaders

mid(a, b) = 0.5 * (a + b)

set grid back lt 1 lw 0.5 lc rgb "#dedede"
set border lw 1.2 front

do for [fmt in "png svg"] {
  # The paper's column: taller, one panel above the other, each named by its axis.
  eval term(fmt, 1100, PAPER ? 1650 : 1100)
  set output prefix . "bed_periods." . fmt . suffix
  # Four plot areas of one height (the bottom one's tic labels and axis label in the margin).
  if (PAPER) {
    set multiplot layout 4,1 margins 0.2, 0.97, 0.075, 0.99 spacing 0, 0.025
  } else {
    set multiplot layout 4,1 title TITLE margins 0.1, 0.97, 0.07, 0.91 spacing 0, 0.07
  }

  unset xlabel
  set format x ""
  set title fig_title("expansion: centre-of-mass height above the settled bed")
  set ylabel "z_{cm} - z_{cm,settled} [mm]"
  plot 0 with lines lc rgb "#8c8c8c" lw 1 notitle, \
       'bed.csv' using (mid(column("t_start_s"), column("t_end_s"))):(column("expansion_m") * 1e3) \
         with linespoints pt 7 ps 0.6 lc rgb "#1f5fa8" lw 1.5 notitle

  set title fig_title("surface fluidization: the top layer airborne")
  set key inside right center Left reverse nobox samplen 2 spacing KEY_SPACING
  set ylabel "airborne fraction [-]"
  set yrange [-0.02:1.02]
  plot 'bed.csv' using "t_end_s":"envelope" \
         with lines dt 2 lc rgb "#8c8c8c" lw 1.5 title "drive envelope", \
       '' using (mid(column("t_start_s"), column("t_end_s"))):"airborne_fraction" \
         with linespoints pt 7 ps 0.6 lc rgb "#c8322b" lw 1.5 title "top layer"
  set autoscale y

  set title fig_title("granular temperature (mean over the period)")
  set ylabel "T_g [m^2/s^2]"
  set format y "%.2g"
  plot 'bed.csv' using (mid(column("t_start_s"), column("t_end_s"))):"granular_temperature_m2_s2" \
         with linespoints pt 7 ps 0.6 lc rgb "#2e8b57" lw 1.5 notitle
  set format y "% g"

  set title fig_title("contacts (grain-grain and grain-wall) per grain")
  set ylabel "contacts / N [-]"
  set xlabel PAPER ? "time t [s]" : "time t [s] (one point per drive period, at its middle)"
  set format x "% g"
  plot 'bed.csv' using (mid(column("t_start_s"), column("t_end_s"))):(column("contacts_mean") / N) \
         with linespoints pt 7 ps 0.6 lc rgb "#7b3294" lw 1.5 notitle

  unset multiplot
  set output
}
