// The figures, drawn by gnuplot from the tables in a folder. Each script of
// plots/ is copied to DIR/plots/ and run there (so that a reader can rerun or
// edit it by hand); its PNG and SVG are written under temporary names and
// renamed when gnuplot has finished, so a figure is whole or absent.
//
//   onset.gp      onset.csv [+ experiment.csv] -> onset_acceleration, onset_gamma
//   run.gp        series.csv                   -> run_heights
//   snapshots.gp  frames.csv                   -> snapshots
//   bed.gp        bed.csv                      -> bed_periods
//   bed_snapshots.gp bed_snapshots.csv         -> bed_snapshots
//   bed_movie.gp  bed_movie.csv                -> bed_movie.gif (--movie)
//   bed_onset.gp  bed_onset.csv + rigid_bed.csv -> bed_onset
//   collision.gp  collision.csv + collision_theory.csv -> collision_restitution
#pragma once

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "shakedem/io/experiment_data.hpp"
#include "shakedem/io/onset_table.hpp"
#include "shakedem/io/run_summary.hpp"
#include "shakedem/io/scenario.hpp"

namespace shakedem {

struct Figure {
  std::string name;   // "onset_gamma": NAME.png and NAME.svg in the folder
  std::string title;  // one line
};

// A w_c^2 vs f_c and Gamma_c vs f_c for every column size and protocol with an
// onset in `rows` (none: no figure), measured points overlaid if `experiment`
// (then DIR/experiment.csv must hold them), frequency axis [fmin, fmax] Hz.
std::vector<Figure> draw_onset_figures(const std::filesystem::path& dir, const std::vector<OnsetRow>& rows, double g,
                                       const ExperimentData* experiment, double fmin_hz, double fmax_hz);

// The run's heights and gap vs time (series.csv) and, if DIR/frames.csv
// exists, the snapshots of the column.
std::vector<Figure> draw_run_figures(const std::filesystem::path& dir, const RunSummary& run, const Scenario& sc);

// A driven bed's observables per period (DIR/bed.csv, at least one row):
// expansion, the top layer's airborne fraction with the envelope, granular
// temperature, contacts per grain. The other arguments only label it.
std::vector<Figure> draw_bed_figures(const std::filesystem::path& dir, int grains, double amplitude_m,
                                     double frequency_hz, double gamma);

// How a bed's pictures are labelled and framed (the scenario's bed).
struct BedPictureLabels {
  int dimension = 2, grains = 0;
  double amplitude_m = 0, frequency_hz = 0, gamma = 0;
  double width_m = 0;        // the container's width W [m]
  bool cylinder = false;     // a round container of diameter W (3D)
};

// The grains at the phases of one drive period (DIR/bed_snapshots.csv, at
// least one row): 2D discs coloured by speed; 3D a side view coloured by
// speed above a top view coloured by height, per phase.
std::vector<Figure> draw_bed_snapshot_figures(const std::filesystem::path& dir, const BedPictureLabels& b);
// --movie: the animated GIF DIR/bed_movie.gif of DIR/bed_movie.csv's frames,
// whole (GIF89a ... trailer) or absent; ToolError if gnuplot fails.
void draw_bed_movie(const std::filesystem::path& dir, const BedPictureLabels& b);

// A bed's onset search (DIR/bed_onset.csv, DIR/rigid_bed.csv): each run's
// largest airborne fraction of the top layer against Gamma, the threshold,
// the completely inelastic rigid body's fraction, and the onset Gamma_c with
// the highest Gamma seen at rest below it (NaN: none).
std::vector<Figure> draw_bed_onset_figures(const std::filesystem::path& dir, int grains, int dimension,
                                           double amplitude_m, double threshold, double gamma_c, double gamma_low);

// A collision experiment's restitution vs impact speed (DIR/collision.csv, and
// DIR/collision_theory.csv's curve where the normal law has a theory), labelled
// by the scenario's grains and law.
std::vector<Figure> draw_collision_figures(const std::filesystem::path& dir, const Scenario& s);

// `states DIR`: the bifurcation diagram states_bifurcation (plots/states.gp)
// from DIR/takeoff.csv, of a column or a bed of `grains` (its grid's N,
// "2, 20"); the state diagram states_diagram (plots/states_diagram.gp) from
// DIR/states.csv and DIR/published_boundaries.csv, `y_column` of states.csv on
// its vertical axis; the centre of mass's subharmonic response states_spectrum
// (plots/states_spectrum.gp) from DIR/states.csv; a bed's packing profiles states_profiles
// (plots/states_profiles.gp). `fixed` names the drive parameter held.
std::vector<Figure> draw_states_figures(const std::filesystem::path& dir, const std::string& grains, bool bed,
                                        const std::string& fixed, const std::string& y_column);

// A 3D bed's point of a states grid: its surface's top view and spectrum
// states_pattern (plots/states_pattern.gp) from DIR/POINT/surface_height.csv and
// surface_spectrum.csv (io/surface_csv.hpp), into DIR/POINT (`point` relative to
// DIR: "fields/gamma_3_grains_2000_f_13.4"); the title from states.csv's row.
struct PatternLabels {
  std::string point;           // "Γ = 3, N = 2000, f = 13.4 Hz"
  std::string pattern;         // flat, stripes, squares, hexagons, disordered
  int period = 0;              // 2 or 4 drive periods; 0 none
  double wavelength_m = NAN;   // [m]
  double ring = NAN;           // [cycles across the box]; NaN: no circle
};
Figure draw_states_pattern_figure(const std::filesystem::path& dir, const std::string& point, const PatternLabels& l);

}  // namespace shakedem

