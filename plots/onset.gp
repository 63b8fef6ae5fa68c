# shakedem: the onset figures, the source paper's Figs. 8 and 9, from onset.csv.
#
# Run in a folder written by `shakedem reproduce` or `shakedem sweep` (shakedem
# copies this script to DIR/plots/ and runs it there; `shakedem plot DIR` does
# the same):
#   gnuplot -c plots/onset.gp "2 20" "ramp paper chirp" 9.81 "2 20"
# ARG1  the column sizes N to draw            (default "2 20")
# ARG2  the protocols to draw                 (default "ramp paper chirp")
# ARG3  g [m/s^2], for Gamma = A w^2 / g      (default 9.81)
# ARG4  the N of the measured points in experiment.csv, "" for none (default "")
# ARG5, ARG6  the frequency axis [Hz], the search range (default: automatic)
# Reads onset.csv (and experiment.csv); writes onset_acceleration.{png,svg}
# (A w_c^2 vs f_c) and onset_gamma.{png,svg} (Gamma_c vs f_c). Colour and
# filling tell the column size, the marker and the dash the protocol.

BALLS = (ARGC >= 1 && ARG1 ne "") ? ARG1 : "2 20"
PROTOCOLS = (ARGC >= 2 && ARG2 ne "") ? ARG2 : "ramp paper chirp"
g = (ARGC >= 3 && ARG3 ne "") ? ARG3 + 0.0 : 9.81
EXP_BALLS = (ARGC >= 4) ? ARG4 : ""
FMIN = (ARGC >= 6 && ARG5 ne "" && ARG6 ne "") ? ARG5 + 0.0 : NaN
FMAX = (ARGC >= 6 && ARG5 ne "" && ARG6 ne "") ? ARG6 + 0.0 : NaN
suffix = exists("tmp_suffix") ? tmp_suffix : ""
prefix = exists("tmp_prefix") ? tmp_prefix : ""

set encoding utf8
set datafile separator comma
set datafile columnheaders

# One table per series (N, protocol): the detached rows, in the file's order
# (amplitude), so that the lines join the points of one series only.
do for [b in BALLS] {
  do for [p in PROTOCOLS] {
    eval sprintf("set print $s_%s_%s", b, p)
    print ""
    unset print
    eval sprintf("set table $s_%s_%s append", b, p)
    plot 'onset.csv' using "critical_frequency_hz":"critical_acceleration_m_s2" with table \
         if (column("balls") == b + 0 && strcol("protocol") eq p && strcol("detached") eq "true")
    unset table
  }
}
# gnuplot resolves a datablock name even for an empty iteration: $e_ exists.
set print $e_
print ""
unset print
do for [e in EXP_BALLS] {
  eval sprintf("set print $e_%s", e)
  print ""
  unset print
  eval sprintf("set table $e_%s append", e)
  plot 'experiment.csv' using "frequency_hz":"critical_acceleration_m_s2":(valid(4) ? column(4) : 0) with table \
       if (column("balls") == e + 0)
  unset table
}
# The tables are whitespace-separated, without a header.
set datafile separator whitespace
unset datafile columnheaders

COLORS = "#1f5fa8 #c8322b #2b8a3e #7b3fa0 #d9730d #555555"
color(i) = word(COLORS, (i - 1) % words(COLORS) + 1)
position(list, w, k) = k > words(list) ? 0 : (word(list, k) eq w ? k : position(list, w, k + 1))
ncolor(n) = position(BALLS, n, 1) > 0 ? color(position(BALLS, n, 1)) : "#000000"
# Filled markers for the first size, open ones for the next (overlaps stay visible).
pt_filled(p) = p eq "ramp" ? 7 : p eq "paper" ? 5 : p eq "chirp" ? 9 : p eq "wiggle" ? 13 : 15
pt(p, i) = pt_filled(p) - ((i - 1) % 2)
ps(i) = (i - 1) % 2 == 0 ? 1.3 : 2.0
dt(p) = p eq "ramp" ? 1 : p eq "paper" ? 2 : p eq "chirp" ? 3 : 4
series(i, p) = sprintf("$s_%s_%s", word(BALLS, i), p)
series_title(i, p) = sprintf("N = %s, %s", word(BALLS, i), p)

set grid lt 1 lw 0.5 lc rgb "#d4d4d4"
set key outside right top box opaque samplen 3 spacing 1.2
set xlabel "critical frequency f_c [Hz]"
set mxtics 2
set mytics 2
if (FMIN == FMIN) { set xrange [FMIN:FMAX]; set offsets 0, 0, graph 0.08, graph 0.08 } \
else { set offsets graph 0.03, graph 0.03, graph 0.08, graph 0.08 }
set border lw 1.2

do for [fmt in "png svg"] {
  if (fmt eq "png") {
    if (strstrt(GPVAL_TERMINALS, "pngcairo") > 0) {
      set terminal pngcairo size 1100,700 enhanced font "Sans,12" linewidth 1.5
    } else {
      set terminal png size 1100,700 enhanced font "Sans,12"
    }
  } else {
    set terminal svg size 1100,700 enhanced font "Sans,12" linewidth 1.5 background "white"
  }

  set output prefix . "onset_acceleration." . fmt . suffix
  set title "Critical acceleration vs critical frequency (the paper's Fig. 8)"
  set ylabel "critical acceleration A ω_c^2 [m/s^2]"
  plot g with lines lc rgb "#7a7a7a" dt 4 lw 2.5 title sprintf("A ω^2 = g = %g m/s^2 (Γ = 1)", g), \
       for [i = 1:words(BALLS)] for [p in PROTOCOLS] series(i, p) using 1:2 with linespoints \
         lc rgb color(i) pt pt(p, i) ps ps(i) dt dt(p) lw 1.5 title series_title(i, p), \
       for [e in EXP_BALLS] sprintf("$e_%s", e) using 1:2:3 with yerrorbars lc rgb ncolor(e) pt 3 ps 1.8 lw 1.5 \
         title sprintf("measured, N = %s", e)

  set output prefix . "onset_gamma." . fmt . suffix
  set title "Γ_c = A ω_c^2 / g vs critical frequency (the paper's Fig. 9)"
  set ylabel "Γ_c = A ω_c^2 / g [-]"
  plot 1 with lines lc rgb "#7a7a7a" dt 4 lw 2.5 title "Γ = 1 (quasi-static onset)", \
       for [i = 1:words(BALLS)] for [p in PROTOCOLS] series(i, p) using 1:($2 / g) with linespoints \
         lc rgb color(i) pt pt(p, i) ps ps(i) dt dt(p) lw 1.5 title series_title(i, p), \
       for [e in EXP_BALLS] sprintf("$e_%s", e) using 1:($2 / g):($3 / g) with yerrorbars lc rgb ncolor(e) pt 3 ps 1.8 lw 1.5 \
         title sprintf("measured, N = %s", e)
  unset output
}
