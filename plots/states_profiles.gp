# shakedem: a bed's packing-fraction profiles past the onset (`shakedem states`),
# from profiles.csv: the time-averaged packing fraction of each height bin
# against its height above the floor, one panel per number of grains N, each
# point's profile coloured by its Gamma, up to a little above the highest
# packing of 0.005.
#
# Run in the folder (shakedem copies this script to DIR/plots/):
#   gnuplot -c plots/states_profiles.gp "500 2000" "f = 25 Hz"
# ARG1 the numbers of grains N of the grid (space-separated), ARG2 the drive
# held (for the title).
# Writes states_profiles.{png,svg}.

NS = (ARGC >= 1 && ARG1 ne "") ? ARG1 : "0"
FIXED = (ARGC >= 2) ? ARG2 : ""
PANELS = words(NS)
suffix = exists("tmp_suffix") ? tmp_suffix : ""
prefix = exists("tmp_prefix") ? tmp_prefix : ""
load "plots/style.gp"

set encoding utf8
set datafile separator comma
set datafile columnheaders

set grid lt 1 lw 0.5 lc rgb "#d4d4d4"
set border lw 1.2
set xlabel "packing fraction [-]"
set ylabel "height above the floor [m]"
set xrange [0:1]
set palette defined (0 "#2e86ab", 1 "#66a182", 2 "#edae49", 3 "#d1495b")
set cblabel "Γ [-]"

do for [fmt in "png svg"] {
  W = 420 * PANELS + 200
  eval term(fmt, W, 700)
  set output prefix . "states_profiles." . fmt . suffix
  set multiplot layout 1, PANELS title fig_title("packing fraction against height, time-averaged, " . FIXED)
  do for [i = 1:PANELS] {
    set title sprintf("N = %s", word(NS, i))
    # Up to a little above the highest bin of packing over 0.005 (a gas's sparse top left out).
    # (0 rather than NaN for the other rows, so that stats has data once the table has a
    # row; y autoscaled, or stats would drop what lies outside the last panel's range.)
    set autoscale y
    stats 'profiles.csv' using (column("grains") == word(NS, i) + 0 && column("packing_fraction") > 0.005 ? \
          column("height_m") : 0) nooutput
    if (STATS_max > 0) {
      set yrange [0:1.1 * STATS_max]
      plot 'profiles.csv' using (column("grains") == word(NS, i) + 0 ? column("packing_fraction") : NaN):"height_m":"gamma" \
             with points pt 7 ps 0.5 lc palette notitle
    } else {  # no finished point of this N
      set yrange [0:1]
      set label 1 "no profile" at graph 0.5, 0.5 center
      plot -1 notitle
      unset label 1
    }
  }
  unset multiplot
  set output
}
