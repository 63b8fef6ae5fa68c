// The bed's commands: --scenario bed and the bed's options, onset and run of
// a bed scenario (Commands::onset_bed, run_bed_series).
#include <fmt/format.h>

#include <charconv>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <optional>
#include <string>

#include "commands.hpp"
#include "shakedem/base/version.hpp"
#include "shakedem/base/escape.hpp"
#include "report_bed.hpp"
#include "shakedem/base/atomic_file.hpp"
#include "shakedem/geometry/drive.hpp"
#include "shakedem/io/gnuplot.hpp"
#include "shakedem/io/json.hpp"
#include "shakedem/io/plot.hpp"
#include "shakedem/io/vtk.hpp"

namespace shakedem::cli {

void BedOptions::add_to(CLI::App& cmd, bool with_search) {
  cmd.add_option("--scenario", scenario, "column (the paper's) or bed (a box of grains on a vibrating floor)")
      ->capture_default_str();
  o_dimension = cmd.add_option("--dimension", dimension, "bed: 2 (discs) or 3 (spheres) (default 2)");
  o_grains = cmd.add_option("--grains", grains, "bed: number of grains N (default 100)");
  o_radius = cmd.add_option("--radius", radius_m, "bed: grain radius R [m] (default 0.005)");
  o_radius_max = cmd.add_option("--radius-max", radius_max_m,
                                "bed: largest radius [m], radii uniform in [R, this] (default R: monodisperse)");
  o_width = cmd.add_option("--width", width_m, "bed: box width W along x (and y in 3D) [m] (default 0.1)");
  o_container = cmd.add_option("--container", container,
                               "bed: box (plane side walls) or cylinder (3D: a round container of diameter W) "
                               "(default box)");
  o_seed = cmd.add_option("--seed", seed, "bed: seed of the random fill (default 1)");
  o_cache_dir = cmd.add_option("--cache-dir", cache_dir, kCacheDirHelp);
  o_threads = cmd.add_option("--threads", threads, "bed: OpenMP threads (0 all cores; results do not depend on it)");
  o_settle_energy =
      cmd.add_option("--settle-energy", settle_energy,
                     "bed: settled when the translational kinetic energy per grain < this x m g R (default 1e-9)");
  o_settle_max = cmd.add_option("--settle-max-time", settle_max_time_s,
                                "bed: give up settling after this simulated time [s] (default 10)");
  o_compaction_periods = cmd.add_option(
      "--compaction-periods", compaction_periods,
      "bed: after settling, the floor wiggles this many periods, then the bed settles again (default 20; 0: none)");
  o_compaction_gamma =
      cmd.add_option("--compaction-gamma", compaction_gamma, "bed: the compaction's Gamma = A w^2 / g (default 2)");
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
  for (const CLI::Option* o : {o_dimension, o_grains, o_radius, o_radius_max, o_width, o_container, o_seed, o_threads,
                               o_scan, o_airborne, o_ramp_periods, o_observe, o_settle_energy, o_settle_max,
                               o_compaction_periods, o_compaction_gamma, o_compaction_amplitude, o_out})
    if (o && o->count() > 0) throw ParameterError(fmt::format("{}: only with --scenario bed", o->get_name()));
}

BedModel BedOptions::model(const Scenario& s, const ScenarioOptions& so) const {
  auto given = [](const CLI::Option* o) { return o && o->count() > 0; };
  BedModel m = default_bed_model();
  m.bed = s.bed;
  m.bed.material = s.model.column.material;
  m.sim = s.model.sim;
  if (given(o_dimension)) m.bed.dimension = dimension;
  if (given(o_grains)) m.bed.grains = grains;
  if (given(o_grains) && grains < 1) parameter_fail("--grains", grains, "", "must be an integer >= 1");
  if (given(o_radius)) require_positive("--radius", radius_m, "m"), m.bed.radius_m = radius_m;
  if (given(o_radius_max))
    m.bed.radius_max_m = radius_max_m;
  else if (given(o_radius))
    m.bed.radius_max_m = m.bed.radius_m;  // --radius alone: monodisperse
  if (m.bed.radius_max_m < m.bed.radius_m)
    parameter_fail("--radius-max", m.bed.radius_max_m, "m",
                   fmt::format("must be >= --radius = {:g} m", m.bed.radius_m));
  if (given(o_width)) m.bed.width_m = width_m;
  if (given(o_width) && !(width_m > 2.0 * m.bed.radius_max_m))
    parameter_fail("--width", width_m, "m",
                   fmt::format("must be > one grain diameter {:g} m", 2.0 * m.bed.radius_max_m));
  if (given(o_container)) {
    if (container != "box" && container != "cylinder")
      keyword_fail("--container", container, "must be one of box, cylinder");
    m.bed.container = container;
  }
  if (given(o_seed)) {
    // The parser clamps an integer above 2^63 - 1 to it: the text as typed, refused.
    const std::string typed = o_seed->results().empty() ? "" : o_seed->results().front();
    std::int64_t exact = 0;
    if (std::from_chars(typed.data(), typed.data() + typed.size(), exact).ec == std::errc::result_out_of_range)
      throw ParameterError(fmt::format("--seed = {}: must be an integer in [0, 2^63 - 1]", escaped(typed)));
    if (seed < 0) parameter_fail("--seed", static_cast<double>(seed), "", "must be an integer >= 0");
    m.bed.seed = static_cast<std::uint64_t>(seed);
  }
  if (given(o_settle_energy))
    require_positive("--settle-energy", settle_energy, ""), m.bed.settle_energy_fraction = settle_energy;
  if (given(o_settle_max))
    require_positive("--settle-max-time", settle_max_time_s, "s"), m.bed.settle_max_time_s = settle_max_time_s;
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
    check_threads(threads);
    m.sim.threads = threads;
  }
  m.cache_dir = cache_dir;
  warn_magnitude(given(o_radius) ? "--radius" : "bed.radius_m", m.bed.radius_m, Magnitude::radius);
  if (m.bed.radius_max_m != m.bed.radius_m)  // polydisperse: the largest too
    warn_magnitude(given(o_radius_max) ? "--radius-max" : "bed.radius_max_m", m.bed.radius_max_m, Magnitude::radius);
  warn_magnitude(given(o_width) ? "--width" : "bed.width_m", m.bed.width_m, Magnitude::box);
  check_run_steps(given(o_settle_max) ? "--settle-max-time" : "bed.settle_max_time_s", m.bed.settle_max_time_s,
                  dt_name(so.o_dt), m.sim.dt_s);
  try {
    shakedem::validate(m.bed);
    check_compaction(m);  // before anything is settled, named by the options typed
  } catch (const ParameterError& e) {
    rethrow_named(e, {{"integrator.dt_s", so.o_dt}, {"bed.grains", o_grains}, {"bed.radius_m", o_radius}, {"bed.radius_max_m", o_radius_max},
                      {"bed.width_m", o_width}, {"bed.container", o_container}, {"bed.dimension", o_dimension},
                      {"bed.settle_energy_fraction", o_settle_energy}, {"bed.settle_max_time_s", o_settle_max},
                      {"bed.compaction_periods", o_compaction_periods}, {"bed.compaction_gamma", o_compaction_gamma},
                      {"bed.compaction_amplitude_m", o_compaction_amplitude}});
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
  if (given(o_ramp_periods)) require_ramp_periods("--ramp-periods", ramp_periods), o.ramp_periods = ramp_periods;
  if (given(o_observe))
    require_positive("--observe-periods", observe_periods, "periods"), o.observe_periods = observe_periods;
  try {
    o.validate();
  } catch (const ParameterError& e) {
    rethrow_named(e, {{"bed_onset.fmin_hz", so.o_fmin}, {"bed_onset.fmax_hz", so.o_fmax},
                      {"bed_onset.tolerance_hz", so.o_tol}, {"bed_onset.scan_step_hz", o_scan},
                      {"bed_onset.airborne_threshold", o_airborne}, {"bed_onset.observe_periods", o_observe},
                      {"bed_onset.ramp_periods", o_ramp_periods}});
  }
  return o;
}

SettledBed settled_bed_logged(const BedModel& m, const std::atomic<bool>* cancel) {
  say_magnitude_warnings();
  const auto t0 = std::chrono::steady_clock::now();
  SettleReporter progress;
  progress.cancel = cancel;
  progress.report = [](const SettleProgress& p) {
    fmt::print(stderr,
               "bed: settling, {} ({}/{}): {:.0f} s wall, {:.4g} of {} {:.4g} s simulated, kinetic energy per grain "
               "{:.3g} m g R (at rest below {:g}), fastest grain {:.3g} m/s\n",
               p.phase, p.phase_index, p.phases, p.wall_s, p.simulated_s,
               std::string_view(p.phase) == "compaction" ? "its" : "at most", p.phase_max_s, p.kinetic_energy_mgr,
               p.threshold_mgr, p.max_speed_m_s);
  };
  SettledBed b = settle_bed(m, progress);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (const CacheHome home = default_cache_home(); !home.fallback_note.empty() && m.cache_dir == home.dir)
    fmt::print(stderr, "shakedem: {}\n", home.fallback_note);
  const double r = m.bed.radius_m;
  const double mgr = sphere_mass(r, m.bed.material.density_kg_m3) * m.sim.gravity_m_s2 * r;
  // The packing fraction is measured 2 diameters away from every wall and the surface: a bed
  // narrower or shallower than that has no window to measure in.
  const double phi = packing_fraction(b, m.bed);
  const std::string packing = std::isfinite(phi) ? fmt::format("{:.4f}", phi)
                                                 : std::string("not measured (no bulk 2 diameters from walls and surface)");
  fmt::print(stderr,
             "bed: {}D, {} grains, R = {:g}-{:g} m, W = {:g} m: {} {} (settled in {:.4g} s simulated, kinetic energy "
             "per grain {:.3g} m g R; {:.2f} s wall); z_cm = {:.6g} m, packing fraction {}\n",
             m.bed.dimension, m.bed.grains, m.bed.radius_m, m.bed.radius_max_m, m.bed.width_m,
             b.from_cache ? "loaded" : "settled and saved", escape::path(b.cache_file), b.settle_time_s,
             b.kinetic_energy_per_grain_j / mgr, wall, centre_of_mass_height(b), packing);
  return b;
}

namespace {

// --movie: at most kMaxMovieGrainFrames grains x frames (gnuplot draws them all), before anything runs.
void check_movie_size(std::size_t frames, int grains) {
  const double size = static_cast<double>(frames) * grains;
  if (size > static_cast<double>(kMaxMovieGrainFrames))
    throw ParameterError(fmt::format("--movie: {} frames x {} grains = {:g} grain-frames; at most {} (fewer grains, "
                                     "--grains, or no --movie: bed_snapshots.png shows the last period)",
                                     frames, grains, size, kMaxMovieGrainFrames));
}

// The figures `draw()` returns, each printed to `out`; a missing or failing
// gnuplot (exit 4) says that `tables` (one file, or several) in DIR are kept
// and which script of DIR/plots/ draws them.
template <class Draw>
void draw_bed_figures_or_explain(const std::filesystem::path& dir, std::FILE* out, const std::string& tables,
                                 bool several, const std::string& script, Draw&& draw) {
  try {
    for (const Figure& f : draw())
      fmt::print(out, "figure {}.png, {}.svg: {}\n", escape::path(dir / f.name), escape::path(dir / f.name), f.title);
  } catch (const ToolError& e) {
    throw ToolError(fmt::format("{}\n{} in {} {} saved; draw {} with gnuplot -c plots/{} there", e.what(), tables,
                                dir.string(), several ? "are" : "is", several ? "them" : "it", script));
  }
}

// The onset search's result, as keys of a JSON object (--json and DIR/run.json).
json::Object& add_bed_onset_facts(json::Object& j, const BedModel& m, const BedOnsetResult& r,
                                  const BedOnsetOptions& o) {
  return j.integer("dimension", m.bed.dimension)
      .integer("grains", m.bed.grains)
      .num("amplitude_m", r.amplitude_m)
      .boolean("found", r.found)
      .num("critical_frequency_hz", r.critical_frequency_hz)
      .num("bracket_low_hz", r.bracket_low_hz)
      .num("gamma", r.gamma)
      .num("airborne_threshold", o.airborne_threshold);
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
  fmt::print(stderr, "wrote {} and {}\n", escape::path(dir / "bed_onset.csv"), escape::path(dir / "rigid_bed.csv"));
  json::Object info;
  info.str("command", "onset").str("experiment", "bed").str("version", git_describe());
  add_bed_onset_facts(info, m, r, o)
      .integer("runs", static_cast<std::int64_t>(r.runs.size()))
      .integer("steps", r.steps)
      .str("note", r.note)
      .str("scenario", "scenario.toml")
      .str("table", "bed_onset.csv");
  write_file_atomically(dir / "run.json", info.str() + "\n");
  remove_earlier_outputs(dir);
  const std::string title = fmt::format("Onset of surface fluidization: {} grains ({}D), A = {:g} m", m.bed.grains,
                                        m.bed.dimension, r.amplitude_m);
  write_bed_index(dir, title, {});
  draw_bed_figures_or_explain(dir, stderr, "bed_onset.csv and rigid_bed.csv", true, "bed_onset.gp", [&] {
    auto figures = draw_bed_onset_figures(dir, m.bed.grains, m.bed.dimension, r.amplitude_m, o.airborne_threshold,
                                          r.found ? r.gamma : kNaN,
                                          r.found ? drive_gamma(r.amplitude_m, r.bracket_low_hz, g) : kNaN);
    write_bed_index(dir, title, figures);
    return figures;
  });
  finish_result_folder(dir);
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
  used.bed_onset.on_run = nullptr;
  used.restitution = 0.0;  // already converted into contact.dissipation_s
  return used;
}

int Commands::onset_bed(const Scenario& s) {
  const BedModel m = onset_bed_.model(s, onset_sc_);
  BedOnsetOptions o = onset_bed_.onset(s, onset_sc_);
  check_drive_frequency((onset_sc_.o_fmin && onset_sc_.o_fmin->count() > 0) ? "--fmin" : "bed_onset.fmin_hz", o.fmin_hz, dt_name(onset_sc_.o_dt),
                        m.sim.dt_s);
  check_plate_speed(amplitude_name(onset_sc_.o_amplitude), s.amplitude_m,
                    (onset_sc_.o_fmax && onset_sc_.o_fmax->count() > 0) ? "--fmax" : "bed_onset.fmax_hz", o.fmax_hz, m.bed.material);
  o.cancel = &interrupted_;
  const double g = m.sim.gravity_m_s2;
  const auto t_search = std::chrono::steady_clock::now();
  o.on_run = [&](const BedOnsetRun& run) {  // each run as it ends (the search takes minutes on big beds)
    fmt::print(
        stderr, "bed: onset search, f = {:.4f} Hz, Gamma = {:.4f}: {} (airborne fraction max {:.3f}); {:.0f} s wall\n",
        run.frequency_hz, drive_gamma(s.amplitude_m, run.frequency_hz, g), run.fluidized ? "fluidized" : "at rest",
        run.max_airborne_fraction, std::chrono::duration<double>(std::chrono::steady_clock::now() - t_search).count());
  };
  const bool out = onset_bed_.o_out && onset_bed_.o_out->count() > 0;
  const std::filesystem::path dir(onset_bed_.out_dir);
  if (out) open_result_folder(dir, "--out", kBedOnsetFolder, FolderOpen::fresh, force_);  // a bad folder fails at once
  if (out) write_file_atomically(dir / "scenario.toml", to_toml(bed_scenario_used(s, m, o)));
  const SettledBed b = settled_bed_logged(m, &interrupted_);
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
    j.str("scenario", "bed");
    add_bed_onset_facts(j, m, r, o)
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
    fmt::print(
        "  f = {:8.4f} Hz  Gamma = {:.4f}  {}  airborne fraction max {:.3f}, expansion max {:.3g} m, T max "
        "{:.3g} m^2/s^2\n",
        run.frequency_hz, drive_gamma(s.amplitude_m, run.frequency_hz, m.sim.gravity_m_s2),
        run.fluidized ? "fluidized" : "at rest   ", run.max_airborne_fraction, run.max_expansion_m,
        run.max_temperature_m2_s2);
  if (r.found) {
    if (std::isnan(r.bracket_low_hz))
      fmt::print("  onset frequency        <= {:.4f} Hz\n", r.critical_frequency_hz);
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

int Commands::run_bed_series(const Scenario& s, CheckpointPlan plan) {
  const BedModel m = run_bed_.model(s, run_sc_);
  const double f = o_run_frequency_->count() > 0 ? run_frequency_hz_ : s.bed_run.frequency_hz;
  check_drive_frequency(o_run_frequency_->count() > 0 ? "--frequency" : "bed_run.frequency_hz", f,
                        dt_name(run_sc_.o_dt), m.sim.dt_s);
  check_plate_speed(amplitude_name(run_sc_.o_amplitude), s.amplitude_m,
                    o_run_frequency_->count() > 0 ? "--frequency" : "bed_run.frequency_hz", f, m.bed.material);
  warn_magnitude(o_run_frequency_->count() > 0 ? "--frequency" : "bed_run.frequency_hz", f, Magnitude::frequency);
  warn_gamma(amplitude_name(run_sc_.o_amplitude), s.amplitude_m,
             o_run_frequency_->count() > 0 ? "--frequency" : "bed_run.frequency_hz", f, m.sim.gravity_m_s2);
  // Before settling: the run's length in steps and in periods (a row of bed.csv each).
  const char* duration_name = run_sc_.o_duration->count() > 0 ? "--duration" : "bed_run.duration_s";
  check_run_steps(duration_name, s.bed_run.duration_s, dt_name(run_sc_.o_dt), m.sim.dt_s);
  if (!(s.bed_run.duration_s * f <= kMaxBedPeriods))
    parameter_fail(duration_name, s.bed_run.duration_s, "s",
                   fmt::format("is {:.3g} drive periods at f = {:g} Hz; at most {:g} periods (a row of bed.csv each)",
                               s.bed_run.duration_s * f, f, kMaxBedPeriods));
  // A resumed run: ParaView frames as the checkpoint says.
  const double vtk_interval = plan.resume                         ? plan.resume->f64("run.vtk_interval_s")
                              : !run_vtk_                         ? 0.0
                              : o_run_vtk_interval_->count() > 0 ? run_vtk_interval_s_
                                                                 : default_vtk_interval(f, m.sim.dt_s);
  if (vtk_interval > 0) check_vtk_interval(vtk_interval, m.sim.dt_s, s.bed_run.duration_s);
  (void)Checkpointer(plan, m.sim.dt_s);  // its interval checked before the folder is made
  BedOnsetOptions o = s.bed_onset;
  if (run_bed_.o_ramp_periods && run_bed_.o_ramp_periods->count() > 0) {
    require_ramp_periods("--ramp-periods", run_bed_.ramp_periods);
    o.ramp_periods = run_bed_.ramp_periods;
  }
  const double duration = s.bed_run.duration_s;
  const ProtocolRun pr = bed_protocol_run(o, s.amplitude_m, f);
  // The pictures: the snapshots of the last whole period; --movie's frames (a resumed run as it began).
  BedPictures snapshots = BedPictures::snapshots(m.bed.dimension, 1.0 / f);
  const bool movie = plan.resume ? plan.resume->has("run.movie") : run_movie_;
  BedPictures film = BedPictures::movie(1.0 / f);
  if (movie) check_movie_size(film.frames(duration, kMovieMaxPeriods), m.bed.grains);
  const std::filesystem::path dir(run_out_);
  open_result_folder(dir, plan.resume ? "--resume" : "--out", kBedRunFolder,
                     plan.resume ? FolderOpen::resume : FolderOpen::fresh, force_);
  // Everything this run uses, rereadable: `shakedem run DIR/scenario.toml --out DIR2` runs it again.
  Scenario used = bed_scenario_used(s, m, o);
  used.bed_run.frequency_hz = f;
  ScenarioFile scenario(dir, used);
  const SettledBed b = settled_bed_logged(m, &interrupted_);
  std::optional<VtkSeries> vtk;
  BedRunOptions ro;
  ro.cancel = &interrupted_;
  ro.snapshots = &snapshots;
  if (movie) ro.movie = &film;
  const auto t_run = std::chrono::steady_clock::now();
  auto last_line = t_run;
  ro.on_period = [&](const BedPeriod& p) {  // a progress line every 5 s of wall time
    const auto now = std::chrono::steady_clock::now();
    if (std::chrono::duration<double>(now - last_line).count() < 5.0) return;
    last_line = now;
    fmt::print(stderr,
               "bed: running, period {}: {:.0f} s wall, {:.4g} of {:.4g} s simulated, expansion {:.3g} m, granular "
               "temperature {:.3g} m^2/s^2, top layer airborne {:.2f} of the period\n",
               p.period, std::chrono::duration<double>(now - t_run).count(), p.t_end_s, duration, p.expansion_m,
               p.temperature_m2_s2, p.airborne_fraction);
  };
  // Within a long period (Bizon's box: a minute or more), a line every 15 s of wall time.
  double t_first = -1.0;  // the first sample's time [s] and wall clock: the pace of this run (or resumed part)
  auto wall_first = t_run;
  ro.on_sample = [&](double t) {
    const auto now = std::chrono::steady_clock::now();
    if (t_first < 0.0) t_first = t, wall_first = now;
    if (!(t > t_first) || std::chrono::duration<double>(now - last_line).count() < 15.0) return;  // no pace yet
    last_line = now;
    const double wall = std::chrono::duration<double>(now - t_run).count();
    const double pace = (t - t_first) / std::chrono::duration<double>(now - wall_first).count();  // s per s
    const double left = pace > 0.0 ? (duration - t) / pace : 0.0;
    fmt::print(stderr, "bed: running, {:.4g} of {:.4g} s simulated (period {}), {:.0f} s wall, about {:.0f} s left\n",
               t, duration, static_cast<int>(std::floor(t * f)), wall, left);
  };
  if (vtk_interval > 0) {
    vtk.emplace(dir, "bed");
    if (plan.resume) vtk->restore(*plan.resume);
    ro.frame_every_s = vtk_interval;
    ro.frame_sink = [&](const Frame& f) { vtk->add(f); };
  }
  plan.add_records = [&](CheckpointWriter& w) {
    scenario.write();
    put_run_records(w, kExperimentBed, used, plan.interval_s);
    w.put("run.vtk_interval_s", vtk_interval);
    if (movie) w.put_int("run.movie", 1);
    w.put_text("run.cache_dir", m.cache_dir.string());  // a resumed run finds its settled bed there
    if (vtk) vtk->save(w);
  };
  ro.checkpoints = plan;
  const auto t0 = std::chrono::steady_clock::now();
  const BedRunResult r = write_bed_series(m, b, pr.drive, duration, dir / "bed.csv", ro);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  scenario.write();
  if (vtk) vtk->finish();
  drop_unscheduled_checkpoint(plan, r.interrupted);
  print_startup(r.report, m.sim.dt_s);
  if (r.resumed_at_step > 0)
    fmt::print("resumed at step {} (t = {:.9g} s)\n", r.resumed_at_step, static_cast<double>(r.resumed_at_step) * m.sim.dt_s);
  if (r.checkpoints > 0) fmt::print("checkpoint at step {} in {}\n", r.steps, escape::path(plan.file));
  const double gamma = drive_gamma(s.amplitude_m, f, m.sim.gravity_m_s2);
  fmt::print(
      "bed driven at f = {:g} Hz, A = {:g} m (Gamma = {:.4f}, envelope {:g} periods), {:g} s: {} periods to "
      "{} ({} steps, {:.2f} s)\n",
      f, s.amplitude_m, gamma, o.ramp_periods, duration, r.periods.size(), escape::path(dir / "bed.csv"), r.steps, wall);
  fmt::print("top layer: {} grains; settled z_cm = {:.6g} m\n", r.top_layer_grains, r.settled_com_height_m);
  if (vtk) fmt::print("{} ParaView frames to {}\n", vtk->frames(), escape::path(vtk->pvd_path()));
  json::Object info;
  info.str("command", "run")
      .str("experiment", "bed")
      .str("version", git_describe())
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
  if (!r.interrupted) {
    const std::string table = snapshots.csv("phase", duration, 1, m.bed.dimension == 3);
    if (!table.empty()) write_file_atomically(dir / "bed_snapshots.csv", table);
    const std::string frames = movie ? film.csv("frame", duration, kMovieMaxPeriods, false) : "";
    if (!frames.empty()) write_file_atomically(dir / "bed_movie.csv", frames);
  }
  remove_earlier_outputs(dir);  // what an earlier run here wrote and this one did not (its figure: drawn anew)
  const std::string title = fmt::format("A driven bed: {} grains ({}D), f = {:g} Hz, A = {:g} m", m.bed.grains,
                                        m.bed.dimension, f, s.amplitude_m);
  write_bed_index(dir, title, {});
  if (r.interrupted) {
    fmt::print(stderr, "shakedem: interrupted; the periods up to then are kept; continue with `shakedem run --resume {}`\n",
               escape::path(dir));
    return 130;
  }
  if (!run_no_figures_ && !r.periods.empty())
    draw_bed_figures_or_explain(dir, stdout, "bed.csv", false, "bed.gp", [&] {
      auto figures = draw_bed_figures(dir, m.bed.grains, s.amplitude_m, f, gamma);
      for (const Figure& p : draw_bed_pictures(dir, used, movie, stdout)) figures.push_back(p);
      write_bed_index(dir, title, figures);
      return figures;
    });
  finish_result_folder(dir);
  return 0;
}

}  // namespace shakedem::cli
