# shakedem: the onset search of a bed (`shakedem onset --scenario bed --out DIR`),
# from bed_onset.csv (the runs) and rigid_bed.csv (the rigid body's curve).
#
# Run in the folder (shakedem copies this script to DIR/plots/):
#   gnuplot -c plots/bed_onset.gp 100 2 0.001 0.05 0.99828 0.99044
# ARG1  number of grains N, ARG2 dimension (2 or 3), ARG3 amplitude A [m]: for the title
# ARG4  airborne threshold: a run is fluidized when the top layer is airborne
#       for more than this fraction of a period
# ARG5  the onset Gamma_c ("" if none found), ARG6 the highest Gamma at rest below it ("" if none)
# Writes bed_onset.{png,svg}: each run's largest airborne fraction of the top
# layer against Gamma = A w^2 / g (fluidized and at rest marked apart), the
# threshold, and the fraction of each period a completely inelastic rigid body
# on the same drive spends in flight (zero up to Gamma = 1).

N = (ARGC >= 1 && ARG1 ne "") ? int(ARG1 + 0) : 0
DIM = (ARGC >= 2 && ARG2 ne "") ? int(ARG2 + 0) : 2
AMP = (ARGC >= 3 && ARG3 ne "") ? ARG3 + 0.0 : NaN
THR = (ARGC >= 4 && ARG4 ne "") ? ARG4 + 0.0 : NaN
GC = (ARGC >= 5 && ARG5 ne "") ? ARG5 + 0.0 : NaN
GLOW = (ARGC >= 6 && ARG6 ne "") ? ARG6 + 0.0 : NaN
TITLE = sprintf("onset of surface fluidization: bed of N = %d %s, A = %g mm", \
                N, DIM == 3 ? "spheres" : "discs", AMP * 1e3)
suffix = exists("tmp_suffix") ? tmp_suffix : ""
prefix = exists("tmp_prefix") ? tmp_prefix : ""
load "plots/style.gp"

set encoding utf8
set datafile separator comma
set datafile columnheaders

set grid back lt 1 lw 0.5 lc rgb "#dedede"
set border lw 1.2 front
# The runs at rest lie along the bottom, the fluidized ones at the right: the
# upper left is free for the key.
set key inside left top Left reverse nobox samplen 2 spacing KEY_SPACING
set xlabel "Γ = A ω² / g [-]"
set ylabel "airborne fraction, top layer [-]"
set autoscale xfix
set offsets graph 0.03, graph 0.03, graph 0.05, graph 0.05
set yrange [-0.02:*]

do for [fmt in "png svg"] {
  eval term(fmt, 1100, 700)
  set output prefix . "bed_onset." . fmt . suffix
  set title fig_title(TITLE)
  unset arrow
  unset label
  if (GC == GC) {
    set arrow 1 from GC, graph 0 to GC, graph 1 nohead back lc rgb "#c8322b" dt 2 lw 1.5
    set label 1 sprintf("Γ_c = %.4g ", GC) at GC, graph 0.5 right tc rgb "#c8322b"
  }
  if (GLOW == GLOW) {
    set arrow 2 from GLOW, graph 0 to GLOW, graph 1 nohead back lc rgb "#1f5fa8" dt 3 lw 1.2
  }
  plot 'rigid_bed.csv' using "gamma":"flight_fraction" with lines lc rgb "#444444" lw 1.5 \
         title "rigid inelastic body", \
       THR with lines dt 2 lc rgb "#777777" lw 1.2 title sprintf("threshold %g", THR), \
       'bed_onset.csv' using "gamma":(column("fluidized") > 0 ? column("max_airborne_fraction") : NaN) \
         with points pt 7 ps 1.3 lc rgb "#c8322b" title "fluidized", \
       '' using "gamma":(column("fluidized") > 0 ? NaN : column("max_airborne_fraction")) \
         with points pt 6 ps 1.3 lc rgb "#1f5fa8" title "at rest"
  set output
}
