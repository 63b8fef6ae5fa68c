#include "commands.hpp"
#include "shakedem/base/version.hpp"
#include "shakedem/base/escape.hpp"

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <optional>

#include <fmt/format.h>

#include "report.hpp"
#include "report_bed.hpp"
#include "report_collision.hpp"
#include "report_states.hpp"
#include "shakedem/model/restitution_theory.hpp"
#include "shakedem/experiment/collision/collision.hpp"
#include "shakedem/io/point_pool.hpp"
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

void print_startup(const StartupReport& r, double dt) {
  fmt::print(stderr,
             "engine: {} + {}, {}; dt = {:g} s = {:.3g} x the shortest contact time ({:.3g} s at the typical "
             "speed {:g} m/s), restitution there {:.3f}\n",
             r.normal_law, r.tangential_law, r.integrator, dt, r.dt_over_contact_time, r.contact_time_s,
             r.typical_speed_m_s, r.restitution);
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
  fmt::print("report {}\n", escape::path(rep.index));
}

namespace {

// From 0.3 mm (the abrupt start separates near 20 Hz) to 6 mm (a slow ramp near 6.4 Hz).
std::vector<double> default_amplitudes() { return {0.3e-3, 0.4e-3, 0.6e-3, 0.75e-3, 1e-3, 1.5e-3, 2e-3, 3e-3, 4e-3, 6e-3}; }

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

}  // namespace

std::vector<double> paper_snapshot_times() { return {0.0, 0.2, 0.35, 0.5}; }

void ScenarioOptions::check_search(const Scenario& s) const {
  check_plate_speed(amplitude_name(o_amplitude), s.amplitude_m,
                    o_fmax && o_fmax->count() > 0 ? "--fmax" : "onset.fmax_hz", s.onset.fmax_hz, s.model.column.material);
  try {
    check_search_duration(s.onset);
  } catch (const ParameterError& e) {
    rethrow_named(e, {{"onset.fmin_hz", o_fmin}, {"onset.ramp_time_s", o_ramp}, {"onset.duration_s", o_duration}});
  }
}

void ScenarioFile::write() {
  if (!written_) write_file_atomically(dir_ / "scenario.toml", to_toml(s_));
  written_ = true;
}

void drop_unscheduled_checkpoint(const CheckpointPlan& plan, bool interrupted) {
  if (!plan.active() || plan.interval_s != 0.0 || interrupted) return;
  remove_output(plan.file);
}

CLI::Option* add_force_flag(CLI::App& cmd, bool& force) {
  return cmd.add_flag("--force", force,
                      "--out holding another kind of shakedem result: remove the files shakedem wrote there "
                      "(DIR/.shakedem-files lists them); an unfinished run there: start again (its checkpoint "
                      "is dropped). Files shakedem did not write are never touched");
}

CLI::Option* add_style_option(CLI::App& cmd, std::string& style) {
  return cmd
      .add_option("--style", style,
                  "the figures' style: screen (for a monitor, 1000-1200 px wide) or paper (one column of a journal: "
                  "8.6 cm wide, PNG at 300 dpi, SVG 325 px, 8 pt fonts, thicker lines, no title)")
      ->capture_default_str();
}

// The material as given by --young, --poisson, --density (messages name the options).
void validate_material_options(const Material& m) {
  require_positive("--young", m.young_pa, "Pa");
  if (!(m.poisson > -1.0 && m.poisson < 0.5))
    parameter_fail("--poisson", m.poisson, "", "must be in (-1, 0.5) for a stable isotropic solid");
  require_positive("--density", m.density_kg_m3, "kg/m^3");
}

void GrainOptions::add_to(CLI::App& cmd) {
  o_radius = cmd.add_option("--radius", radius_m, "grain radius R [m]")->capture_default_str();
  o_young = cmd.add_option("--young", material.young_pa, "Young's modulus Y [Pa]")->capture_default_str();
  o_poisson = cmd.add_option("--poisson", material.poisson, "Poisson ratio nu [-]")->capture_default_str();
  o_density = cmd.add_option("--density", material.density_kg_m3, "density [kg/m^3]")->capture_default_str();
  o_normal = cmd.add_option("--normal", contact.normal, "normal law: " + normal_law_keywords())->capture_default_str();
  o_stiffness =
      cmd.add_option("--stiffness", contact.stiffness_n_m, "linear_dashpot stiffness k [N/m]")->capture_default_str();
  o_law_restitution = cmd.add_option("--law-restitution", contact.restitution, "linear_dashpot restitution e [-]")
                          ->capture_default_str();
  o_no_clamp = cmd.add_flag("--no-clamp", no_clamp, "let the normal force turn attractive at the end of a contact");
  o_integrator = cmd.add_option("--integrator", integrator, "gear5 or velocity_verlet")->capture_default_str();
  o_gear_c0 = cmd.add_option("--gear-c0", gear_c0, "Gear corrector c0 [-] (19/90 default, 19/120 textbook)")
                  ->capture_default_str();
  o_dt = cmd.add_option("--dt", dt_s,
                        "time step [s]; 0: the elastic contact time / 2000 (or a collision file's steps_per_contact)")
             ->capture_default_str();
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
  if (s.is_collision())
    throw ParameterError(fmt::format("scenario = {}: holds a collision ([experiment] kind = \"collision\"); run it "
                                     "with `shakedem run {} --out DIR` or `shakedem collide {}`",
                                     file, file, file));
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
    throw ParameterError(fmt::format("{} = {:g} Hz, {} = {:g} Hz: fmin must be < fmax",
                                     given(o_fmin) ? "--fmin" : "onset.fmin_hz", s.onset.fmin_hz,
                                     given(o_fmax) ? "--fmax" : "onset.fmax_hz", s.onset.fmax_hz));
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
  try {
    finalize(s);
  } catch (const ParameterError& e) {
    rethrow_named(e, {{"onset.fmin_hz", o_fmin}, {"onset.fmax_hz", o_fmax}, {"onset.tolerance_hz", o_tol},
                      {"onset.chirp_rate_hz_s", o_chirp}, {"onset.ramp_time_s", o_ramp},
                      {"onset.duration_s", bed ? nullptr : o_duration}});
  }
  if (given(o_duration)) check_run_steps("--duration", duration_s, dt_name(o_dt), s.model.sim.dt_s);
  warn_magnitude(amplitude_name(o_amplitude), s.amplitude_m, Magnitude::amplitude);
  if (!bed) warn_magnitude("grains.radius_m", s.model.column.radius_m, Magnitude::radius);
  if (s.onset.ramp_time_s > 0.0)
    check_run_steps(given(o_ramp) ? "--ramp-time" : "onset.ramp_time_s", s.onset.ramp_time_s, dt_name(o_dt),
                    s.model.sim.dt_s);
  if (column_range && !bed)
    check_drive_frequency(given(o_fmin) ? "--fmin" : "onset.fmin_hz", s.onset.fmin_hz, dt_name(o_dt),
                          s.model.sim.dt_s);
  if (bed) return s;
  if (s.onset.protocol == Protocol::chirp) check_chirp_length(s, o_chirp);
  // dt against the contact time now, so that nothing is written for a bad dt.
  try {
    (void)check_column(s.model);
  } catch (const ParameterError& e) {
    // Name what the user typed: the dt checks' messages by --dt or the key,
    // the column's size by --balls; the others as they are.
    const std::string m = e.what();
    if (m.starts_with("dt_s")) throw ParameterError(std::string(given(o_dt) ? "--dt: " : "integrator.dt_s: ") + m);
    if (m.starts_with("balls = ")) throw ParameterError((given(o_balls) ? "--balls" : "grains.count") + m.substr(5));
    throw;
  }
  return s;
}

Commands::Commands(CLI::App& app, const std::atomic<bool>& interrupted) : interrupted_(interrupted) {
  collide_ = app.add_subcommand("collide", "head-on collision of two equal grains: restitution, contact time");
  collide_->add_option(
      "scenario", collide_file_,
      "collision scenario TOML file (default: `shakedem scenario collision`); the options override it");
  o_collide_speed_ = collide_->add_option("--speed", collide_speed_, "impact speed v [m/s]")->capture_default_str();
  o_collide_speeds_ = collide_->add_option("--speeds", collide_speeds_,
                                           "impact speeds [m/s], comma separated: a restitution-vs-speed curve")
                          ->delimiter(',');
  o_collide_diss_ =
      collide_->add_option("--dissipation", collide_opts_.contact.dissipation_s, "dissipative constant A_d [s]")
          ->capture_default_str();
  collide_->add_flag("--json", collide_json_, "print one JSON object (one line per impact speed)");
  o_collide_out_ = collide_->add_option(
      "--out", collide_out_, "also write DIR: scenario.toml, run.json, collision.csv, the figure, index.html");
  collide_->add_flag("--no-figures", collide_no_figures_, "with --out: do not draw the figure (gnuplot)");
  add_style_option(*collide_, style_);
  add_force_flag(*collide_, force_);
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
  add_style_option(*onset_, style_);
  add_force_flag(*onset_, force_);

  run_ = app.add_subcommand("run", "one driven column as a time series (DIR/series.csv), the bed or the collision "
                                   "a scenario file holds");
  run_sc_.add_to(*run_, true, false);
  o_run_frequency_ = run_->add_option("--frequency", run_frequency_hz_,
                                      "drive frequency f [Hz] (chirp: start frequency); a column needs it, a bed "
                                      "takes [bed_run] frequency_hz without it");
  o_run_integrator_ = run_->add_option("--integrator", run_integrator_,
                                       "column, bed: gear5 (Gear's 5th-order predictor-corrector) or velocity_verlet "
                                       "(LAMMPS' fix nve/sphere) (default: the scenario's [integrator] kind)");
  o_run_gamma_ = run_->add_option("--gamma", run_gamma_,
                                  "dimensionless plate acceleration Gamma = A w^2 / g, with --frequency (then A "
                                  "follows) or --amplitude (then f follows), with the scenario's g");
  o_run_out_ = run_->add_option("--out", run_out_, "output folder DIR (required unless --resume)");
  o_run_checkpoint_ = run_->add_option(
      "--checkpoint-interval", run_checkpoint_s_,
      "write DIR/checkpoint every this much simulated time [s] and at the end, to continue the run with --resume "
      "(an interrupted run writes one anyway)");
  o_run_resume_ = run_->add_option("--resume", run_resume_,
                                   "continue the column or bed run in DIR from DIR/checkpoint, to --duration (the "
                                   "total from t = 0 [s]; default the run's own), or a collision run with the speeds "
                                   "it had not finished: the same tables as one run");
  run_sc_.o_duration->description("run length, ramp included [s] (a column needs it; a bed takes [bed_run] duration_s without it)");
  o_run_snapshots_ = run_->add_option("--snapshots", run_snapshots_,
                                      "times [s] of the column snapshots (DIR/frames.csv, snapshots.png), comma "
                                      "separated (default 0,0.2,0.35,0.5 as the paper's Fig. 7, those within "
                                      "--duration)")
                         ->delimiter(',');
  run_->add_flag("--vtk", run_vtk_, "also write a ParaView time series: DIR/column.pvd and DIR/column/*.vtp");
  o_run_vtk_interval_ = run_->add_option("--vtk-interval", run_vtk_interval_s_,
                                         "time between ParaView frames [s] (default 1/(20 f): 20 frames per drive "
                                         "period of frequency f)");
  run_bed_.add_to(*run_, false);
  run_->add_flag("--no-figures", run_no_figures_, "do not draw the figures (gnuplot)");
  add_style_option(*run_, style_);
  run_->add_flag("--movie", run_movie_,
                 "bed: also DIR/bed_movie.gif, the last (at most 3) drive periods at 20 frames each (table "
                 "DIR/bed_movie.csv; at most 100000 grains x frames)");
  add_force_flag(*run_, force_);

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
  sweep_->add_option("--out", sweep_out_,
                     "output folder DIR (onset.csv, onset.json, README.md, the figures onset_acceleration and "
                     "onset_gamma, index.html)")
      ->required();
  sweep_->add_option("--jobs", sweep_jobs_, "worker threads (default: all cores)");
  add_style_option(*sweep_, style_);
  sweep_->add_flag("--no-figures", sweep_no_figures_, "do not draw the figures (gnuplot); README.md and index.html are written");
  add_force_flag(*sweep_, force_);

  states_ = app.add_subcommand("states", "past the onset: the state of a column or a bed (solid, bouncing with its "
                                         "period, aperiodic; a bed's gas, convection, Leidenfrost, undulations) over "
                                         "a grid of Gamma, beside the completely inelastic ball");
  states_args_.add_to(*states_);
  add_style_option(*states_, style_);

  export_ = app.add_subcommand("export", "write a system for another engine (lammps: an input deck and data file)");
  export_->require_subcommand(1);
  export_lammps_ = export_->add_subcommand("lammps", "the column or bed of a scenario as a LAMMPS input deck and data "
                                                     "file (docs/lammps.md)");
  export_args_.add_to(*export_lammps_);

  reproduce_ = app.add_subcommand("reproduce", "the paper's result: onsets for N = 2 and 20 over amplitudes, "
                                               "protocols ramp, paper and chirp, with a report");
  reproduce_sc_.add_to(*reproduce_, false, false, false);
  reproduce_->add_option("--out", reproduce_out_, "output folder DIR")->capture_default_str();
  reproduce_->add_option("--jobs", reproduce_jobs_, "worker threads (default: all cores)");
  reproduce_->add_option("--experiment", reproduce_experiment_,
                         "measured onsets to overlay (CSV: balls, frequency_hz, critical_acceleration_m_s2[, "
                         "uncertainty_m_s2]; docs/experiment-data.md)");
  reproduce_->add_flag("--no-figures", reproduce_no_figures_, "do not draw the figures (gnuplot)");
  add_style_option(*reproduce_, style_);
  add_force_flag(*reproduce_, force_);

  plot_ = app.add_subcommand("plot", "redraw the figures and DIR/index.html from the tables in DIR (written by "
                                     "reproduce, sweep, run, collide or states), without simulating");
  plot_->add_option("DIR", plot_dir_,
                    "folder with onset.csv, or series.csv and run.json (also in DIR/run), or a bed's or a "
                    "collision's scenario.toml and tables, or a states grid's states.csv and states_plan.txt")
      ->required();
  plot_->add_option("--experiment", plot_experiment_,
                    "measured onsets to overlay (CSV: balls, frequency_hz, critical_acceleration_m_s2[, "
                    "uncertainty_m_s2]); copied to DIR/experiment.csv. Without it DIR/experiment.csv is used if "
                    "present");
  add_style_option(*plot_, style_);

  scenario_ = app.add_subcommand("scenario", "print an experiment's built-in default scenario as TOML");
  scenario_->add_option("experiment", scenario_kind_, "column (the paper's Table 1, the default), bed or collision")
      ->capture_default_str();
}

int Commands::run() {
  set_figure_style(figure_style_from("--style", style_));  // a bad value before anything is written
  // Under mpirun only sweep, reproduce and states share their points among the ranks;
  // any other command runs on rank 0 alone.
  if (cluster().size > 1 && !*sweep_ && !*reproduce_ && !*states_) {
    if (is_cluster_worker()) return 0;
    fmt::print(stderr, "shakedem: {} ranks, but only sweep, reproduce and states share work among them; "
                       "this command runs on rank 0\n", cluster().size);
  }
  if (*collide_) return collide();
  if (*calibrate_) return calibrate();
  if (*onset_) return onset();
  if (*run_) return run_series();
  if (*sweep_) return sweep();
  if (*reproduce_) return reproduce();
  if (*plot_) return plot();
  if (*scenario_) return scenario();
  if (*states_) return states();
  if (*export_) return export_lammps();
  return 2;
}

int Commands::scenario() {
  fmt::print("{}", to_toml(default_scenario_of(scenario_kind_)));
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
  if (collision_file(onset_sc_, onset_bed_))
    throw ParameterError(fmt::format("scenario = {}: holds a collision, which has no onset; run it with `shakedem "
                                     "run {} --out DIR` or `shakedem collide {}`",
                                     onset_sc_.file, onset_sc_.file, onset_sc_.file));
  onset_bed_.resolve(onset_sc_);
  onset_bed_.validate(onset_sc_);
  Scenario s = onset_sc_.load(!onset_bed_.bed(), onset_bed_.bed());
  if (onset_bed_.bed()) return onset_bed(s);
  onset_sc_.check_search(s);
  s.onset.cancel = &interrupted_;
  const StartupReport rep = check_column(s.model);
  say_magnitude_warnings();  // the input checked: before the engine's line and the search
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
  sweep_sc_.check_search(s);  // before anything is written
  SweepPlan plan;
  for (int n : sweep_balls_)
    if (n < 1) parameter_fail("--balls", n, "", "each must be an integer >= 1");
  for (double a : sweep_amplitudes_)
    require_positive("--amplitudes", a, "m"),
        check_plate_speed("--amplitudes", a, (sweep_sc_.o_fmax && sweep_sc_.o_fmax->count() > 0) ? "--fmax" : "onset.fmax_hz", s.onset.fmax_hz,
                          s.model.column.material);
  if (!sweep_amplitudes_.empty())
    warn_magnitude("--amplitudes", *std::max_element(sweep_amplitudes_.begin(), sweep_amplitudes_.end()),
                   Magnitude::amplitude);
  check_jobs(sweep_jobs_);
  plan.balls = sweep_balls_;
  plan.amplitudes_m = sweep_amplitudes_;
  plan.protocols = protocols_from(sweep_protocols_);
  if (std::find(plan.protocols.begin(), plan.protocols.end(), Protocol::chirp) != plan.protocols.end())
    check_chirp_length(s, sweep_sc_.o_chirp);
  plan.jobs = sweep_jobs_;
  plan.out = sweep_out_;
  plan.force = force_;
  say_magnitude_warnings();
  const SweepOutcome out = sweep_with_progress(s, plan, interrupted_);
  if (out.worker) return 0;  // a rank > 0 of mpirun: rank 0 reports
  write_file_atomically(plan.out / "README.md", reproduce_readme(s, out, "sweep"));
  fmt::print("{} points ({} computed, {} reused) in {:.1f} s -> {}\n", out.rows.size(), out.computed, out.reused,
             out.wall_time_s, escape::path(plan.out / "onset.csv"));
  if (out.cancelled) {  // an interrupted sweep's list says "running"
    fmt::print(stderr, "shakedem: interrupted; finished points are saved, rerun to complete\n");
    return 130;
  }
  // The figures and the report, as reproduce draws them (`shakedem plot DIR` redraws).
  print_figures(draw_or_explain(plan.out, std::nullopt, !sweep_no_figures_));
  finish_result_folder(plan.out);
  return 0;
}

int Commands::reproduce() {
  Scenario s = reproduce_sc_.load();
  reproduce_sc_.check_search(s);
  check_jobs(reproduce_jobs_);
  std::optional<std::filesystem::path> experiment;
  if (!reproduce_experiment_.empty()) {
    experiment = reproduce_experiment_;
    (void)read_experiment_csv(*experiment);  // bad file: exit 2 before anything is written
  }
  SweepPlan plan;
  plan.balls = {2, 20};
  plan.amplitudes_m = default_amplitudes();
  plan.protocols = {Protocol::ramp, Protocol::paper, Protocol::chirp};
  check_chirp_length(s, reproduce_sc_.o_chirp);
  plan.jobs = reproduce_jobs_;
  plan.out = reproduce_out_;
  plan.kind = &kReproduceFolder;
  plan.force = force_;
  if (is_cluster_worker()) return sweep_with_progress(s, plan, interrupted_).cancelled ? 130 : 0;
  if (std::filesystem::is_symlink(plan.out / "run"))  // refused before the sweep, not after it
    make_subfolder(plan.out, "run", "--out");
  print_startup(check_column(s.model), s.model.sim.dt_s);
  fmt::print(stderr, "reproducing the paper: N = 2, 20; {} amplitudes; protocols ramp, paper, chirp -> {}\n",
             plan.amplitudes_m.size(), escape::path(plan.out));
  say_magnitude_warnings();
  const auto t0 = std::chrono::steady_clock::now();
  const SweepOutcome out = sweep_with_progress(s, plan, interrupted_);
  write_file_atomically(plan.out / "README.md", reproduce_readme(s, out));
  fmt::print("{} points ({} computed, {} reused) in {:.1f} s -> {}\n", out.rows.size(), out.computed, out.reused,
             out.wall_time_s, escape::path(plan.out / "README.md"));
  ReproduceInfo info;
  info.version = git_describe();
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
  make_subfolder(plan.out, "run", "--out");  // a link planted there is refused, not written through
  const ColumnRun run =
      run_column(rs, ill.frequency_hz, plan.out / "run", paper_snapshot_times(), 0.0, &interrupted_);
  if (run.series.interrupted) {
    save_info();
    fmt::print(stderr, "shakedem: interrupted; finished points are saved, rerun to complete\n");
    return 130;
  }
  finish_result_folder(plan.out / "run");
  save_info();
  print_figures(draw_or_explain(plan.out, experiment, !reproduce_no_figures_));
  save_info();  // the run time includes the figures
  finish_result_folder(plan.out);
  return 0;
}

int Commands::plot() {
  if (std::filesystem::is_directory(plot_dir_))
    open_result_folder(plot_dir_, "DIR", {"figures", {}, false}, FolderOpen::adopt);
  const bool states = is_states_folder(plot_dir_);
  const bool collision = !states && is_collision_folder(plot_dir_);
  if (states || collision || is_bed_folder(plot_dir_)) {
    if (!plot_experiment_.empty())
      throw ParameterError(fmt::format("--experiment = {}: measured onsets overlay the column's figures; {} holds a {}",
                                       plot_experiment_, plot_dir_,
                                       states ? "states grid" : collision ? "collision" : "bed"));
    const std::filesystem::path dir(plot_dir_);
    for (const Figure& f : states      ? plot_states_folder(dir)
                           : collision ? plot_collision_folder(dir)
                                       : plot_bed_folder(dir))
      fmt::print("figure {}.png, {}.svg: {}\n", escape::path(dir / f.name), escape::path(dir / f.name), f.title);
    fmt::print("report {}\n", escape::path(dir / "index.html"));
    return 0;
  }
  std::optional<std::filesystem::path> experiment;
  if (!plot_experiment_.empty()) experiment = plot_experiment_;
  // A reproduce folder's run/ keeps its own list: its figures are redrawn under it.
  const std::filesystem::path run_dir = std::filesystem::path(plot_dir_) / "run";
  if (!std::filesystem::is_symlink(run_dir) && std::filesystem::is_directory(run_dir) &&
      std::filesystem::exists(run_dir / ".shakedem-files"))
    open_result_folder(run_dir, "DIR", {"figures", {}, false}, FolderOpen::adopt);
  print_figures(draw_folder(plot_dir_, experiment, true));
  return 0;
}

}  // namespace shakedem::cli
