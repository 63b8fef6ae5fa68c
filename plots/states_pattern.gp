# shakedem: a 3D bed's surface as the pattern papers print it (`shakedem
# states`, docs/model.md section 18.7), from one point's folder: left, the top
# view of the height field h(x, y) less its mean (surface_height.csv: the
# grains' height at the verdict's phase of the last observed period), a
# diverging palette symmetric about 0, the box's extent in mm at equal aspect;
# right, the power spectrum its verdict judged (surface_spectrum.csv: the
# demodulated pattern under a Hann window), log10 of the power against q in
# cycles across the box, grey (darker: more power), the dominant ring drawn as a dashed red circle.
#
# Run in the states folder (shakedem copies this script to DIR/plots/):
#   gnuplot -c plots/states_pattern.gp fields/gamma_3_grains_2000_f_13.4 \
#     "Γ = 3, N = 2000, f = 13.4 Hz" disordered 2 0.0248 1.69
# ARG1 the point's folder (relative to DIR), ARG2 the point (for the title),
# ARG3 the pattern (flat, stripes, squares, hexagons, disordered), ARG4 its
# period in drive periods (2 or 4; 0 none), ARG5 its wavelength [m] and ARG6
# its ring [cycles across the box] ("" none: no circle).
# Writes ARG1/states_pattern.{png,svg} (shakedem: into its private folder).

POINT = (ARGC >= 1 && ARG1 ne "") ? ARG1 : "."
WHAT = (ARGC >= 2) ? ARG2 : ""
PATTERN = (ARGC >= 3) ? ARG3 : ""
PERIOD = (ARGC >= 4 && ARG4 ne "") ? ARG4 + 0 : 0
LAMBDA = (ARGC >= 5 && ARG5 ne "") ? ARG5 + 0.0 : NaN
RING = (ARGC >= 6 && ARG6 ne "") ? ARG6 + 0.0 : NaN
suffix = exists("tmp_suffix") ? tmp_suffix : ""
prefix = exists("tmp_prefix") ? tmp_prefix : (POINT . "/")
load "plots/style.gp"

HEIGHT = POINT . "/surface_height.csv"
SPECTRUM = POINT . "/surface_spectrum.csv"

set encoding utf8
set datafile separator comma
set datafile columnheaders

# The box [0, W]: the cells' centres run from c/2 to W - c/2.
stats HEIGHT using "x_m" nooutput
BOX_MM = (STATS_min + STATS_max) * 1e3
CELLS = int(sqrt(STATS_records) + 0.5)
stats HEIGHT using (abs(column("h_m"))) nooutput
H_MAX_MM = STATS_max > 0 ? STATS_max * 1e3 : 1.0
stats SPECTRUM using "qx_cycles" nooutput
Q_LO = STATS_min - 0.5
Q_HI = STATS_max + 0.5
# Six decades of power below the largest (a field at rest, all 0: any range).
stats SPECTRUM using "power_m2" nooutput
LOG_HI = STATS_max > 0 ? log10(STATS_max) : 0
LOG_LO = LOG_HI - 6

VERDICT = PATTERN eq "" ? "" : PATTERN eq "flat" || PERIOD == 0 \
  ? "flat: no field repeats at f/2 or f/4" \
  : (LAMBDA == LAMBDA ? sprintf("%s, f/%d, λ = %.3g mm", PATTERN, PERIOD, LAMBDA * 1e3) : sprintf("%s, f/%d", PATTERN, PERIOD))
TITLE = WHAT eq "" ? VERDICT : (VERDICT eq "" ? WHAT : WHAT . ": " . VERDICT)

set border lw 1.2 front
set tics front out nomirror
set size ratio -1
# One journal column holds both panels: short labels, few tics.
Q_LABEL = PAPER ? "[cycles]" : "[cycles across the box]"
# Tics a 1-2-5 step apart, about 6 across a panel (2.5 in a journal's column).
nice(x) = (nice_m = 10**floor(log10(x)), nice_f = x / nice_m, \
           (nice_f <= 1 ? 1 : nice_f <= 2 ? 2 : nice_f <= 5 ? 5 : 10) * nice_m)
X_STEP = nice(BOX_MM / (PAPER ? 2.5 : 6))
Q_STEP = nice((Q_HI - Q_LO) / (PAPER ? 2.5 : 6))

do for [fmt in "png svg"] {
  eval term(fmt, 1200, PAPER ? 620 : 560)
  set output prefix . "states_pattern." . fmt . suffix
  set multiplot layout 1, 2 title fig_title(TITLE)

  # The top view: h(x, y) - <h>, blue below, red above, white at the mean.
  set xtics X_STEP
  set ytics X_STEP
  set title PAPER ? "" : sprintf("height field, %d × %d cells", CELLS, CELLS)
  set xlabel "x [mm]"
  set ylabel "y [mm]"
  set xrange [0:BOX_MM]
  set yrange [0:BOX_MM]
  set palette defined (-1 "#2166ac", -0.5 "#92c5de", 0 "#f7f7f7", 0.5 "#f4a582", 1 "#b2182b")
  set cbrange [-H_MAX_MM:H_MAX_MM]
  set cbtics PAPER ? H_MAX_MM : H_MAX_MM / 2 format "%.2g"
  set cblabel PAPER ? "h [mm]" : "h - ⟨h⟩ [mm]"
  plot HEIGHT using (column("x_m") * 1e3):(column("y_m") * 1e3):(column("h_m") * 1e3) with image notitle

  # The spectrum the verdict judged, its dominant ring.
  set title PAPER ? "" : (PERIOD == 4 ? "power spectrum (f/4 demodulation)" : "power spectrum (f/2 demodulation)")
  set xlabel "q_x " . Q_LABEL
  set ylabel "q_y " . Q_LABEL
  set xtics Q_STEP
  set ytics Q_STEP
  set xrange [Q_LO:Q_HI]
  set yrange [Q_LO:Q_HI]
  set palette defined (0 "#ffffff", 1 "#1a1a1a")
  set cbrange [LOG_LO:LOG_HI]
  set cbtics PAPER ? 2 : 1 format "%.0f"
  set cblabel PAPER ? "log S [m²]" : "log_{10} S [m²]"
  if (RING == RING) {
    set object 1 circle at 0, 0 size RING front fillstyle empty border lc rgb "#d1495b" lw 2 dt 2
    set label 1 sprintf("ring %.3g", RING) at graph 0.03, graph 0.93 left front tc rgb "#d1495b"
  }
  plot SPECTRUM using "qx_cycles":"qy_cycles":(column("power_m2") > 10**LOG_LO ? log10(column("power_m2")) : LOG_LO) \
       with image notitle
  unset object 1
  unset label 1
  unset multiplot
  set output
}
