# shakedem: a driven bed as an animated GIF (`shakedem run --scenario bed --movie`),
# from bed_movie.csv: 20 frames per drive period over the last (at most 3) periods.
#
# Run in the run's folder (shakedem copies this script to DIR/plots/):
#   gnuplot -c plots/bed_movie.gp 2 100 0.002 20 3.22 0.1 box
# ARG1  dimension D (2: discs in x-y, y up; 3: spheres, z up, seen from the side, x-z)
# ARG2  number of grains N, ARG3 amplitude A [m], ARG4 frequency f [Hz], ARG5 Gamma: the title
# ARG6  container width W [m] (side walls at x = 0 and x = W), ARG7 box or cylinder
# Writes bed_movie.gif: one frame per row block of the table, true to scale,
# the discs coloured by speed (one scale for every frame), the floor grey up to
# its level then; 5/100 s a frame (one drive period a second), looping.
# The table: frame, time_s, phase_deg, plate_m, grain, x_m, y_m, z_m, r_m, speed_m_s.

D = (ARGC >= 1 && ARG1 ne "") ? int(ARG1 + 0) : 2
N = (ARGC >= 2 && ARG2 ne "") ? int(ARG2 + 0) : 0
A_mm = (ARGC >= 3 && ARG3 ne "") ? (ARG3 + 0.0) * 1e3 : NaN
F = (ARGC >= 4 && ARG4 ne "") ? ARG4 + 0.0 : NaN
GAMMA = (ARGC >= 5 && ARG5 ne "") ? ARG5 + 0.0 : NaN
W = (ARGC >= 6 && ARG6 ne "") ? (ARG6 + 0.0) * 1e3 : 100.0
prefix = exists("tmp_prefix") ? tmp_prefix : ""
data = 'bed_movie.csv'

set encoding utf8
set datafile separator comma
set datafile columnheaders

up(dummy) = D == 3 ? column("z_m") : column("y_m")
stats data using "frame" nooutput name "FR"
K = int(FR_max) + 1
stats data using ((up(0) + column("r_m")) * 1e3) nooutput name "TOP"
stats data using (column("plate_m") * 1e3) nooutput name "PL"
stats data using (column("r_m") * 1e3) nooutput name "RAD"
stats data using "speed_m_s" nooutput name "SP"
# Per phase (before any range is set: stats keeps to the axis ranges): w t, t, the floor's level.
array PHS[K]
array TMS[K]
array FLR[K]
stats data using (k_ = int(column("frame")) + 1, PHS[k_] = column("phase_deg"), TMS[k_] = column("time_s"), \
                  FLR[k_] = column("plate_m") * 1e3, 0) nooutput
x0 = -0.04 * W
x1 = 1.04 * W
ybot = PL_min - 1.5 * RAD_max
ytop = TOP_max + 1.5 * RAD_max
vmax = SP_max > 0 ? SP_max : 1e-3
CW = 560
CH = int(120 + 430 * (ytop - ybot) / (x1 - x0))
CH = CH < 260 ? 260 : (CH > 1400 ? 1400 : CH)

set terminal gif animate delay 5 loop 0 optimize size CW,CH enhanced font "Sans,11"
set output prefix . "bed_movie.gif"
set palette defined (0 "#30123b", 0.15 "#4662d7", 0.35 "#1fc8de", 0.55 "#62fc6b", 0.75 "#f9ba38", 0.9 "#e4460a", 1 "#7a0403")
set size ratio -1
set border lw 1
set tics nomirror out scale 0.6
set key off
set style fill solid 1.0 border lc rgb "#303030"
set xrange [x0:x1]
set yrange [ybot:ytop]
set cbrange [0:vmax]
set cblabel "speed |v| [m/s]"
set xlabel "x [mm]"
set ylabel D == 3 ? "height z [mm] (side view)" : "height y [mm]"
do for [k = 0:K-1] {
  FK_min = FLR[k + 1]
  unset object
  unset arrow
  set object 1 rect from x0, ybot to x1, FK_min fc rgb "#a0a0a0" fs solid 1.0 border lc rgb "#555555" behind
  set arrow 1 from 0, FK_min to 0, ytop nohead lw 2.5 lc rgb "#333333"
  set arrow 2 from W, FK_min to W, ytop nohead lw 2.5 lc rgb "#333333"
  set title sprintf("N = %d %s (%dD), A = %.3g mm, f = %.4g Hz, Γ = %.3g\nt = %.4f s, ωt = %3.0f°", \
                    N, D == 3 ? "spheres" : "discs", D, A_mm, F, GAMMA, TMS[k + 1], PHS[k + 1])
  plot data using (column("frame") == k ? column("x_m") * 1e3 : NaN):(up(0) * 1e3):(column("r_m") * 1e3):"speed_m_s" \
       with circles lc palette
}
unset output
