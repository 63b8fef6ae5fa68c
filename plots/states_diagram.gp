# shakedem: the state diagram past the onset (`shakedem states`), from
# states.csv (one point per row, its verdict) and published_boundaries.csv
# (the published thresholds, with their sources: each a vertical line at its
# Gamma over the depths it was measured for, named in the key).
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

set encoding utf8
set datafile separator comma
set datafile columnheaders

# The vertical extent of the points, for the boundaries drawn over all of it.
stats 'states.csv' using YCOL nooutput
YLO = STATS_min
YHI = STATS_max
PAD = (YHI > YLO) ? 0.08 * (YHI - YLO) : (YLO != 0 ? 0.5 * abs(YLO) : 1)
set yrange [YLO - PAD : YHI + 2.5 * PAD]
# The published thresholds, one key entry each (its label, the CSV's first field).
DASH(i) = i + 1  # a number: "dashtype (...)" would read a dash pattern
# The i-th label (from 1) of NAMES.
name_at(s, i) = (i <= 1) ? (strstrt(s, SEP) > 0 ? s[1:strstrt(s, SEP) - 1] : s) : name_at(s[strstrt(s, SEP) + 1:], i - 1)
boundary_name(i) = name_at(NAMES, i)

set grid lt 1 lw 0.5 lc rgb "#d4d4d4"
set border lw 1.2
set key at screen 0.5, screen 0.01 center bottom horizontal box opaque samplen 3 spacing 1.1 maxcols 4
set bmargin 10
set xlabel "Γ = A ω² / g [-]"
set ylabel YLABEL

STATES = "solid bouncing aperiodic undulations leidenfrost convection gas"
array PT[7] = [4, 7, 6, 9, 5, 11, 1]
array LC[7] = ["#777777", "#2e86ab", "#d1495b", "#edae49", "#66a182", "#8d6a9f", "#111111"]
lo(c) = (strcol("layers_min") eq "") ? YLO - PAD : column("layers_min")
hi(c) = (strcol("layers_max") eq "") ? YHI + 2.5 * PAD : column("layers_max")
# A boundary's vertical span: its depths when the axis is the depth, else all of it.
span_lo(c) = YCOL eq "layers" ? lo(c) : YLO - PAD
span_hi(c) = YCOL eq "layers" ? hi(c) : YHI + 2.5 * PAD

do for [fmt in "png svg"] {
  if (fmt eq "png") {
    if (strstrt(GPVAL_TERMINALS, "pngcairo") > 0) {
      set terminal pngcairo size 1200,760 enhanced font "Sans,12" linewidth 1.5
    } else {
      set terminal png size 1200,760 enhanced font "Sans,12"
    }
  } else {
    set terminal svg size 1200,760 enhanced font "Sans,12" linewidth 1.5 background "white"
  }
  set output prefix . "states_diagram." . fmt . suffix
  set title "state diagram: " . WHAT . " (bouncing labelled with its period n)"
  # Every point carries a label, empty but for the bouncing ones: gnuplot 5.4 crashes
  # (SIGSEGV) on a labels plot without one valid point (a grid of one aperiodic point).
  if (NB > 0) {
    plot for [i = 1:words(STATES)] 'states.csv' \
           using "gamma":(strcol("state") eq word(STATES, i) ? column(YCOL) : NaN) \
           with points pt PT[i] ps 1.6 lc rgb LC[i] title word(STATES, i), \
         'states.csv' using "gamma":(column(YCOL)):(strcol("state") eq "bouncing" ? strcol("period_drive_periods") : "") \
           with labels offset 0,1.1 font ",9" notitle, \
         for [i = 1:NB] 'published_boundaries.csv' every ::(i - 1)::(i - 1) \
           using "gamma":(span_lo(0)):(0):(span_hi(0) - span_lo(0)) \
           with vectors nohead dashtype DASH(i) lw 1.8 lc rgb "#444444" title sprintf("published: %s", boundary_name(i))
  } else {
    plot for [i = 1:words(STATES)] 'states.csv' \
           using "gamma":(strcol("state") eq word(STATES, i) ? column(YCOL) : NaN) \
           with points pt PT[i] ps 1.6 lc rgb LC[i] title word(STATES, i), \
         'states.csv' using "gamma":(column(YCOL)):(strcol("state") eq "bouncing" ? strcol("period_drive_periods") : "") \
           with labels offset 0,1.1 font ",9" notitle
  }
  set output
}
