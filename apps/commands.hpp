// The subcommands of the shakedem program: options bound at construction,
// work done in run() after parsing.
#pragma once

#include <atomic>
#include <filesystem>
#include <initializer_list>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <CLI/CLI.hpp>

#include "shakedem/base/cache_home.hpp"
#include "shakedem/model/material.hpp"
#include "shakedem/model/model.hpp"
#include "shakedem/experiment/bed/bed.hpp"
#include "shakedem/experiment/column/time_series.hpp"
#include "shakedem/experiment/states/states.hpp"
#include "report.hpp"
#include "shakedem/io/result_kinds.hpp"
#include "shakedem/io/run_summary.hpp"
#include "shakedem/io/scenario.hpp"

namespace shakedem::cli {

// Options shared by the commands that collide two grains.
struct GrainOptions {
  double radius_m = 12.5e-3;
  Material material{};
  ContactSpec contact{};
  std::string integrator = "gear5";
  double gear_c0 = 19.0 / 90.0;
  bool no_clamp = false;
  double dt_s = 0.0;
  CLI::Option *o_radius = nullptr, *o_young = nullptr, *o_poisson = nullptr, *o_density = nullptr,
              *o_normal = nullptr, *o_stiffness = nullptr, *o_law_restitution = nullptr, *o_no_clamp = nullptr,
              *o_integrator = nullptr, *o_gear_c0 = nullptr, *o_dt = nullptr;
  void add_to(CLI::App& cmd);
  // The options given, on top of a collision scenario (validated by name).
  void apply_to(Scenario& s) const;
};

// A scenario file and the overrides every column command accepts.
struct ScenarioOptions {
  std::string file;
  int balls = 0;
  double amplitude_m = 0, fmin_hz = 0, fmax_hz = 0, ramp_time_s = 0, duration_s = 0, tolerance_hz = 0;
  double dissipation_s = 0, dt_s = 0, chirp_rate_hz_s = 0;
  std::string protocol;
  CLI::Option *o_balls = nullptr, *o_amplitude = nullptr, *o_fmin = nullptr, *o_fmax = nullptr,
              *o_ramp = nullptr, *o_duration = nullptr, *o_tol = nullptr, *o_diss = nullptr, *o_dt = nullptr,
              *o_protocol = nullptr, *o_chirp = nullptr;
  // which: the subset of overrides the command offers.
  void add_to(CLI::App& cmd, bool with_balls_amplitude, bool with_search, bool with_protocol = true);
  // The scenario: defaults, then the file, then the options (validated by name).
  // column_range = false: --fmin/--fmax are not checked against the column's
  // search range (the bed checks them against its own defaults).
  // bed = true: a bed (a column file becomes a bed scenario with its material,
  // laws and dt); the bed's dt is checked when the bed is built, not against a column.
  Scenario load(bool column_range = true, bool bed = false) const;
  // A column search's run lengths and envelope (check_search_duration), named
  // by the options given.
  void check_search(const Scenario& s) const;
};

// --scenario column|bed and the bed's own options (onset and run).
struct BedOptions {
  std::string scenario;  // --scenario; empty: the file's experiment (column without a file)
  int dimension = 2, grains = 0, threads = 1;
  double radius_m = 0, radius_max_m = 0, width_m = 0;
  std::string container;
  std::int64_t seed = 1;  // signed: a negative --seed is refused, not wrapped to 2^64 - 1
  std::string cache_dir = default_cache_home().dir.string();
  double scan_step_hz = 0, airborne_threshold = 0, ramp_periods = 0, observe_periods = 0;
  double settle_energy = 0, settle_max_time_s = 0;
  int compaction_periods = 0;
  double compaction_gamma = 0, compaction_amplitude_m = 0;
  std::string out_dir;  // onset: the tables and figure of the search (--out)
  CLI::Option* o_out = nullptr;
  CLI::Option *o_dimension = nullptr, *o_grains = nullptr, *o_radius = nullptr, *o_radius_max = nullptr,
              *o_width = nullptr, *o_seed = nullptr, *o_threads = nullptr, *o_scan = nullptr, *o_airborne = nullptr,
              *o_ramp_periods = nullptr, *o_observe = nullptr, *o_settle_energy = nullptr,
              *o_settle_max = nullptr, *o_compaction_periods = nullptr, *o_compaction_gamma = nullptr,
              *o_compaction_amplitude = nullptr, *o_container = nullptr, *o_cache_dir = nullptr;
  void add_to(CLI::App& cmd, bool with_search);
  bool bed() const { return scenario == "bed"; }  // after resolve()
  // --scenario, else the experiment of the scenario file, else column.
  void resolve(const ScenarioOptions& so);
  // The --scenario keyword; bed-only options without it; and with it the
  // column-only options of `so` (and `column_only`, e.g. run's --snapshots),
  // which the bed would otherwise silently ignore.
  void validate(const ScenarioOptions& so, const CLI::Option* column_only = nullptr) const;
  // The bed: the scenario's (its [bed], material, laws and dt), then these options.
  BedModel model(const Scenario& s, const ScenarioOptions& so) const;
  BedOnsetOptions onset(const Scenario& s, const ScenarioOptions& so) const;
};

// A key of the scenario file and the option that sets it on the command line.
struct KeyOption {
  std::string_view key;
  const CLI::Option* option;
};
// `e` (a check of the scenario's keys, e.g. "onset.fmin_hz = ...") with every key
// whose option was given named by that option ("--fmin = ..."): a message names
// what the user typed.
[[noreturn]] void rethrow_named(const ParameterError& e, std::initializer_list<KeyOption> keys);

// A run's scenario.toml, written with its tables (at the first checkpoint or
// at the end, whichever comes first), so that a run that fails leaves the
// folder's earlier run as it was.
class ScenarioFile {
 public:
  ScenarioFile(std::filesystem::path dir, const Scenario& s) : dir_(std::move(dir)), s_(s) {}
  void write();

 private:
  std::filesystem::path dir_;
  const Scenario& s_;
  bool written_ = false;
};
// At the end of a run: a run that finished without a checkpoint schedule
// keeps no checkpoint (an earlier one would be stale).
void drop_unscheduled_checkpoint(const CheckpointPlan& plan, bool interrupted);

// --cache-dir's help: where the settled beds go by default.
inline constexpr const char* kCacheDirHelp =
    "bed: folder of the settled beds (default $XDG_CACHE_HOME/shakedem, else ~/.cache/shakedem; without HOME: "
    "./results/cache)";

// The settled bed of `m`, settled or loaded from its cache, saying which and
// its progress on stderr (apps/commands_bed.cpp).
SettledBed settled_bed_logged(const BedModel& m, const std::atomic<bool>* cancel);

// A value far outside a laboratory's range (apps/magnitudes.cpp, where the
// limits are): one warning line on stderr naming it and its likely mistake
// (millimetres typed as metres, rad/s as Hz), once per name, said by
// say_magnitude_warnings; nothing else.
enum class Magnitude { amplitude, radius, box, gamma, frequency };
void warn_magnitude(std::string_view name, double value, Magnitude what);
// The warnings so far, said where a command starts to simulate (once all its
// input is checked); forgotten, unsaid, when a command ends refused (exit 2).
void say_magnitude_warnings();
void forget_magnitude_warnings();
// Gamma = A w^2 / g of a drive, warned as such, named by what set A and f.
void warn_gamma(std::string_view amplitude_name, double amplitude_m, std::string_view frequency_name, double f_hz,
                double g_m_s2);

// --jobs: the most worker threads a sweep starts (a thread per point beyond
// the cores only waits; thousands of threads cost seconds to start).
void check_jobs(int jobs);

// The most ParaView frames a run writes: one .vtp file each; 10^7 files
// fill a folder (and a disk) long before a reader opens them.
inline constexpr double kMaxVtkFrames = 1e7;

// --vtk-interval: at least the time step, at most kMaxRunSteps steps, and at
// most kMaxVtkFrames frames in a run of duration_s (a huge interval once
// overflowed into a frame every step, issue 33).
void check_vtk_interval(double interval_s, double dt_s, double duration_s);
// The ParaView interval without --vtk-interval: kVtkFramesPerPeriod frames per
// drive period of f_hz, at least the time step.
inline constexpr double kVtkFramesPerPeriod = 20;
double default_vtk_interval(double f_hz, double dt_s);

// A chirp without a duration runs from fmin to fmax at its rate: at most
// kMaxRunSteps steps (a rate of 1e-9 Hz/s would run for decades, issue 33);
// the message names --chirp-rate when it was given, else the key.
void check_chirp_length(const Scenario& s, const CLI::Option* o_chirp);

// The time step's name in messages: --dt when it was given, else the key.
std::string_view dt_name(const CLI::Option* o_dt);

// A run's length `name` = duration_s: at most kMaxRunSteps steps of the step
// `dt_key` = dt_s, said before anything is settled or written; the message
// names both (either may be the one typed out of scale).
void check_run_steps(std::string_view name, double duration_s, std::string_view dt_key, double dt_s);

// A drive frequency `name` = f: finite, > 0, and one period within the
// longest run (kMaxRunSteps steps of dt), so that the period and the ramp
// derived from it are finite numbers ("drive.ramp_time_s = inf" before);
// the message names the frequency and the step `dt_key`.
void check_drive_frequency(std::string_view name, double f_hz, std::string_view dt_key, double dt_s);

// The amplitude's name in messages: --amplitude when it was given, else the key.
std::string_view amplitude_name(const CLI::Option* o_amplitude);

// The plate's peak speed A w at f below the grains' speed of sound, as an impact
// speed is (--amplitude 1e300 ended in exit 3, a non-finite force at step 0).
void check_plate_speed(std::string_view amplitude_key, double amplitude_m, std::string_view f_key, double f_hz,
                       const Material& m);

// --threads: OpenMP threads of a bed run, at most kMaxThreads (engine/options.hpp).
void check_threads(int threads);

// `states`: its options (apps/commands_states.cpp).
struct StatesArgs {
  // The grid's axes as given: Gamma, the held drive parameter, the grains (lists or ranges).
  std::string file, gamma, frequency, amplitude, balls, grains, out, cache_dir = default_cache_home().dir.string();
  double dt_s = 0;
  int jobs = 0;
  StatesOptions options{};
  bool no_figures = false, force = false;
  CLI::Option *o_frequency = nullptr, *o_amplitude = nullptr, *o_balls = nullptr, *o_grains = nullptr,
              *o_dt = nullptr;
  void add_to(CLI::App& cmd);
};

// `export lammps`: its options (apps/commands_export.cpp).
struct ExportArgs {
  ScenarioOptions sc;
  BedOptions bed;
  double frequency_hz = 0, output_interval_s = 1e-3;
  std::string out;
  bool force = false;
  CLI::Option* o_frequency = nullptr;
  void add_to(CLI::App& cmd);
};

// The material as given by --young, --poisson, --density (messages name the options).
void validate_material_options(const Material& m);

// The engine's start-up report on stderr (time step, contact time, restitution).
void print_startup(const StartupReport& r, double dt);
// The figures and index.html of DIR; a missing or failing gnuplot says what is kept.
FolderReport draw_or_explain(const std::filesystem::path& dir, const std::optional<std::filesystem::path>& exp,
                             bool figures);
void print_figures(const FolderReport& rep);
// The records of every run's checkpoint besides the experiment's: version,
// experiment, scenario (TOML), checkpoint interval [s].
void put_run_records(CheckpointWriter& w, std::string_view experiment, const Scenario& s, double interval_s);
// The times of the paper's Fig. 7 snapshots [s].
std::vector<double> paper_snapshot_times();

struct ColumnRun {
  RunSummary summary;
  SeriesSummary series;
};
// One driven column into DIR: scenario.toml, series.csv, frames.csv (the
// snapshots), run.json and, with vtk_interval_s > 0, column.pvd + column/.
// With `checkpoints` (its file set): DIR/checkpoint on its schedule and at an
// interrupt, with the frames and the command's settings besides the run's
// records; with checkpoints.resume, the run continues from it (apps/commands_run.cpp).
ColumnRun run_column(const Scenario& s, double frequency_hz, const std::filesystem::path& dir,
                     const std::vector<double>& snapshots_s, double vtk_interval_s,
                     const std::atomic<bool>* interrupted, CheckpointPlan checkpoints = {}, bool force = false);

class Commands {
 public:
  Commands(CLI::App& app, const std::atomic<bool>& interrupted);
  int run();

 private:
  int collide();
  int calibrate();
  int onset();
  int run_series();
  // run --resume DIR: a column, bed or collision run continued from DIR/checkpoint.
  int resume_run();
  // The checkpoint plan of `run` for DIR (--checkpoint-interval).
  CheckpointPlan checkpoint_plan(const std::filesystem::path& dir) const;
  int sweep();
  int reproduce();
  int plot();
  int scenario();
  int onset_bed(const Scenario& s);
  int states();
  int export_lammps();
  // A bed run into --out, or (plan.resume) continued in its folder.
  int run_bed_series(const Scenario& s, CheckpointPlan plan);
  // A collision scenario's speeds simulated; with `dir`, its folder written
  // there and DIR/checkpoint (the finished points) on plan's schedule and when
  // interrupted; with plan.resume, the points it holds are kept and the rest run.
  int collision_experiment(const Scenario& s, const std::string* dir, bool json, bool figures, CheckpointPlan plan);
  // Whether `run` or `onset` was given a collision scenario file (and no --scenario).
  bool collision_file(const ScenarioOptions& so, const BedOptions& bed) const;
  int run_collision();

  const std::atomic<bool>& interrupted_;
  CLI::App *collide_ = nullptr, *calibrate_ = nullptr, *onset_ = nullptr, *run_ = nullptr, *sweep_ = nullptr,
           *reproduce_ = nullptr, *plot_ = nullptr, *scenario_ = nullptr, *states_ = nullptr,
           *export_ = nullptr, *export_lammps_ = nullptr;
  StatesArgs states_args_;
  ExportArgs export_args_;

  GrainOptions collide_opts_, cal_opts_;
  double collide_speed_ = 0.1, cal_restitution_ = 0.9, cal_speed_ = 0.1;
  bool collide_json_ = false, cal_json_ = false, collide_no_figures_ = false;
  std::string collide_file_, collide_out_;
  std::vector<double> collide_speeds_;
  CLI::Option *o_collide_speed_ = nullptr, *o_collide_speeds_ = nullptr, *o_collide_diss_ = nullptr,
              *o_collide_out_ = nullptr;

  ScenarioOptions onset_sc_, run_sc_, sweep_sc_, reproduce_sc_;
  BedOptions onset_bed_, run_bed_;
  bool onset_json_ = false;
  double run_frequency_hz_ = 0, run_gamma_ = 0;
  CLI::Option *o_run_gamma_ = nullptr, *o_run_integrator_ = nullptr;
  std::string run_integrator_;
  // run --gamma: the amplitude (into s) or the frequency (returned; 0: none
  // derived) from A w^2 = Gamma g; refuses --gamma with both or neither.
  double derive_from_gamma(Scenario& s) const;
  std::string run_out_, sweep_out_, reproduce_out_ = "results/paper";
  std::vector<int> sweep_balls_{2, 20};
  std::vector<double> sweep_amplitudes_;
  std::vector<std::string> sweep_protocols_{"ramp", "paper"};
  int sweep_jobs_ = 0, reproduce_jobs_ = 0;
  bool sweep_no_figures_ = false;

  // Figures, report, ParaView.
  std::vector<double> run_snapshots_;
  CLI::Option* o_run_snapshots_ = nullptr;
  CLI::Option* o_run_frequency_ = nullptr;
  std::string scenario_kind_ = "column";
  bool run_vtk_ = false, run_no_figures_ = false, reproduce_no_figures_ = false, run_movie_ = false;
  double run_vtk_interval_s_ = 0.0;
  CLI::Option* o_run_vtk_interval_ = nullptr;
  double run_checkpoint_s_ = 0;
  std::string run_resume_;
  CLI::Option *o_run_out_ = nullptr, *o_run_checkpoint_ = nullptr, *o_run_resume_ = nullptr;
  std::string reproduce_experiment_, plot_dir_, plot_experiment_;
  bool force_ = false;  // --force of run, collide, onset, sweep, reproduce (add_force_flag)
  std::string style_ = "screen";  // --style of every command that draws (add_style_option)
};

// --force: what it allows, in every command that writes a result folder.
CLI::Option* add_force_flag(CLI::App& cmd, bool& force);
// --style screen|paper: the figures' style (plots/style.gp), in every command that draws.
CLI::Option* add_style_option(CLI::App& cmd, std::string& style);

}  // namespace shakedem::cli
