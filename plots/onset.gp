# shakedem: the onset figures, the source paper's Figs. 8 and 9, from onset.csv.
#
# Run in a folder written by `shakedem reproduce` or `shakedem sweep` (shakedem
# copies this script and style.gp to DIR/plots/ and runs it there; `shakedem
# plot DIR` does the same):
#   gnuplot -c plots/onset.gp "2 20" "ramp paper chirp" 9.81 "2 20"
#   gnuplot -e "style='paper'" -c plots/onset.gp ...   (8.6 cm wide: plots/style.gp)
# ARG1  the column sizes N to draw            (default "2 20")
# ARG2  the protocols to draw                 (default "ramp paper chirp")
# ARG3  g [m/s^2], for Gamma = A w^2 / g      (default 9.81)
# ARG4  the N of the measured points in experiment.csv, "" for none (default "")
# ARG5, ARG6  the search range [Hz]: the frequency axis fits the data, within it
#       (default: no limit)
# Reads onset.csv (and experiment.csv); writes onset_acceleration.{png,svg}
# (A w_c^2 vs f_c) and onset_gamma.{png,svg} (Gamma_c vs f_c). The colour (and
# the filling: filled, open) tells the column size, the marker and the dash the
# protocol, a cross with its error bar is a measured point (colour: its N);
# the key names each once, beside the plot. The horizontal bar of a point is the
# bisection's last bracket [bracket_low_hz, critical_frequency_hz] (the onset
# lies in it), the vertical bar the same bracket in A w^2 or Gamma. The
# reference line (Gamma = 1) is drawn first, behind the data.

BALLS = (ARGC >= 1 && ARG1 ne "") ? ARG1 : "2 20"
PROTOCOLS = (ARGC >= 2 && ARG2 ne "") ? ARG2 : "ramp paper chirp"
g = (ARGC >= 3 && ARG3 ne "") ? ARG3 + 0.0 : 9.81
EXP_BALLS = (ARGC >= 4) ? ARG4 : ""
FMIN = (ARGC >= 6 && ARG5 ne "" && ARG6 ne "") ? ARG5 + 0.0 : NaN
FMAX = (ARGC >= 6 && ARG5 ne "" && ARG6 ne "") ? ARG6 + 0.0 : NaN
suffix = exists("tmp_suffix") ? tmp_suffix : ""
prefix = exists("tmp_prefix") ? tmp_prefix : ""
load "plots/style.gp"

set encoding utf8
set datafile separator comma
set datafile columnheaders

# One table per series (N, protocol): the detached rows, in the file's order
# (amplitude), so that the lines join the points of one series only. Columns:
# f_c, A w_c^2, the bracket's low end f_low and A (2 pi f_low)^2 (f_c and
# A w_c^2 where the search has no bracket, as a chirp).
f_low(dummy) = strcol("bracket_low_hz") eq "" ? column("critical_frequency_hz") : column("bracket_low_hz")
acc_low(dummy) = strcol("bracket_low_hz") eq "" ? column("critical_acceleration_m_s2") \
          : column("amplitude_m") * (2 * pi * column("bracket_low_hz"))**2
do for [b in BALLS] {
  do for [p in PROTOCOLS] {
    eval sprintf("set print $s_%s_%s", b, p)
    print ""
    unset print
    eval sprintf("set table $s_%s_%s append", b, p)
    plot 'onset.csv' using "critical_frequency_hz":"critical_acceleration_m_s2":(f_low(0)):(acc_low(0)) with table \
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
# One shape per protocol: ramp circle, paper square, chirp cross (seen through
# a circle where ramp and chirp coincide), wiggle diamond; filled for the first
# size, open and larger for the next (coinciding sizes stay visible).
pt_filled(p) = p eq "ramp" ? 7 : p eq "paper" ? 5 : p eq "chirp" ? 2 : p eq "wiggle" ? 13 : 15
pt(p, i) = p eq "chirp" ? 2 : pt_filled(p) - ((i - 1) % 2)
ps(i) = (i - 1) % 2 == 0 ? 1.2 : 1.9
dt(p) = p eq "ramp" ? 1 : p eq "paper" ? 2 : p eq "chirp" ? 3 : 4
series(i, p) = sprintf("$s_%s_%s", word(BALLS, i), p)

set grid back lt 1 lw 0.5 lc rgb "#dedede"
# The key beside the plot, as wide as its longest title.
LONGEST = 9
do for [b in BALLS] { LONGEST = max2(LONGEST, strlen(b) + 4) }
do for [p in PROTOCOLS] { LONGEST = max2(LONGEST, strlen(p)) }
set rmargin at screen key_right(LONGEST)
set key at screen key_right(LONGEST) + KEY_GAP, graph 1 left top Left reverse nobox samplen 1.5 spacing KEY_SPACING
set xlabel "critical frequency f_c [Hz]"
set mxtics 2
set mytics 2
set bars small
set border lw 1.2 front
set autoscale fix
set offsets graph 0.05, graph 0.05, graph 0.08, graph 0.08
if (FMIN == FMIN) { set xrange [FMIN < * : * < FMAX] }

do for [fmt in "png svg"] {
  eval term(fmt, 1000, 700)

  set output prefix . "onset_acceleration." . fmt . suffix
  set title fig_title("Critical acceleration vs critical frequency (the paper's Fig. 8)")
  set ylabel "critical acceleration A ω_c^2 [m/s^2]"
  plot g with lines lc rgb "#8c8c8c" dt 2 lw 1 title "A ω^2 = g", \
       for [i = 1:words(BALLS)] for [p in PROTOCOLS] series(i, p) using 1:2 with lines \
         lc rgb color(i) dt dt(p) lw 1 notitle, \
       for [i = 1:words(BALLS)] for [p in PROTOCOLS] series(i, p) using 1:2:3:1:4:2 with xyerrorbars \
         lc rgb color(i) pt pt(p, i) ps ps(i) lw 1 notitle, \
       for [k = 1:words(EXP_BALLS)] sprintf("$e_%s", word(EXP_BALLS, k)) using 1:2:3 with yerrorbars \
         lc rgb ncolor(word(EXP_BALLS, k)) pt 3 ps 1.6 lw 1 notitle, \
       for [i = 1:words(BALLS)] keyentry with linespoints lc rgb color(i) pt pt("ramp", i) ps ps(i) lw 1.5 \
         title sprintf("N = %s", word(BALLS, i)), \
       for [p in PROTOCOLS] keyentry with linespoints lc rgb "#000000" pt pt_filled(p) ps 1.2 dt dt(p) lw 1 title p, \
       for [k = 1:(words(EXP_BALLS) > 0)] keyentry with points lc rgb "#000000" pt 3 ps 1.6 title "measured"

  set output prefix . "onset_gamma." . fmt . suffix
  set title fig_title("Γ_c = A ω_c^2 / g vs critical frequency (the paper's Fig. 9)")
  set ylabel "Γ_c = A ω_c^2 / g [-]"
  plot 1 with lines lc rgb "#8c8c8c" dt 2 lw 1 title "Γ = 1", \
       for [i = 1:words(BALLS)] for [p in PROTOCOLS] series(i, p) using 1:($2 / g) with lines \
         lc rgb color(i) dt dt(p) lw 1 notitle, \
       for [i = 1:words(BALLS)] for [p in PROTOCOLS] series(i, p) using 1:($2 / g):3:1:($4 / g):($2 / g) \
         with xyerrorbars lc rgb color(i) pt pt(p, i) ps ps(i) lw 1 notitle, \
       for [k = 1:words(EXP_BALLS)] sprintf("$e_%s", word(EXP_BALLS, k)) using 1:($2 / g):($3 / g) with yerrorbars \
         lc rgb ncolor(word(EXP_BALLS, k)) pt 3 ps 1.6 lw 1 notitle, \
       for [i = 1:words(BALLS)] keyentry with linespoints lc rgb color(i) pt pt("ramp", i) ps ps(i) lw 1.5 \
         title sprintf("N = %s", word(BALLS, i)), \
       for [p in PROTOCOLS] keyentry with linespoints lc rgb "#000000" pt pt_filled(p) ps 1.2 dt dt(p) lw 1 title p, \
       for [k = 1:(words(EXP_BALLS) > 0)] keyentry with points lc rgb "#000000" pt 3 ps 1.6 title "measured"
  unset output
}
