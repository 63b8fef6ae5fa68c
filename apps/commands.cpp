#include "commands.hpp"

#include <chrono>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <optional>

#include <fmt/format.h>

#include "report.hpp"
#include "shakedem/model/restitution_theory.hpp"
#include "shakedem/experiment/collision/collision.hpp"
#include "shakedem/io/sweep.hpp"
#include "shakedem/experiment/column/time_series.hpp"
#include "shakedem/base/atomic_file.hpp"
#include "shakedem/io/frames_csv.hpp"
#include "shakedem/geometry/drive.hpp"
#include "shakedem/io/gnuplot.hpp"
#include "shakedem/io/json.hpp"
#include "shakedem/io/run_summary.hpp"
#include "shakedem/io/vtk.hpp"

namespace shakedem::cli {

namespace {

PairCoefficients equal_pair(double radius, const Material& mat) {
  const double m = 4.0 / 3.0 * std::numbers::pi * radius * radius * radius * mat.density_kg_m3;
  return {hertz_prefactor(effective_modulus(mat, mat), 0.5 * radius), 0.5 * m};
}

void print_startup(const StartupReport& r, double dt) {
  fmt::print(stderr,
             "engine: {} + {}, {}; dt = {:g} s = {:.3g} x the shortest contact time ({:.3g} s at the typical "
             "speed {:g} m/s), restitution there {:.3f}\n",
             r.normal_law, r.tangential_law, r.integrator, dt, r.dt_over_contact_time, r.contact_time_s,
             r.typical_speed_m_s, r.restitution);
}

// From 0.3 mm (the abrupt start separates near 20 Hz) to 6 mm (a slow ramp near 6.4 Hz).
std::vector<double> default_amplitudes() { return {0.3e-3, 0.4e-3, 0.6e-3, 0.75e-3, 1e-3, 1.5e-3, 2e-3, 3e-3, 4e-3, 6e-3}; }

// The times of the paper's Fig. 7 snapshots [s].
std::vector<double> paper_snapshot_times() { return {0.0, 0.2, 0.35, 0.5}; }

// The column `reproduce` runs for the time-series figure and the snapshots:
// the paper's procedure (abrupt start) at a drive that fluidizes the top of a
// 20-ball column clearly (Gamma = 1.81), for the 0.5 s of the paper's Fig. 7.
struct IllustrativeRun {
  int balls = 20;
  double amplitude_m = 2e-3;
  double frequency_hz = 15.0;
  Protocol protocol = Protocol::paper;
  double duration_s = 0.5;
};

struct ColumnRun {
  RunSummary summary;
  SeriesSummary series;
};

// One driven column into DIR: scenario.toml, series.csv, frames.csv (the
// snapshots), run.json and, with vtk_interval_s > 0, column.pvd + column/.
ColumnRun run_column(const Scenario& s, double frequency_hz, const std::filesystem::path& dir,
                     const std::vector<double>& snapshots_s, double vtk_interval_s,
                     const std::atomic<bool>* interrupted) {
  const ProtocolRun pr = protocol_run(s.onset, s.amplitude_m, frequency_hz);
  make_output_dir(dir, "--out");
  write_file_atomically(dir / "scenario.toml", to_toml(s));
  std::string frames_text = std::string(kFramesCsvHeader) + "\n";
  int frame_count = 0;
  std::vector<FrameRequest> requests;
  if (!snapshots_s.empty())
    requests.push_back({snapshots_s, 0.0, [&](const Frame& f) { frames_text += frame_csv_rows(f, frame_count++); }});
  std::optional<VtkSeries> vtk;
  if (vtk_interval_s > 0) {
    vtk.emplace(dir, "column");
    requests.push_back({{}, vtk_interval_s, [&](const Frame& f) { vtk->add(f); }});
  }
  const auto t0 = std::chrono::steady_clock::now();
  ColumnRun out;
  out.series = write_time_series(s, pr.drive, s.onset.duration_s, dir / "series.csv", interrupted, requests);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!snapshots_s.empty()) write_file_atomically(dir / "frames.csv", frames_text);
  if (vtk) vtk->finish();
  RunSummary& r = out.summary;
  r.balls = s.model.column.balls;
  r.amplitude_m = s.amplitude_m;
  r.frequency_hz = frequency_hz;
  r.protocol = std::string(keyword(s.onset.protocol));
  r.duration_s = s.onset.duration_s;
  r.dt_s = s.model.sim.dt_s;
  r.gravity_m_s2 = s.model.sim.gravity_m_s2;
  r.gamma = drive_gamma(s.amplitude_m, frequency_hz, s.model.sim.gravity_m_s2);
  r.rows = out.series.rows;
  r.steps = out.series.steps;
  r.interrupted = out.series.interrupted;
  r.separation = out.series.first_separation;
  r.snapshot_frames = frame_count;
  r.vtk_frames = vtk ? vtk->frames() : 0;
  r.vtk_pvd = vtk ? "column.pvd" : "";
  r.wall_time_s = wall;
  r.date_utc = utc_now();
  r.version = SHAKEDEM_GIT_DESCRIBE;
  write_file_atomically(dir / "run.json", run_summary_json(r));
  return out;
}

// The figures and index.html of DIR; a missing or failing gnuplot says what is kept.
cli::FolderReport draw_or_explain(const std::filesystem::path& dir, const std::optional<std::filesystem::path>& exp,
                                  bool figures) {
  try {
    return draw_folder(dir, exp, figures);
  } catch (const ToolError& e) {
    throw ToolError(fmt::format("{}\nthe tables in {} are saved; redraw with `shakedem plot {}`", e.what(),
                                dir.string(), dir.string()));
  }
}

void print_figures(const cli::FolderReport& rep) {
  for (const Figure& f : rep.figures) fmt::print("figure {}.png, {}.svg: {}\n", f.name, f.name, f.title);
  fmt::print("report {}\n", rep.index.string());
}

}  // namespace

// The material as given by --young, --poisson, --density (messages name the options).
void validate_material_options(const Material& m) {
  require_positive("--young", m.young_pa, "Pa");
  if (!(m.poisson > -1.0 && m.poisson < 0.5))
    parameter_fail("--poisson", m.poisson, "", "must be in (-1, 0.5) for a stable isotropic solid");
  require_positive("--density", m.density_kg_m3, "kg/m^3");
}

void GrainOptions::add_to(CLI::App& cmd) {
  cmd.add_option("--radius", radius_m, "grain radius R [m]")->capture_default_str();
  cmd.add_option("--young", material.young_pa, "Young's modulus Y [Pa]")->capture_default_str();
  cmd.add_option("--poisson", material.poisson, "Poisson ratio nu [-]")->capture_default_str();
  cmd.add_option("--density", material.density_kg_m3, "density [kg/m^3]")->capture_default_str();
  cmd.add_option("--normal", contact.normal, "normal law: " + normal_law_keywords())->capture_default_str();
  cmd.add_option("--stiffness", contact.stiffness_n_m, "linear_dashpot stiffness k [N/m]")->capture_default_str();
  cmd.add_option("--law-restitution", contact.restitution, "linear_dashpot restitution e [-]")->capture_default_str();
  cmd.add_flag("--no-clamp", no_clamp, "let the normal force turn attractive at the end of a contact");
  cmd.add_option("--integrator", integrator, "gear5 or velocity_verlet")->capture_default_str();
  cmd.add_option("--gear-c0", gear_c0, "Gear corrector c0 [-] (19/90 default, 19/120 textbook)")
      ->capture_default_str();
  cmd.add_option("--dt", dt_s, "time step [s]; 0 = contact time / 2000")->capture_default_str();
}

void ScenarioOptions::add_to(CLI::App& cmd, bool with_balls_amplitude, bool with_search, bool with_protocol) {
  cmd.add_option("scenario", file, "scenario TOML file (default: the paper's Table 1; see `shakedem scenario`)");
  if (with_balls_amplitude) {
    o_balls = cmd.add_option("--balls", balls, "number of grains N in the column");
    o_amplitude = cmd.add_option("--amplitude", amplitude_m, "plate amplitude A [m]");
  }
  if (with_protocol) o_protocol = cmd.add_option("--protocol", protocol, "protocol: " + protocol_keywords());
  if (with_search) {
    o_fmin = cmd.add_option("--fmin", fmin_hz, "search range, low end [Hz] (default 6)");
    o_fmax = cmd.add_option("--fmax", fmax_hz, "search range, high end [Hz] (default 22)");
    o_tol = cmd.add_option("--tolerance", tolerance_hz, "bisection tolerance [Hz] (default 0.01)");
    o_chirp = cmd.add_option("--chirp-rate", chirp_rate_hz_s, "chirp protocol: frequency rise rate [Hz/s]");
  }
  o_ramp = cmd.add_option("--ramp-time", ramp_time_s, "envelope length T [s] (default 10 drive periods)");
  o_duration = cmd.add_option("--duration", duration_s, "run length, ramp included [s]");
  o_diss = cmd.add_option("--dissipation", dissipation_s, "dissipative constant A_d [s] (default 3e-6)");
  o_dt = cmd.add_option("--dt", dt_s, "time step [s] (default 1e-6)");
}

Scenario ScenarioOptions::load(bool column_range, bool bed) const {
  Scenario s = file.empty() ? (bed ? default_bed_scenario() : default_scenario()) : load_scenario(file);
  if (bed && !s.is_bed()) {
    s.experiment = kExperimentBed;
    use_experiment_defaults(s);
  } else if (!bed && s.is_bed()) {
    throw ParameterError(fmt::format("--scenario column: {} holds a bed ([experiment] kind = \"bed\"); drop "
                                     "--scenario or give a column scenario",
                                     file));
  }
  auto given = [](const CLI::Option* o) { return o && o->count() > 0; };
  if (given(o_balls)) {
    if (balls < 1) parameter_fail("--balls", balls, "", "must be an integer >= 1");
    s.model.column.balls = balls;
  }
  if (given(o_amplitude)) {
    require_positive("--amplitude", amplitude_m, "m");
    s.amplitude_m = amplitude_m;
  }
  if (given(o_protocol)) {
    try {
      s.onset.protocol = protocol_from(protocol);
    } catch (const ParameterError&) {
      keyword_fail("--protocol", protocol, "must be one of " + protocol_keywords());
    }
  }
  if (given(o_fmin) && column_range) require_positive("--fmin", fmin_hz, "Hz"), s.onset.fmin_hz = fmin_hz;
  if (given(o_fmax) && column_range) require_positive("--fmax", fmax_hz, "Hz"), s.onset.fmax_hz = fmax_hz;
  if (column_range && !(s.onset.fmin_hz < s.onset.fmax_hz))
    throw ParameterError(fmt::format("--fmin = {:g} Hz, --fmax = {:g} Hz: fmin must be < fmax", s.onset.fmin_hz,
                                     s.onset.fmax_hz));
  if (given(o_tol)) require_positive("--tolerance", tolerance_hz, "Hz"), s.onset.tolerance_hz = tolerance_hz;
  if (given(o_chirp)) require_positive("--chirp-rate", chirp_rate_hz_s, "Hz/s"), s.onset.chirp_rate_hz_s = chirp_rate_hz_s;
  if (given(o_ramp)) require_positive("--ramp-time", ramp_time_s, "s"), s.onset.ramp_time_s = ramp_time_s;
  if (given(o_duration)) {
    require_positive("--duration", duration_s, "s");
    (bed ? s.bed_run.duration_s : s.onset.duration_s) = duration_s;
  }
  if (given(o_diss)) {
    require_non_negative("--dissipation", dissipation_s, "s");
    s.model.sim.contact.dissipation_s = dissipation_s;
    s.restitution = 0.0;
  }
  if (given(o_dt)) require_positive("--dt", dt_s, "s"), s.model.sim.dt_s = dt_s, s.dt_given = true;
  finalize(s);
  if (bed) return s;
  // dt against the contact time now, so that nothing is written for a bad dt.
  try {
    (void)check_column(s.model);
  } catch (const ParameterError& e) {
    throw ParameterError(std::string(given(o_dt) ? "--dt: " : "integrator.dt_s: ") + e.what());
  }
  return s;
}

void BedOptions::add_to(CLI::App& cmd, bool with_search) {
  cmd.add_option("--scenario", scenario, "column (the paper's) or bed (a box of grains on a vibrating floor)")
      ->capture_default_str();
  o_dimension = cmd.add_option("--dimension", dimension, "bed: 2 (discs) or 3 (spheres) (default 2)");
  o_grains = cmd.add_option("--grains", grains, "bed: number of grains N (default 100)");
  o_radius = cmd.add_option("--radius", radius_m, "bed: grain radius R [m] (default 0.005)");
  o_radius_max = cmd.add_option("--radius-max", radius_max_m,
                                "bed: largest radius [m], radii uniform in [R, this] (default R: monodisperse)");
  o_width = cmd.add_option("--width", width_m, "bed: box width W along x (and y in 3D) [m] (default 0.1)");
  o_seed = cmd.add_option("--seed", seed, "bed: seed of the random fill (default 1)");
  cmd.add_option("--cache-dir", cache_dir, "bed: folder of the settled beds")->capture_default_str();
  o_threads = cmd.add_option("--threads", threads, "bed: OpenMP threads (0 all cores; results do not depend on it)");
  o_settle_energy = cmd.add_option("--settle-energy", settle_energy,
                                   "bed: settled when the translational kinetic energy per grain < this x m g R (default 1e-9)");
  o_settle_max = cmd.add_option("--settle-max-time", settle_max_time_s,
                                "bed: give up settling after this simulated time [s] (default 10)");
  o_compaction_periods = cmd.add_option(
      "--compaction-periods", compaction_periods,
      "bed: after settling, the floor wiggles this many periods, then the bed settles again (default 20; 0: none)");
  o_compaction_gamma = cmd.add_option("--compaction-gamma", compaction_gamma,
                                      "bed: the compaction's Gamma = A w^2 / g (default 2)");
  o_compaction_amplitude = cmd.add_option("--compaction-amplitude", compaction_amplitude_m,
                                          "bed: the compaction's amplitude A [m] (default 0.001)");
  o_ramp_periods = cmd.add_option("--ramp-periods", ramp_periods, "bed: envelope length [drive periods] (default 3)");
  if (with_search) {
    o_scan = cmd.add_option("--scan-step", scan_step_hz, "bed: upward scan step [Hz] (default 2)");
    o_airborne = cmd.add_option("--airborne-threshold", airborne_threshold,
                                "bed: fluidized when the top layer's airborne fraction of a period exceeds this "
                                "(default 0.05)");
    o_observe = cmd.add_option("--observe-periods", observe_periods,
                               "bed: full-amplitude periods observed after the envelope (default 5)");
    o_out = cmd.add_option("--out", out_dir,
                           "bed: also write DIR/bed_onset.csv (the runs), DIR/rigid_bed.csv and the figure "
                           "DIR/bed_onset.png");
  }
}

void BedOptions::resolve(const ScenarioOptions& so) {
  if (scenario.empty()) scenario = so.file.empty() ? kExperimentColumn : load_scenario(so.file).experiment;
}

void BedOptions::validate(const ScenarioOptions& so, const CLI::Option* column_only) const {
  if (scenario != "column" && scenario != "bed") keyword_fail("--scenario", scenario, "must be one of column, bed");
  if (bed()) {
    const std::pair<const CLI::Option*, const char*> column_options[] = {
        {so.o_balls, "the bed's size is --grains"},
        {so.o_protocol, "the bed is always ramped up, then observed"},
        {so.o_chirp, "the bed is not chirped"},
        {so.o_ramp, "the bed's envelope is --ramp-periods"},
        {column_only, "the bed writes bed.csv, its figure bed_periods.png and, with --vtk, ParaView frames"}};
    for (const auto& [o, hint] : column_options)
      if (o && o->count() > 0)
        throw ParameterError(fmt::format("{}: only with --scenario column ({})", o->get_name(), hint));
    return;
  }
  for (const CLI::Option* o : {o_dimension, o_grains, o_radius, o_radius_max, o_width, o_seed, o_threads, o_scan,
                               o_airborne, o_ramp_periods, o_observe, o_settle_energy, o_settle_max,
                               o_compaction_periods, o_compaction_gamma, o_compaction_amplitude, o_out})
    if (o && o->count() > 0)
      throw ParameterError(fmt::format("{}: only with --scenario bed", o->get_name()));
}

BedModel BedOptions::model(const Scenario& s, const ScenarioOptions& /*so*/) const {
  auto given = [](const CLI::Option* o) { return o && o->count() > 0; };
  BedModel m = default_bed_model();
  m.bed = s.bed;
  m.bed.material = s.model.column.material;
  m.sim = s.model.sim;
  if (given(o_dimension)) m.bed.dimension = dimension;
  if (given(o_grains)) m.bed.grains = grains;
  if (given(o_grains) && grains < 1) parameter_fail("--grains", grains, "", "must be an integer >= 1");
  if (given(o_radius)) require_positive("--radius", radius_m, "m"), m.bed.radius_m = radius_m;
  if (given(o_radius_max)) m.bed.radius_max_m = radius_max_m;
  else if (given(o_radius)) m.bed.radius_max_m = m.bed.radius_m;  // --radius alone: monodisperse
  if (m.bed.radius_max_m < m.bed.radius_m)
    parameter_fail("--radius-max", m.bed.radius_max_m, "m",
                   fmt::format("must be >= --radius = {:g} m", m.bed.radius_m));
  if (given(o_width)) m.bed.width_m = width_m;
  if (given(o_width) && !(width_m > 2.0 * m.bed.radius_max_m))
    parameter_fail("--width", width_m, "m",
                   fmt::format("must be > one grain diameter {:g} m", 2.0 * m.bed.radius_max_m));
  if (given(o_seed)) m.bed.seed = seed;
  if (given(o_settle_energy)) require_positive("--settle-energy", settle_energy, ""), m.bed.settle_energy_fraction = settle_energy;
  if (given(o_settle_max)) require_positive("--settle-max-time", settle_max_time_s, "s"), m.bed.settle_max_time_s = settle_max_time_s;
  if (given(o_compaction_periods)) {
    if (compaction_periods < 0)
      parameter_fail("--compaction-periods", compaction_periods, "", "must be an integer >= 0 (0: no compaction)");
    m.bed.compaction_periods = compaction_periods;
  }
  if (given(o_compaction_gamma))
    require_positive("--compaction-gamma", compaction_gamma, ""), m.bed.compaction_gamma = compaction_gamma;
  if (given(o_compaction_amplitude))
    require_positive("--compaction-amplitude", compaction_amplitude_m, "m"),
        m.bed.compaction_amplitude_m = compaction_amplitude_m;
  if (given(o_threads)) {
    if (threads < 0) parameter_fail("--threads", threads, "", "must be an integer >= 0 (0: all cores)");
    m.sim.threads = threads;
  }
  m.cache_dir = cache_dir;
  try {
    shakedem::validate(m.bed);
  } catch (const ParameterError& e) {
    throw ParameterError(std::string("--scenario bed: ") + e.what());
  }
  return m;
}

BedOnsetOptions BedOptions::onset(const Scenario& s, const ScenarioOptions& so) const {
  auto given = [](const CLI::Option* o) { return o && o->count() > 0; };
  BedOnsetOptions o = s.bed_onset;
  if (given(so.o_fmin)) o.fmin_hz = so.fmin_hz;
  if (given(so.o_fmax)) o.fmax_hz = so.fmax_hz;
  if (given(so.o_tol)) o.tolerance_hz = so.tolerance_hz;
  if (given(o_scan)) o.scan_step_hz = scan_step_hz;
  if (given(o_airborne)) o.airborne_threshold = airborne_threshold;
  if (given(o_ramp_periods)) require_positive("--ramp-periods", ramp_periods, "periods"), o.ramp_periods = ramp_periods;
  if (given(o_observe)) require_positive("--observe-periods", observe_periods, "periods"), o.observe_periods = observe_periods;
  o.validate();
  return o;
}

Commands::Commands(CLI::App& app, const std::atomic<bool>& interrupted) : interrupted_(interrupted) {
  collide_ = app.add_subcommand("collide", "head-on collision of two equal grains: restitution, contact time");
  collide_->add_option("--speed", collide_speed_, "impact speed v [m/s]")->capture_default_str();
  collide_->add_option("--dissipation", collide_opts_.contact.dissipation_s, "dissipative constant A_d [s]")
      ->capture_default_str();
  collide_->add_flag("--json", collide_json_, "print one JSON object");
  collide_opts_.add_to(*collide_);

  calibrate_ = app.add_subcommand("calibrate", "the A_d [s] that gives a restitution at an impact speed");
  calibrate_->add_option("--restitution", cal_restitution_, "target restitution e [-], in (0, 1]")->required();
  calibrate_->add_option("--speed", cal_speed_, "impact speed v [m/s]")->required();
  calibrate_->add_flag("--json", cal_json_, "print one JSON object");
  cal_opts_.add_to(*calibrate_);

  onset_ = app.add_subcommand("onset", "critical frequency at which the top grain of a vibrated column separates");
  onset_sc_.add_to(*onset_, true, true);
  onset_->add_flag("--json", onset_json_, "print one JSON object");
  onset_bed_.add_to(*onset_, true);

  run_ = app.add_subcommand("run", "one driven column as a time series (DIR/series.csv)");
  run_sc_.add_to(*run_, true, false);
  o_run_frequency_ = run_->add_option("--frequency", run_frequency_hz_,
                                      "drive frequency f [Hz] (chirp: start frequency); a column needs it, a bed "
                                      "takes [bed_run] frequency_hz without it");
  run_->add_option("--out", run_out_, "output folder DIR")->required();
  run_sc_.o_duration->description("run length, ramp included [s] (a column needs it; a bed takes [bed_run] duration_s without it)");
  o_run_snapshots_ = run_->add_option("--snapshots", run_snapshots_,
                                      "times [s] of the column snapshots (DIR/frames.csv, snapshots.png), comma "
                                      "separated (default 0,0.2,0.35,0.5 as the paper's Fig. 7, those within "
                                      "--duration)")
                         ->delimiter(',');
  run_->add_flag("--vtk", run_vtk_, "also write a ParaView time series: DIR/column.pvd and DIR/column/*.vtp");
  run_->add_option("--vtk-interval", run_vtk_interval_s_, "time between ParaView frames [s]")->capture_default_str();
  run_bed_.add_to(*run_, false);
  run_->add_flag("--no-figures", run_no_figures_, "do not draw the figures (gnuplot)");

  sweep_ = app.add_subcommand("sweep", "onsets over column sizes x amplitudes x protocols, in parallel");
  sweep_sc_.add_to(*sweep_, false, true, false);
  sweep_->add_option("--balls", sweep_balls_, "column sizes N, comma separated")
      ->delimiter(',')
      ->allow_extra_args(false)
      ->capture_default_str();
  sweep_->add_option("--amplitudes", sweep_amplitudes_, "plate amplitudes A [m], comma separated")
      ->delimiter(',')
      ->allow_extra_args(false)
      ->required();
  sweep_->add_option("--protocols", sweep_protocols_, "protocols, comma separated: " + protocol_keywords())
      ->delimiter(',')
      ->allow_extra_args(false)
      ->capture_default_str();
  sweep_->add_option("--out", sweep_out_, "output folder DIR (onset.csv, onset.json)")->required();
  sweep_->add_option("--jobs", sweep_jobs_, "worker threads (default: all cores)");

  reproduce_ = app.add_subcommand("reproduce", "the paper's result: onsets for N = 2 and 20 over amplitudes, "
                                               "protocols ramp, paper and chirp, with a report");
  reproduce_sc_.add_to(*reproduce_, false, false, false);
  reproduce_->add_option("--out", reproduce_out_, "output folder DIR")->capture_default_str();
  reproduce_->add_option("--jobs", reproduce_jobs_, "worker threads (default: all cores)");
  reproduce_->add_option("--experiment", reproduce_experiment_,
                         "measured onsets to overlay (CSV: balls, frequency_hz, critical_acceleration_m_s2[, "
                         "uncertainty_m_s2]; docs/experiment-data.md)");
  reproduce_->add_flag("--no-figures", reproduce_no_figures_, "do not draw the figures (gnuplot)");

  plot_ = app.add_subcommand("plot", "redraw the figures and DIR/index.html from the tables in DIR (written by "
                                     "reproduce, sweep or run), without simulating");
  plot_->add_option("DIR", plot_dir_, "folder with onset.csv, or series.csv and run.json (also in DIR/run)")
      ->required();
  plot_->add_option("--experiment", plot_experiment_,
                    "measured onsets to overlay (CSV: balls, frequency_hz, critical_acceleration_m_s2[, "
                    "uncertainty_m_s2]); copied to DIR/experiment.csv. Without it DIR/experiment.csv is used if "
                    "present");

  scenario_ = app.add_subcommand("scenario", "print an experiment's built-in default scenario as TOML");
  scenario_->add_option("experiment", scenario_kind_, "column (the paper's Table 1, the default) or bed")
      ->capture_default_str();
}

int Commands::run() {
  if (*collide_) return collide();
  if (*calibrate_) return calibrate();
  if (*onset_) return onset();
  if (*run_) return run_series();
  if (*sweep_) return sweep();
  if (*reproduce_) return reproduce();
  if (*plot_) return plot();
  if (*scenario_) return scenario();
  return 2;
}

int Commands::scenario() {
  fmt::print("{}", to_toml(default_scenario_of(scenario_kind_)));
  return 0;
}

int Commands::collide() {
  GrainOptions& g = collide_opts_;
  require_positive("--speed", collide_speed_, "m/s");
  require_positive("--radius", g.radius_m, "m");
  validate_material_options(g.material);
  CollisionSpec spec;
  spec.speed_m_s = collide_speed_;
  spec.radius_m = g.radius_m;
  spec.material = g.material;
  spec.contact = g.contact;
  spec.contact.clamp_attractive = !g.no_clamp;
  spec.integrator = g.integrator;
  spec.gear_c0 = g.gear_c0;
  spec.dt_s = g.dt_s;
  const CollisionResult r = simulate_collision(spec);
  const bool hertz = g.contact.normal == HertzBrilliantov::keyword;
  const PairCoefficients pc = equal_pair(g.radius_m, g.material);
  const double v = collide_speed_;
  CollisionOutcome th{};
  if (hertz) th = hertz_brilliantov_collision(pc.rho, pc.m_eff, g.contact.dissipation_s, v, !g.no_clamp);
  if (collide_json_) {
    json::Object o;
    o.num("restitution", r.restitution)
        .num("contact_time_s", r.contact_time_s)
        .num("max_overlap_m", r.max_overlap_m)
        .num("speed_m_s", v)
        .num("dt_s", r.dt_s)
        .str("normal", g.contact.normal)
        .boolean("clamp_attractive", !g.no_clamp);
    if (hertz)
      o.num("damping_parameter_a", viscoelastic_damping_parameter(g.contact.dissipation_s, pc.rho, pc.m_eff, v))
          .num("theory_restitution", th.restitution)
          .num("theory_contact_time_s", th.contact_time)
          .num("theory_max_overlap_m", th.max_overlap);
    fmt::print("{}\n", o.str());
    return 0;
  }
  fmt::print("head-on collision of two grains, R = {:g} m, v = {:g} m/s, normal law {} ({}), dt = {:.3g} s\n",
             g.radius_m, v, g.contact.normal, g.no_clamp ? "unclamped" : "clamped", r.dt_s);
  fmt::print("  restitution      {:.6f}\n  contact time     {:.6g} s\n  max overlap      {:.6g} m\n", r.restitution,
             r.contact_time_s, r.max_overlap_m);
  if (hertz) {
    fmt::print("theory (scaled equation, a = A_d (rho/m_eff)^(2/5) v^(1/5) = {:.5g}):\n",
               viscoelastic_damping_parameter(g.contact.dissipation_s, pc.rho, pc.m_eff, v));
    fmt::print("  restitution      {:.6f}\n  contact time     {:.6g} s\n  max overlap      {:.6g} m\n", th.restitution,
               th.contact_time, th.max_overlap);
  }
  return 0;
}

int Commands::calibrate() {
  GrainOptions& g = cal_opts_;
  require_positive("--speed", cal_speed_, "m/s");
  if (!(cal_restitution_ > 0.0 && cal_restitution_ <= 1.0))
    parameter_fail("--restitution", cal_restitution_, "", "must be in (0, 1]");
  require_positive("--radius", g.radius_m, "m");
  validate_material_options(g.material);
  const PairCoefficients pc = equal_pair(g.radius_m, g.material);
  const double a_d = dissipation_for_restitution(cal_restitution_, pc.rho, pc.m_eff, cal_speed_, !g.no_clamp);
  CollisionSpec spec;
  spec.speed_m_s = cal_speed_;
  spec.radius_m = g.radius_m;
  spec.material = g.material;
  spec.contact.normal = HertzBrilliantov::keyword;
  spec.contact.dissipation_s = a_d;
  spec.contact.clamp_attractive = !g.no_clamp;
  spec.integrator = g.integrator;
  spec.gear_c0 = g.gear_c0;
  spec.dt_s = g.dt_s;
  const CollisionResult check = simulate_collision(spec);
  if (cal_json_) {
    json::Object o;
    o.num("dissipation_s", a_d)
        .num("restitution", cal_restitution_)
        .num("speed_m_s", cal_speed_)
        .num("damping_parameter_a", viscoelastic_damping_parameter(a_d, pc.rho, pc.m_eff, cal_speed_))
        .num("simulated_restitution", check.restitution);
    fmt::print("{}\n", o.str());
    return 0;
  }
  fmt::print("A_d = {:.6g} s gives restitution {:g} at {:g} m/s (R = {:g} m, {})\n", a_d, cal_restitution_, cal_speed_,
             g.radius_m, g.no_clamp ? "unclamped" : "clamped");
  fmt::print("check by simulation: restitution {:.6f}, contact time {:.4g} s\n", check.restitution,
             check.contact_time_s);
  return 0;
}

int Commands::onset() {
  onset_bed_.resolve(onset_sc_);
  onset_bed_.validate(onset_sc_);
  Scenario s = onset_sc_.load(!onset_bed_.bed(), onset_bed_.bed());
  if (onset_bed_.bed()) return onset_bed(s);
  check_search_duration(s.onset);
  s.onset.cancel = &interrupted_;
  const StartupReport rep = check_column(s.model);
  if (!onset_json_) print_startup(rep, s.model.sim.dt_s);
  const auto t0 = std::chrono::steady_clock::now();
  const OnsetResult r = find_onset(s.model, s.amplitude_m, s.onset);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (onset_json_) {
    fmt::print("{}\n", onset_row_json({r, wall}));
    return 0;
  }
  fmt::print("column of N = {} grains, A = {:g} m, protocol {}, range {:g}-{:g} Hz\n", r.balls, r.amplitude_m,
             keyword(r.protocol), s.onset.fmin_hz, s.onset.fmax_hz);
  if (r.detached) {
    fmt::print("  critical frequency     {:.4f} Hz (no separation at {:.4f} Hz)\n", r.critical_frequency_hz,
               r.bracket_low_hz);
    fmt::print("  critical acceleration  {:.4f} m/s^2 (A w^2)\n  Gamma = A w^2 / g      {:.5f}\n",
               r.critical_acceleration_m_s2, r.gamma);
    fmt::print("  separation at t = {:.6f} s, drive phase {:.3f} rad, plate acceleration {:.4f} m/s^2\n",
               r.at_onset.time_s, r.at_onset.phase_rad, r.at_onset.plate_acceleration_m_s2);
    fmt::print("  top contact force first zero at t = {:.6f} s\n", r.at_onset.force_zero_time_s);
  } else {
    fmt::print("  no onset found in range\n");
  }
  if (!r.note.empty()) fmt::print("  note: {}\n", r.note);
  fmt::print("  {} runs, {} steps, {:.2f} s\n", r.runs, r.steps, wall);
  return 0;
}

int Commands::run_series() {
  run_bed_.resolve(run_sc_);
  run_bed_.validate(run_sc_, o_run_snapshots_);
  Scenario s = run_sc_.load(true, run_bed_.bed());
  if (run_bed_.bed()) return run_bed_series(s);
  if (o_run_frequency_->count() == 0)
    throw ParameterError("--frequency: required for a column run (the drive frequency f [Hz], > 0)");
  if (run_sc_.o_duration->count() == 0)
    throw ParameterError("--duration: required for a column run (the run length [s], > 0)");
  require_positive("--frequency", run_frequency_hz_, "Hz");
  const double duration = s.onset.duration_s;
  std::vector<double> snapshots;
  if (o_run_snapshots_->count() > 0) {
    for (double t : run_snapshots_)
      if (!(t >= 0.0 && t <= duration))
        parameter_fail("--snapshots", t, "s", fmt::format("each must be in [0, --duration = {:g} s]", duration));
    snapshots = run_snapshots_;
  } else {
    for (double t : paper_snapshot_times())
      if (t <= duration) snapshots.push_back(t);
  }
  if (run_vtk_) {
    require_positive("--vtk-interval", run_vtk_interval_s_, "s");
    if (run_vtk_interval_s_ < s.model.sim.dt_s)
      parameter_fail("--vtk-interval", run_vtk_interval_s_, "s",
                     fmt::format("must be >= the time step dt = {:g} s", s.model.sim.dt_s));
  }
  const std::filesystem::path dir(run_out_);
  const ColumnRun run =
      run_column(s, run_frequency_hz_, dir, snapshots, run_vtk_ ? run_vtk_interval_s_ : 0.0, &interrupted_);
  const SeriesSummary& sum = run.series;
  print_startup(sum.report, s.model.sim.dt_s);
  fmt::print("{} rows to {}\n", sum.rows, (dir / "series.csv").string());
  if (run.summary.snapshot_frames > 0)
    fmt::print("{} snapshots to {}\n", run.summary.snapshot_frames, (dir / "frames.csv").string());
  if (run.summary.vtk_frames > 0)
    fmt::print("{} ParaView frames to {}\n", run.summary.vtk_frames, (dir / run.summary.vtk_pvd).string());
  if (sum.first_separation.detached)
    fmt::print("top grain first separated at t = {:.6f} s (phase {:.3f} rad, plate acceleration {:.4f} m/s^2)\n",
               sum.first_separation.time_s, sum.first_separation.phase_rad,
               sum.first_separation.plate_acceleration_m_s2);
  else
    fmt::print("top grain never separated\n");
  if (sum.interrupted) {
    fmt::print(stderr, "shakedem: interrupted; the rows up to then are kept\n");
    return 130;
  }
  print_figures(draw_or_explain(dir, std::nullopt, !run_no_figures_));
  return 0;
}

namespace {

// Settles the bed or loads it, saying which (stderr).
SettledBed settled_bed_logged(const BedModel& m) {
  const auto t0 = std::chrono::steady_clock::now();
  SettledBed b = settle_bed(m);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double r = m.bed.radius_m;
  const double mgr = 4.0 / 3.0 * std::numbers::pi * r * r * r * m.bed.material.density_kg_m3 * m.sim.gravity_m_s2 * r;
  fmt::print(stderr,
             "bed: {}D, {} grains, R = {:g}-{:g} m, W = {:g} m: {} {} (settled in {:.4g} s simulated, kinetic energy "
             "per grain {:.3g} m g R; {:.2f} s wall); z_cm = {:.6g} m, packing fraction {:.4f}\n",
             m.bed.dimension, m.bed.grains, m.bed.radius_m, m.bed.radius_max_m, m.bed.width_m,
             b.from_cache ? "loaded" : "settled and saved", b.cache_file.string(), b.settle_time_s,
             b.kinetic_energy_per_grain_j / mgr, wall, centre_of_mass_height(b), packing_fraction(b, m.bed.width_m));
  return b;
}

// The figures `draw()` returns, each printed to `out`; a missing or failing
// gnuplot (exit 4) says that `tables` (one file, or several) in DIR are kept
// and which script of DIR/plots/ draws them.
template <class Draw>
void draw_bed_figures_or_explain(const std::filesystem::path& dir, std::FILE* out, const std::string& tables,
                                 bool several, const std::string& script, Draw&& draw) {
  try {
    for (const Figure& f : draw())
      fmt::print(out, "figure {}.png, {}.svg: {}\n", (dir / f.name).string(), (dir / f.name).string(), f.title);
  } catch (const ToolError& e) {
    throw ToolError(fmt::format("{}\n{} in {} {} saved; draw {} with gnuplot -c plots/{} there", e.what(), tables,
                                dir.string(), several ? "are" : "is", several ? "them" : "it", script));
  }
}

// onset --scenario bed --out DIR: the runs, the rigid body's curve over their
// Gamma and the figure; a missing gnuplot keeps the tables (exit 4).
void write_bed_onset_folder(const std::filesystem::path& dir, const BedModel& m, const BedOnsetResult& r,
                            const BedOnsetOptions& o) {
  const double g = m.sim.gravity_m_s2;
  write_file_atomically(dir / "bed_onset.csv", bed_onset_csv(r, g));
  if (r.runs.empty()) return;
  double lo = 3.0, hi = 0.0;
  for (const BedOnsetRun& run : r.runs) {
    const double gamma = std::clamp(drive_gamma(r.amplitude_m, run.frequency_hz, g), 0.0, 3.0);
    lo = std::min(lo, gamma), hi = std::max(hi, gamma);
  }
  if (hi - lo < 1e-3) lo = std::max(0.0, lo - 0.05), hi = std::min(3.0, hi + 0.05);
  write_file_atomically(dir / "rigid_bed.csv", rigid_bed_csv(lo, hi, 400));
  fmt::print(stderr, "wrote {} and {}\n", (dir / "bed_onset.csv").string(), (dir / "rigid_bed.csv").string());
  draw_bed_figures_or_explain(dir, stderr, "bed_onset.csv and rigid_bed.csv", true, "bed_onset.gp", [&] {
    return draw_bed_onset_figures(dir, m.bed.grains, m.bed.dimension, r.amplitude_m, o.airborne_threshold,
                                  r.found ? r.gamma : kNaN,
                                  r.found ? drive_gamma(r.amplitude_m, r.bracket_low_hz, g) : kNaN);
  });
}
}  // namespace

// The scenario a bed command used: the file's, with the command line's overrides.
static Scenario bed_scenario_used(const Scenario& s, const BedModel& m, const BedOnsetOptions& o) {
  Scenario used = s;
  used.experiment = kExperimentBed;
  used.bed = m.bed;
  used.model.column.material = m.bed.material;
  used.model.sim = m.sim;
  used.dt_given = true;
  used.bed_onset = o;
  used.bed_onset.cancel = nullptr;
  used.restitution = 0.0;  // already converted into contact.dissipation_s
  return used;
}

int Commands::onset_bed(const Scenario& s) {
  const BedModel m = onset_bed_.model(s, onset_sc_);
  BedOnsetOptions o = onset_bed_.onset(s, onset_sc_);
  o.cancel = &interrupted_;
  const bool out = onset_bed_.o_out && onset_bed_.o_out->count() > 0;
  const std::filesystem::path dir(onset_bed_.out_dir);
  if (out) make_output_dir(dir, "--out");  // before the search: a bad folder fails at once
  if (out) write_file_atomically(dir / "scenario.toml", to_toml(bed_scenario_used(s, m, o)));
  const SettledBed b = settled_bed_logged(m);
  const auto t0 = std::chrono::steady_clock::now();
  const BedOnsetResult r = find_bed_onset(m, b, s.amplitude_m, o);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (onset_json_) {
    std::vector<std::string> runs;
    for (const BedOnsetRun& run : r.runs) {
      json::Object jr;
      jr.num("frequency_hz", run.frequency_hz)
          .boolean("fluidized", run.fluidized)
          .num("max_airborne_fraction", run.max_airborne_fraction)
          .num("max_expansion_m", run.max_expansion_m)
          .num("max_granular_temperature_m2_s2", run.max_temperature_m2_s2);
      runs.push_back(jr.str());
    }
    json::Object j;
    j.str("scenario", "bed")
        .integer("dimension", m.bed.dimension)
        .integer("grains", m.bed.grains)
        .num("amplitude_m", r.amplitude_m)
        .boolean("found", r.found)
        .num("critical_frequency_hz", r.critical_frequency_hz)
        .num("bracket_low_hz", r.bracket_low_hz)
        .num("gamma", r.gamma)
        .num("airborne_threshold", o.airborne_threshold)
        .integer("steps", r.steps)
        .num("wall_time_s", wall)
        .str("note", r.note)
        .raw("runs", json::array(runs));
    fmt::print("{}\n", j.str());
    if (out) write_bed_onset_folder(dir, m, r, o);  // after the answer: a missing gnuplot cannot hide it
    return 0;
  }
  fmt::print("bed of N = {} grains ({}D), A = {:g} m, range {:g}-{:g} Hz: surface-fluidization onset\n", m.bed.grains,
             m.bed.dimension, r.amplitude_m, o.fmin_hz, o.fmax_hz);
  for (const BedOnsetRun& run : r.runs)
    fmt::print("  f = {:8.4f} Hz  Gamma = {:.4f}  {}  airborne fraction max {:.3f}, expansion max {:.3g} m, T max "
               "{:.3g} m^2/s^2\n",
               run.frequency_hz, drive_gamma(s.amplitude_m, run.frequency_hz, m.sim.gravity_m_s2),
               run.fluidized ? "fluidized" : "at rest   ", run.max_airborne_fraction, run.max_expansion_m,
               run.max_temperature_m2_s2);
  if (r.found) {
    if (std::isnan(r.bracket_low_hz)) fmt::print("  onset frequency        <= {:.4f} Hz\n", r.critical_frequency_hz);
    else
      fmt::print("  onset frequency        {:.4f} Hz (not fluidized at {:.4f} Hz)\n", r.critical_frequency_hz,
                 r.bracket_low_hz);
    fmt::print("  Gamma = A w^2 / g      {:.5f}\n", r.gamma);
  } else {
    fmt::print("  no onset found in range\n");
  }
  if (!r.note.empty()) fmt::print("  note: {}\n", r.note);
  fmt::print("  {} runs, {} steps, {:.2f} s\n", r.runs.size(), r.steps, wall);
  if (out) write_bed_onset_folder(dir, m, r, o);
  return 0;
}

int Commands::run_bed_series(const Scenario& s) {
  const BedModel m = run_bed_.model(s, run_sc_);
  const double f = o_run_frequency_->count() > 0 ? run_frequency_hz_ : s.bed_run.frequency_hz;
  require_positive(o_run_frequency_->count() > 0 ? "--frequency" : "bed_run.frequency_hz", f, "Hz");
  if (run_vtk_) {
    require_positive("--vtk-interval", run_vtk_interval_s_, "s");
    if (run_vtk_interval_s_ < m.sim.dt_s)
      parameter_fail("--vtk-interval", run_vtk_interval_s_, "s",
                     fmt::format("must be >= the time step dt = {:g} s", m.sim.dt_s));
  }
  BedOnsetOptions o = s.bed_onset;
  if (run_bed_.o_ramp_periods && run_bed_.o_ramp_periods->count() > 0) {
    require_positive("--ramp-periods", run_bed_.ramp_periods, "periods");
    o.ramp_periods = run_bed_.ramp_periods;
  }
  const double duration = s.bed_run.duration_s;
  const ProtocolRun pr = bed_protocol_run(o, s.amplitude_m, f);
  const std::filesystem::path dir(run_out_);
  make_output_dir(dir, "--out");
  // Everything this run uses, rereadable: `shakedem run DIR/scenario.toml --out DIR2` runs it again.
  Scenario used = bed_scenario_used(s, m, o);
  used.bed_run.frequency_hz = f;
  write_file_atomically(dir / "scenario.toml", to_toml(used));
  const SettledBed b = settled_bed_logged(m);
  std::optional<VtkSeries> vtk;
  BedRunOptions ro;
  ro.cancel = &interrupted_;
  if (run_vtk_) {
    vtk.emplace(dir, "bed");
    ro.frame_every_s = run_vtk_interval_s_;
    ro.frame_sink = [&](const Frame& f) { vtk->add(f); };
  }
  const auto t0 = std::chrono::steady_clock::now();
  const BedRunResult r = write_bed_series(m, b, pr.drive, duration, dir / "bed.csv", ro);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (vtk) vtk->finish();
  print_startup(r.report, m.sim.dt_s);
  const double gamma = drive_gamma(s.amplitude_m, f, m.sim.gravity_m_s2);
  fmt::print("bed driven at f = {:g} Hz, A = {:g} m (Gamma = {:.4f}, envelope {:g} periods), {:g} s: {} periods to "
             "{} ({} steps, {:.2f} s)\n",
             f, s.amplitude_m, gamma, o.ramp_periods,
             duration, r.periods.size(), (dir / "bed.csv").string(), r.steps, wall);
  fmt::print("top layer: {} grains; settled z_cm = {:.6g} m\n", r.top_layer_grains, r.settled_com_height_m);
  if (vtk) fmt::print("{} ParaView frames to {}\n", vtk->frames(), vtk->pvd_path().string());
  json::Object info;
  info.str("command", "run")
      .str("experiment", "bed")
      .str("version", SHAKEDEM_GIT_DESCRIBE)
      .integer("dimension", m.bed.dimension)
      .integer("grains", m.bed.grains)
      .num("frequency_hz", f)
      .num("amplitude_m", s.amplitude_m)
      .num("gamma", gamma)
      .num("duration_s", duration)
      .num("dt_s", m.sim.dt_s)
      .integer("periods", static_cast<std::int64_t>(r.periods.size()))
      .integer("steps", r.steps)
      .boolean("interrupted", r.interrupted)
      .num("wall_time_s", wall)
      .num("settled_com_height_m", r.settled_com_height_m)
      .integer("top_layer_grains", static_cast<std::int64_t>(r.top_layer_grains))
      .str("settled_bed", b.cache_file.string())
      .str("scenario", "scenario.toml")
      .str("table", "bed.csv");
  write_file_atomically(dir / "run.json", info.str() + "\n");
  if (r.interrupted) {
    fmt::print(stderr, "shakedem: interrupted; the periods up to then are kept\n");
    return 130;
  }
  if (!run_no_figures_ && !r.periods.empty())
    draw_bed_figures_or_explain(dir, stdout, "bed.csv", false, "bed.gp", [&] {
      return draw_bed_figures(dir, m.bed.grains, s.amplitude_m, f, gamma);
    });
  return 0;
}

namespace {
SweepOutcome sweep_with_progress(const Scenario& s, const SweepPlan& plan, const std::atomic<bool>& interrupted) {
  return run_sweep(s, plan, interrupted, [](int done, int total, const OnsetRow& row) {
    const OnsetResult& r = row.result;
    if (r.detached)
      fmt::print(stderr, "[{}/{}] N = {}, A = {:g} mm, {}: f_c = {:.3f} Hz, Gamma_c = {:.4f} ({} runs, {:.1f} s)\n",
                 done, total, r.balls, r.amplitude_m * 1e3, keyword(r.protocol), r.critical_frequency_hz, r.gamma,
                 r.runs, row.wall_time_s);
    else
      fmt::print(stderr, "[{}/{}] N = {}, A = {:g} mm, {}: no onset in range ({:.1f} s) {}\n", done, total, r.balls,
                 r.amplitude_m * 1e3, keyword(r.protocol), row.wall_time_s, r.note);
  });
}

std::vector<Protocol> protocols_from(const std::vector<std::string>& names) {
  std::vector<Protocol> out;
  for (const auto& p : names) {
    try {
      out.push_back(protocol_from(p));
    } catch (const ParameterError&) {
      keyword_fail("--protocols", p, "each must be one of " + protocol_keywords());
    }
  }
  return out;
}
}  // namespace

int Commands::sweep() {
  Scenario s = sweep_sc_.load();
  check_search_duration(s.onset);  // before anything is written
  SweepPlan plan;
  for (int n : sweep_balls_)
    if (n < 1) parameter_fail("--balls", n, "", "each must be an integer >= 1");
  for (double a : sweep_amplitudes_) require_positive("--amplitudes", a, "m");
  if (sweep_jobs_ < 0) parameter_fail("--jobs", sweep_jobs_, "", "must be >= 1 (or 0 for all cores)");
  plan.balls = sweep_balls_;
  plan.amplitudes_m = sweep_amplitudes_;
  plan.protocols = protocols_from(sweep_protocols_);
  plan.jobs = sweep_jobs_;
  plan.out = sweep_out_;
  const SweepOutcome out = sweep_with_progress(s, plan, interrupted_);
  fmt::print("{} points ({} computed, {} reused) in {:.1f} s -> {}\n", out.rows.size(), out.computed, out.reused,
             out.wall_time_s, (plan.out / "onset.csv").string());
  if (out.cancelled) {
    fmt::print(stderr, "shakedem: interrupted; finished points are saved, rerun to complete\n");
    return 130;
  }
  return 0;
}

int Commands::reproduce() {
  Scenario s = reproduce_sc_.load();
  check_search_duration(s.onset);
  if (reproduce_jobs_ < 0) parameter_fail("--jobs", reproduce_jobs_, "", "must be >= 1 (or 0 for all cores)");
  std::optional<std::filesystem::path> experiment;
  if (!reproduce_experiment_.empty()) {
    experiment = reproduce_experiment_;
    (void)read_experiment_csv(*experiment);  // bad file: exit 2 before anything is written
  }
  SweepPlan plan;
  plan.balls = {2, 20};
  plan.amplitudes_m = default_amplitudes();
  plan.protocols = {Protocol::ramp, Protocol::paper, Protocol::chirp};
  plan.jobs = reproduce_jobs_;
  plan.out = reproduce_out_;
  print_startup(check_column(s.model), s.model.sim.dt_s);
  fmt::print(stderr, "reproducing the paper: N = 2, 20; {} amplitudes; protocols ramp, paper, chirp -> {}\n",
             plan.amplitudes_m.size(), plan.out.string());
  const auto t0 = std::chrono::steady_clock::now();
  const SweepOutcome out = sweep_with_progress(s, plan, interrupted_);
  write_file_atomically(plan.out / "README.md", reproduce_readme(s, out));
  fmt::print("{} points ({} computed, {} reused) in {:.1f} s -> {}\n", out.rows.size(), out.computed, out.reused,
             out.wall_time_s, (plan.out / "README.md").string());
  ReproduceInfo info;
  info.version = SHAKEDEM_GIT_DESCRIBE;
  info.date_utc = utc_now();
  info.points = static_cast<int>(out.rows.size());
  info.computed = out.computed;
  info.reused = out.reused;
  info.cancelled = out.cancelled;
  info.experiment = experiment ? experiment->string() : "";
  auto save_info = [&] {
    info.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    write_file_atomically(plan.out / "reproduce.json", reproduce_info_json(info));
  };
  if (out.cancelled) {
    save_info();
    fmt::print(stderr, "shakedem: interrupted; finished points are saved, rerun to complete\n");
    return 130;
  }

  // One column driven for the paper's Fig. 7 times: the time-series figure and the snapshots.
  const IllustrativeRun ill;
  Scenario rs = s;
  rs.model.column.balls = ill.balls;
  rs.amplitude_m = ill.amplitude_m;
  rs.onset.protocol = ill.protocol;
  rs.onset.duration_s = ill.duration_s;
  finalize(rs);
  fmt::print(stderr, "driving one column for the figures: N = {}, A = {:g} mm, f = {:g} Hz, protocol {}, {:g} s\n",
             ill.balls, ill.amplitude_m * 1e3, ill.frequency_hz, keyword(ill.protocol), ill.duration_s);
  const ColumnRun run =
      run_column(rs, ill.frequency_hz, plan.out / "run", paper_snapshot_times(), 0.0, &interrupted_);
  if (run.series.interrupted) {
    save_info();
    fmt::print(stderr, "shakedem: interrupted; finished points are saved, rerun to complete\n");
    return 130;
  }
  save_info();
  print_figures(draw_or_explain(plan.out, experiment, !reproduce_no_figures_));
  save_info();  // the run time includes the figures
  return 0;
}

int Commands::plot() {
  std::optional<std::filesystem::path> experiment;
  if (!plot_experiment_.empty()) experiment = plot_experiment_;
  print_figures(draw_folder(plot_dir_, experiment, true));
  return 0;
}

}  // namespace shakedem::cli
