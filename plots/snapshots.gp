# shakedem: snapshots of the column (the paper's Fig. 7), from frames.csv
# (`shakedem run --snapshots ...`).
#
# Run in the run's folder (shakedem copies this script to DIR/plots/):
#   gnuplot -c plots/snapshots.gp 4 0.0126 0.0125
# ARG1  number of frames in frames.csv (default 4)
# ARG2  half width of the tube [m], the wall positions x = +-ARG2 (0: no tube; default 0)
# ARG3  grain radius R [m], for the horizontal extent (default 0.0125)
# ARG4  gap magnification M (default: chosen from the largest gap, see below)
# Writes snapshots.{png,svg}: one panel per frame, equal axes, the grains as
# circles of their true radius, the plate (grey, at its level then) and the
# tube walls. A grain that touches nothing (in flight) is drawn orange.
# The gaps between the balls at the onset are micrometres, invisible beside
# R = 12.5 mm: each ball's centre is drawn at y + (M - 1) G, G the sum of the
# gaps between balls (surface to surface, > 0; an overlap counts 0) below it,
# so that every such gap is drawn M times as wide and every ball keeps its
# size; the gap between the bottom ball and the plate is drawn true (it is
# the plate's travel, millimetres). M is the 1-2-5 number at most
# 0.4 R / (the largest gap between balls in any frame), at least 1 (1: true
# to scale); the title says it. The rows of a frame are its balls from the bottom
# (frames.csv's id 0, 1, ...).

K = (ARGC >= 1 && ARG1 ne "") ? int(ARG1 + 0) : 4
HALF = (ARGC >= 2 && ARG2 ne "") ? ARG2 + 0.0 : 0.0
R = (ARGC >= 3 && ARG3 ne "") ? ARG3 + 0.0 : 0.0125
suffix = exists("tmp_suffix") ? tmp_suffix : ""
prefix = exists("tmp_prefix") ? tmp_prefix : ""

set encoding utf8
set datafile separator comma
set datafile columnheaders

# The gap below each ball to the ball below [mm], the rows in order (a
# frame's balls from the bottom); 0 for the bottom ball.
prev_f = -1
prev_top = 0.0
cum = 0.0
gap_below(f, y, r, pl) = (f != prev_f ? (cum = 0.0, 0.0) : y - r - prev_top)
drawn_y(f, y, r, pl) = (g_ = gap_below(f, y, r, pl), cum = cum + (g_ > 0 ? g_ : 0), prev_f = f, prev_top = y + r, \
                        y + (M - 1) * cum)
row_y(dummy) = drawn_y(column("frame"), column("y_m") * 1e3, column("radius_m") * 1e3, column("plate_y_m") * 1e3)
stats 'frames.csv' using (column("radius_m") * 1e3) nooutput name "RAD"
stats 'frames.csv' using (column("plate_y_m") * 1e3) nooutput name "PL"
GMAX = 0.0
M = 1
stats 'frames.csv' using (g_ = gap_below(column("frame"), column("y_m") * 1e3, column("radius_m") * 1e3, \
                                          column("plate_y_m") * 1e3), \
                           prev_f = column("frame"), prev_top = (column("y_m") + column("radius_m")) * 1e3, \
                           GMAX = (g_ > GMAX ? g_ : GMAX), 0) nooutput
raw = GMAX > 0 ? 0.4 * RAD_max / GMAX : 1
dec = raw > 1 ? 10 ** floor(log10(raw)) : 1
M = (ARGC >= 4 && ARG4 ne "") ? ARG4 + 0.0 : (raw <= 1 ? 1 : (5 * dec <= raw ? 5 * dec : (2 * dec <= raw ? 2 * dec : dec)))
prev_f = -1
stats 'frames.csv' using (row_y(0)) nooutput name "Y"
MAG = M > 1 ? sprintf("gaps between balls magnified %g× (the largest %.3g µm; a centre is drawn at y + (M - 1) × the gaps below it), the plate's gap true", M, GMAX * 1e3) \
            : (GMAX > 0 ? sprintf("true to scale (the largest gap between balls %.3g mm)", GMAX) : "true to scale (no gap between balls)")
# Extent of all frames [mm]: from below the lowest plate level to above the top grain.
ybot = PL_min - 0.6 * RAD_max
ytop = Y_max + 2.0 * RAD_max
xr = (HALF > 0 ? HALF * 1e3 : R * 1e3) + 1.4 * RAD_max
# Panel width in pixels and the canvas from the column's aspect ratio.
pw = 260
ph = pw * (ytop - ybot) / (2 * xr) * 0.55
ph = ph < 380 ? 380 : (ph > 1150 ? 1150 : ph)
W = K * pw + 120
H = int(ph + 170)

IN_CONTACT = 0x4c72b0
IN_FLIGHT = 0xff7f0e

set xrange [-xr:xr]
set yrange [ybot:ytop]
set size ratio -1
set border lw 1
set xtics 20 nomirror
set ytics nomirror
set mxtics 2
set key off

load "plots/style.gp"  # --style: screen or paper (plots/style.gp)
# One journal column: the magnification alone above the panels.
SNAP_TITLE = PAPER ? (M > 1 ? sprintf("gaps between balls drawn %g×", M) : "") \
                   : "Snapshots of the column (cf. the paper's Fig. 7): blue grains touch a neighbour or a wall, orange ones are in flight\n" . MAG

do for [fmt in "png svg"] {
  eval term(fmt, W, H)
  set output prefix . "snapshots." . fmt . suffix
  set multiplot layout 1,K title SNAP_TITLE
  do for [k = 0:K-1] {
    stats 'frames.csv' using (column("frame") == k ? column("time_s") : NaN) nooutput name "T"
    stats 'frames.csv' using (column("frame") == k ? column("plate_y_m") * 1e3 : NaN) nooutput name "P"
    stats 'frames.csv' using (column("frame") == k && column("contacts") == 0 ? 1 : 0) nooutput name "F"
    flying = int(F_sum)
    unset object
    unset arrow
    set object 1 rect from -xr, ybot to xr, P_min fc rgb "#9a9a9a" fs solid 1.0 border lc rgb "#555555" behind
    if (HALF > 0) {
      set arrow 1 from -HALF * 1e3, P_min to -HALF * 1e3, ytop nohead lw 2.5 lc rgb "#333333"
      set arrow 2 from HALF * 1e3, P_min to HALF * 1e3, ytop nohead lw 2.5 lc rgb "#333333"
    }
    set title sprintf("t = %.3g s\n%d in flight", T_min, flying)
    set xlabel "x [mm]"
    if (k == 0) { set ylabel (PAPER ? "y [mm]" : (M > 1 ? sprintf("height y [mm], gaps drawn %g× as wide", M) : "height y [mm]")) } else { unset ylabel }
    if (PAPER) { set lmargin 9 }  # the same for every panel, so they come out the same size
    prev_f = -1
    plot 'frames.csv' using (column("frame") == k ? column("x_m") * 1e3 : NaN):(row_y(0)): \
                            (column("radius_m") * 1e3):(column("contacts") == 0 ? IN_FLIGHT : IN_CONTACT) \
         with circles lc rgb variable fs solid 0.9 border lc rgb "#202020"
  }
  unset multiplot
  unset output
}
