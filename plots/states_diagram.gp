# shakedem: the state diagram past the onset (`shakedem states`), from
# states.csv (one point per row, its verdict) and published_boundaries.csv
# (the published thresholds, with their sources: each a vertical line at its
# Gamma over the depths it was measured for, in a colour of its own, named in the
# key; lines at one Gamma are dashed over one another, so that each shows).
# The axes span the grid's points and every published line, none on the frame.
#
# Run in the folder (shakedem copies this script to DIR/plots/):
#   gnuplot -c plots/states_diagram.gp layers "bed of N = 2000 grains, f = 25 Hz" 3 "$(cut -d, -f1 ...)"
# ARG1 the column of states.csv on the vertical axis: layers, frequency_hz or
# amplitude_m; ARG2 the title's system and drive; ARG3 the number of rows of
# published_boundaries.csv, ARG4 their labels (its first field), separated by the
# byte 0x1f. (shakedem counts them: the script starts no other program.)
# Writes states_diagram.{png,svg}.

YCOL = (ARGC >= 1 && ARG1 ne "") ? ARG1 : "layers"
WHAT = (ARGC >= 2) ? ARG2 : ""
NB = (ARGC >= 3 && ARG3 ne "") ? int(ARG3 + 0) : 0
NAMES = (ARGC >= 4) ? ARG4 : ""
SEP = "\037"
YLABEL = YCOL eq "frequency_hz" ? "drive frequency f [Hz]" : \
         YCOL eq "amplitude_m" ? "plate amplitude A [m]" : "depth F = N d^{D-1} / S [layers]"
suffix = exists("tmp_suffix") ? tmp_suffix : ""
prefix = exists("tmp_prefix") ? tmp_prefix : ""
load "plots/style.gp"

set encoding utf8
set datafile separator comma
set datafile columnheaders

# The published thresholds: their Gammas, and each one's rank among those at the same
# Gamma (0 for the first), which sets its dash: the first is solid, the next ones dashed
# over it, so that coincident lines show both colours. Each has its own colour.
array PG[NB > 0 ? NB : 1]
do for [i = 1:NB] {
  stats 'published_boundaries.csv' every ::(i - 1)::(i - 1) using "gamma" nooutput
  PG[i] = STATS_min
}
rank(i) = sum [j = 1:i - 1] (PG[j] == PG[i] ? 1 : 0)
DASH(i) = rank(i) + 1  # a number: "dashtype (...)" would read a dash pattern
array BC[6] = ["#c2185b", "#1565c0", "#e65100", "#6a1b9a", "#00695c", "#5d4037"]
colour(i) = BC[(i - 1) % 6 + 1]
# The i-th label (from 1) of NAMES.
name_at(s, i) = (i <= 1) ? (strstrt(s, SEP) > 0 ? s[1:strstrt(s, SEP) - 1] : s) : name_at(s[strstrt(s, SEP) + 1:], i - 1)
boundary_name(i) = name_at(NAMES, i)

# The states found (the key names only these), counted before any range is set.
STATES = "solid bouncing aperiodic undulations leidenfrost convection gas"
array NST[7]
do for [i = 1:7] {
  stats 'states.csv' using (strcol("state") eq word(STATES, i) ? 1 : 0) nooutput
  NST[i] = STATS_sum
}
state_title(i) = NST[i] > 0 ? word(STATES, i) : ""
NFOUND = sum [i = 1:7] (NST[i] > 0 ? 1 : 0)

# The axes fit the grid: Gamma over the points and every published line, the vertical
# axis over the points (and the depths a threshold was measured at), with a margin
# so that no point or line lies on the frame.
stats 'states.csv' using "gamma" nooutput
XLO = STATS_min
XHI = STATS_max
do for [i = 1:NB] {
  XLO = PG[i] < XLO ? PG[i] : XLO
  XHI = PG[i] > XHI ? PG[i] : XHI
}
stats 'states.csv' using YCOL nooutput
YLO = STATS_min
YHI = STATS_max
if (NB > 0 && YCOL eq "layers") {
  stats 'published_boundaries.csv' \
    using (strcol("layers_min") eq "" ? YLO : column("layers_min")):(strcol("layers_max") eq "" ? YHI : column("layers_max")) \
    nooutput
  YLO = STATS_min_x < YLO ? STATS_min_x : YLO
  YHI = STATS_max_y > YHI ? STATS_max_y : YHI
}
# (the ranges set after every stats: stats reads only points inside them)
XPAD = (XHI > XLO) ? 0.05 * (XHI - XLO) : 0.5
set xrange [XLO - XPAD : XHI + XPAD]
PAD = (YHI > YLO) ? 0.1 * (YHI - YLO) : (YLO != 0 ? 0.1 * abs(YLO) : 1)
set yrange [YLO - PAD : YHI + PAD]

set grid back lt 1 lw 0.5 lc rgb "#dedede"
set border lw 1.2 front
# The key under the plot: the published lines first (drawn first, behind the
# points), then the states found; two columns on a screen, one in a paper's column.
KEYROWS = PAPER ? NB + NFOUND : int((NB + NFOUND + 1) / 2)
if (PAPER) {
  set key at screen 0.02, screen 0.01 left bottom vertical Left reverse nobox samplen 2 spacing KEY_SPACING maxcols 1
} else {
  set key at screen 0.5, screen 0.01 center bottom horizontal box opaque samplen 3 spacing 1.1 width -6 maxcols 2
  if (NB > 0) { set key title "lines: the published thresholds, with their sources; points: the states computed" }
}
set bmargin KEYROWS * KEY_SPACING + (PAPER ? 3.5 : 5.5)
set xlabel "Γ = A ω² / g [-]"
set ylabel YLABEL

array PT[7] = [4, 7, 6, 9, 5, 11, 1]
array LC[7] = ["#777777", "#2e86ab", "#d1495b", "#edae49", "#66a182", "#8d6a9f", "#111111"]
lo(c) = (strcol("layers_min") eq "") ? YLO - PAD : column("layers_min")
hi(c) = (strcol("layers_max") eq "") ? YHI + PAD : column("layers_max")
# A boundary's vertical span: its depths when the axis is the depth, else all of it.
span_lo(c) = YCOL eq "layers" ? lo(c) : YLO - PAD
span_hi(c) = YCOL eq "layers" ? hi(c) : YHI + PAD

do for [fmt in "png svg"] {
  eval term(fmt, 1200, PAPER ? 1000 + 60 * KEYROWS : 760)
  KEYFONT = font_spec(fmt, PAPER ? 0.8 : 1)
  LABELFONT = font_spec(fmt, 0.75)
  set key font KEYFONT
  set output prefix . "states_diagram." . fmt . suffix
  set title fig_title("state diagram: " . WHAT . " (bouncing labelled with its period n)")
  # Every point carries a label, empty but for the bouncing ones: gnuplot 5.4 crashes
  # (SIGSEGV) on a labels plot without one valid point (a grid of one aperiodic point).
  if (NB > 0) {
    plot for [i = 1:NB] 'published_boundaries.csv' every ::(i - 1)::(i - 1) \
           using "gamma":(span_lo(0)):(0):(span_hi(0) - span_lo(0)) \
           with vectors nohead dashtype DASH(i) lw 2.2 lc rgb colour(i) title boundary_name(i), \
         for [i = 1:words(STATES)] 'states.csv' \
           using "gamma":(strcol("state") eq word(STATES, i) ? column(YCOL) : NaN) \
           with points pt PT[i] ps 1.6 lc rgb LC[i] title state_title(i), \
         'states.csv' using "gamma":(column(YCOL)):(strcol("state") eq "bouncing" ? strcol("period_drive_periods") : "") \
           with labels offset 0,1.1 font LABELFONT notitle
  } else {
    plot for [i = 1:words(STATES)] 'states.csv' \
           using "gamma":(strcol("state") eq word(STATES, i) ? column(YCOL) : NaN) \
           with points pt PT[i] ps 1.6 lc rgb LC[i] title state_title(i), \
         'states.csv' using "gamma":(column(YCOL)):(strcol("state") eq "bouncing" ? strcol("period_drive_periods") : "") \
           with labels offset 0,1.1 font LABELFONT notitle
  }
  set output
}
