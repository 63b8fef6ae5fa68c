# shakedem: a driven bed's grains at several phases of one drive period (the
# last whole one of the run), from bed_snapshots.csv (`shakedem run --scenario bed`).
#
# Run in the run's folder (shakedem copies this script to DIR/plots/):
#   gnuplot -c plots/bed_snapshots.gp 2 100 0.002 20 3.22 0.1 box
# ARG1  dimension D (2: discs in x-y, y up; 3: spheres, z up)
# ARG2  number of grains N, ARG3 amplitude A [m], ARG4 frequency f [Hz], ARG5 Gamma: the title
# ARG6  container width W [m] (side walls at x = 0 and x = W; 3D also y), ARG7 box or cylinder
# Writes bed_snapshots.{png,svg}, true to scale (equal axes, every grain a disc
# of its radius; the SVG only up to svg_max_discs discs, below; the floor grey up to its level at that phase, the side walls
# dark). 2D: one panel per phase, the discs coloured by speed. 3D: per phase a
# side view (x-z, every sphere as a disc, coloured by speed) above a top view
# (x-y, coloured by height, the highest drawn last).
# The table: phase (0, 1, ...), time_s, phase_deg (w t mod 360), plate_m (the
# floor's level), grain, x_m, y_m, z_m, r_m, speed_m_s.

D = (ARGC >= 1 && ARG1 ne "") ? int(ARG1 + 0) : 2
N = (ARGC >= 2 && ARG2 ne "") ? int(ARG2 + 0) : 0
A_mm = (ARGC >= 3 && ARG3 ne "") ? (ARG3 + 0.0) * 1e3 : NaN
F = (ARGC >= 4 && ARG4 ne "") ? ARG4 + 0.0 : NaN
GAMMA = (ARGC >= 5 && ARG5 ne "") ? ARG5 + 0.0 : NaN
W = (ARGC >= 6 && ARG6 ne "") ? (ARG6 + 0.0) * 1e3 : 100.0
CYL = (ARGC >= 7 && ARG7 eq "cylinder") ? 1 : 0
# gnuplot -e 'indexed = 1' -c ...: a PNG of indexed colour (libgd's png terminal), a third the bytes.
indexed = exists("indexed") ? indexed : 0
suffix = exists("tmp_suffix") ? tmp_suffix : ""
# The SVG draws every grain only up to this many discs in all (gnuplot writes about
# 3.8 kB per disc: Bizon's 60,000 spheres at 4 phases, side and top, made 1.8 GB in
# 130 s); past it the SVG says so and the PNG, which draws them all, is the figure.
svg_max_discs = exists("svg_max_discs") ? svg_max_discs : 20000
prefix = exists("tmp_prefix") ? tmp_prefix : ""
data = 'bed_snapshots.csv'

set encoding utf8
set datafile separator comma
set datafile columnheaders

up(dummy) = D == 3 ? column("z_m") : column("y_m")
stats data using "phase" nooutput name "PH"
K = int(PH_max) + 1
stats data using ((up(0) + column("r_m")) * 1e3) nooutput name "TOP"
stats data using (up(0) * 1e3) nooutput name "UP"
stats data using (column("plate_m") * 1e3) nooutput name "PL"
stats data using (column("r_m") * 1e3) nooutput name "RAD"
stats data using "speed_m_s" nooutput name "SP"
stats data using "time_s" nooutput name "TT"
# Per phase (before any range is set: stats keeps to the axis ranges): w t, t, the floor's level.
array PHS[K]
array TMS[K]
array FLR[K]
stats data using (k_ = int(column("phase")) + 1, PHS[k_] = column("phase_deg"), TMS[k_] = column("time_s"), \
                  FLR[k_] = column("plate_m") * 1e3, 0) nooutput
x0 = -0.04 * W
x1 = 1.04 * W
ybot = PL_min - 1.5 * RAD_max
ytop = TOP_max + 1.5 * RAD_max
vmax = SP_max > 0 ? SP_max : 1e-3
zlo = UP_min
zhi = UP_max > UP_min ? UP_max : UP_min + 1

# The canvas: panels of pw pixels' width, heights from the true aspect ratios.
# 2D: a tall bed in one row, a wide one in two.
tall = (ytop - ybot) / (x1 - x0) > 1.6
COLS = D == 3 || tall ? K : (K > 3 ? int(ceil(K / 2.0)) : K)
ROWS = D == 3 ? 2 : (K > 3 && !tall ? 2 : 1)
pw = D == 3 ? 300 : (tall ? 250 : 340)
h1 = pw * (ytop - ybot) / (x1 - x0)
h1 = h1 < 90 ? 90 : h1
h2 = D == 3 ? pw : h1
# Pixels: the title band, per row a panel title above and the x label below,
# between the columns the y tics, at the right the colour boxes.
left = 80.0
gapx = 70.0
right = 200.0
head_px = 50.0
title_px = D == 3 ? 50.0 : 36.0
foot_px = 50.0
CW = int(left + COLS * pw + (COLS - 1) * gapx + right)
CH = int(head_px + ROWS * (title_px + foot_px) + h1 + (ROWS > 1 ? h2 : 0))
# Each panel's plot area in screen coordinates, row r (from the top), column c.
pl(c) = (left + c * (pw + gapx)) / (1.0 * CW)
pr(c) = pl(c) + pw / (1.0 * CW)
pt(r) = 1.0 - (head_px + title_px + r * (title_px + foot_px) + (r > 0 ? h1 : 0)) / (1.0 * CH)
pb(r) = pt(r) - (r == 0 ? h1 : h2) / (1.0 * CH)
cbx = (CW - right + 45.0) / CW
place(r, c) = sprintf("set lmargin at screen %.5f; set rmargin at screen %.5f; set tmargin at screen %.5f; set bmargin at screen %.5f", pl(c), pr(c), pt(r), pb(r))

set palette defined (0 "#30123b", 0.15 "#4662d7", 0.35 "#1fc8de", 0.55 "#62fc6b", 0.75 "#f9ba38", 0.9 "#e4460a", 1 "#7a0403")
set size ratio -1
set border lw 1
set tics nomirror out scale 0.6
set key off
set style fill solid 1.0 border lc rgb "#303030"

title_of(k) = sprintf("ωt = %.0f°  (t = %.4g s)", PHASE, TIME)
head = sprintf("Bed of N = %d %s (%dD), A = %.3g mm, f = %.4g Hz, Γ = Aω²/g = %.3g: one drive period, t = %.4g to %.4g s; floor at A cos ωt", \
               N, D == 3 ? "spheres" : "discs", D, A_mm, F, GAMMA, TT_min, TT_min + (F > 0 ? 1.0 / F : 0))

do for [fmt in "png svg"] {
  if (fmt eq "png") {
    if (strstrt(GPVAL_TERMINALS, "pngcairo") > 0 && !indexed) {
      set terminal pngcairo size CW,CH enhanced font "Sans,11" linewidth 1.0
    } else {
      set terminal png size CW,CH enhanced font "Sans,11"
    }
  } else {
    set terminal svg size CW,CH enhanced font "Sans,11" linewidth 1.0 background "white"
  }
  set output prefix . "bed_snapshots." . fmt . suffix
  discs = N * K * (D == 3 ? 2 : 1)
  if (fmt eq "svg" && discs > svg_max_discs) {
    set terminal svg size 900,160 enhanced font "Sans,13" background "white"
    set output prefix . "bed_snapshots." . fmt . suffix
    unset border
    unset tics
    unset xlabel
    unset ylabel
    unset colorbox
    unset title
    set xrange [0:1]
    set yrange [0:1]
    set label 1 head at graph 0.5, 0.72 center
    set label 2 sprintf("%d grains at %d phases: %d discs, more than this vector figure draws (%d; about %.0f MB).", \
                        N, K, discs, svg_max_discs, discs * 3.8e-3) at graph 0.5, 0.42 center
    set label 3 "Every grain is in bed_snapshots.png." at graph 0.5, 0.18 center noenhanced
    plot NaN notitle
    unset label 1
    unset label 2
    unset label 3
    unset output
    continue
  }
  set multiplot title head font "Sans,13"
  do for [k = 0:K-1] {
    PHASE = PHS[k + 1]
    TIME = TMS[k + 1]
    FK_min = FLR[k + 1]
    r = D == 3 ? 0 : k / COLS
    eval place(r, k % COLS)
    unset object
    unset arrow
    set object 1 rect from x0, ybot to x1, FK_min fc rgb "#a0a0a0" fs solid 1.0 border lc rgb "#555555" behind
    set arrow 1 from 0, FK_min to 0, ytop nohead lw 2.5 lc rgb "#333333"
    set arrow 2 from W, FK_min to W, ytop nohead lw 2.5 lc rgb "#333333"
    set xrange [x0:x1]
    set yrange [ybot:ytop]
    set cbrange [0:vmax]
    set title title_of(k)
    set xlabel "x [mm]" offset 0, 0.5
    set ylabel k % COLS == 0 ? (D == 3 ? "height z [mm]" : "height y [mm]") : ""
    if (k == COLS - 1) {
      cb0 = D == 3 ? pb(0) : pb(ROWS - 1)
      set colorbox user origin screen cbx, cb0 size screen 0.012, pt(0) - cb0
      set cblabel "speed |v| [m/s]"
    } else {
      unset colorbox
    }
    if (D == 3) {
      set title title_of(k) . "\nside view (x-z)"
    }
    plot data using (column("phase") == k ? column("x_m") * 1e3 : NaN):(up(0) * 1e3):(column("r_m") * 1e3):"speed_m_s" \
         with circles lc palette
  }
  if (D == 3) {
    set palette defined (0 "#0d0887", 0.35 "#7e03a8", 0.65 "#e16462", 1 "#f0f921")
    do for [k = 0:K-1] {
      PHASE = PHS[k + 1]
      eval place(1, k)
      unset object
      unset arrow
      if (CYL) {
        set object 1 circle at W / 2, W / 2 size W / 2 fs empty border lc rgb "#333333" lw 2.5 front
      } else {
        set object 1 rect from 0, 0 to W, W fs empty border lc rgb "#333333" lw 2.5 front
      }
      set xrange [x0:x1]
      set yrange [x0:x1]
      set cbrange [zlo:zhi]
      set title sprintf("ωt = %.0f°: top view (x-y)", PHASE)
      set ylabel k == 0 ? "y [mm]" : ""
      if (k == K - 1) {
        set colorbox user origin screen cbx, pb(1) size screen 0.012, pt(1) - pb(1)
        set cblabel "centre height z [mm]"
      } else {
        unset colorbox
      }
      plot data using (column("phase") == k ? column("x_m") * 1e3 : NaN):(column("y_m") * 1e3):(column("r_m") * 1e3):(up(0) * 1e3) \
           with circles lc palette
    }
  }
  unset multiplot
  unset output
  set palette defined (0 "#30123b", 0.15 "#4662d7", 0.35 "#1fc8de", 0.55 "#62fc6b", 0.75 "#f9ba38", 0.9 "#e4460a", 1 "#7a0403")
}
