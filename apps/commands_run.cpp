// `run` for a column (and the dispatch to the bed and the collision), and
// `run --resume DIR`, which continues a column, bed or collision run from DIR/checkpoint
// (experiment/checkpoints.hpp; docs/checkpoint.md) to the same bytes as a run
// that never stopped.
#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <optional>
#include <string>

#include "commands.hpp"
#include "shakedem/base/version.hpp"
#include "shakedem/base/escape.hpp"
#include "shakedem/base/atomic_file.hpp"
#include "shakedem/base/checkpoint.hpp"
#include "shakedem/io/frames_csv.hpp"
#include "shakedem/io/vtk.hpp"

namespace shakedem::cli {

void put_run_records(CheckpointWriter& w, std::string_view experiment, const Scenario& s, double interval_s) {
  w.put_text("run.version", git_describe());
  w.put_text("run.experiment", experiment);
  w.put_text("run.scenario", to_toml(s));
  w.put_text("run.scenario_source", s.source);
  w.put("run.checkpoint_interval_s", interval_s);
}

ColumnRun run_column(const Scenario& s, double frequency_hz, const std::filesystem::path& dir,
                     const std::vector<double>& snapshots_s, double vtk_interval_s,
                     const std::atomic<bool>* interrupted, CheckpointPlan ck, bool force) {
  const ProtocolRun pr = protocol_run(s.onset, s.amplitude_m, frequency_hz);
  // A row interval past every allowed run length once overflowed the step count into "every step".
  if (!(s.output_interval_s / s.model.sim.dt_s <= static_cast<double>(kMaxRunSteps)))
    parameter_fail("output.interval_s", s.output_interval_s, "s",
                   fmt::format("must be at most 10^12 time steps of dt = {:g} s ({:g} s)", s.model.sim.dt_s,
                               static_cast<double>(kMaxRunSteps) * s.model.sim.dt_s));
  open_result_folder(dir, ck.resume ? "--resume" : "--out", kColumnRunFolder,
                     ck.resume ? FolderOpen::resume : FolderOpen::fresh, force);
  ScenarioFile scenario(dir, s);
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
  if (ck.resume) {
    frames_text = ck.resume->text("run.frames_csv");
    frame_count = static_cast<int>(ck.resume->i64("run.frame_count"));
    if (vtk) vtk->restore(*ck.resume);
  }
  ck.add_records = [&, user = ck.add_records](CheckpointWriter& w) {
    scenario.write();
    put_run_records(w, kExperimentColumn, s, ck.interval_s);
    w.put("run.frequency_hz", frequency_hz);
    w.put("run.snapshots_s", snapshots_s);
    w.put("run.vtk_interval_s", vtk_interval_s);
    w.put_text("run.frames_csv", frames_text);
    w.put_int("run.frame_count", frame_count);
    if (vtk) vtk->save(w);
    if (user) user(w);
  };
  const auto t0 = std::chrono::steady_clock::now();
  ColumnRun out;
  out.series = write_time_series(s, pr.drive, s.onset.duration_s, dir / "series.csv", interrupted, requests, ck);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  scenario.write();
  if (!snapshots_s.empty()) write_file_atomically(dir / "frames.csv", frames_text);
  if (vtk) vtk->finish();
  drop_unscheduled_checkpoint(ck, out.series.interrupted);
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
  r.version = git_describe();
  write_file_atomically(dir / "run.json", run_summary_json(r));
  return out;
}

namespace {

// What `run` prints after a column run, and its exit code.
int finish_column(const ColumnRun& run, const std::filesystem::path& dir, double dt_s, bool figures) {
  const SeriesSummary& sum = run.series;
  remove_earlier_outputs(dir);  // what an earlier run here wrote and this one did not (its figures: drawn anew)
  print_startup(sum.report, dt_s);
  if (sum.resumed_at_step > 0)
    fmt::print("resumed at step {} (t = {:.9g} s)\n", sum.resumed_at_step,
               static_cast<double>(sum.resumed_at_step) * dt_s);
  fmt::print("{} rows to {}\n", sum.rows, escape::path(dir / "series.csv"));
  if (run.summary.snapshot_frames > 0)
    fmt::print("{} snapshots to {}\n", run.summary.snapshot_frames, escape::path(dir / "frames.csv"));
  if (run.summary.vtk_frames > 0)
    fmt::print("{} ParaView frames to {}\n", run.summary.vtk_frames, escape::path(dir / run.summary.vtk_pvd));
  if (sum.checkpoints > 0) fmt::print("checkpoint at step {} in {}\n", sum.steps, escape::path(dir / "checkpoint"));
  if (sum.first_separation.detached)
    fmt::print("top grain first separated at t = {:.6f} s (phase {:.3f} rad, plate acceleration {:.4f} m/s^2)\n",
               sum.first_separation.time_s, sum.first_separation.phase_rad,
               sum.first_separation.plate_acceleration_m_s2);
  else
    fmt::print("top grain never separated\n");
  if (sum.interrupted) {
    fmt::print(stderr,
               "shakedem: interrupted; the rows up to then are kept; continue with `shakedem run --resume {}`\n",
               escape::path(dir));
    return 130;
  }
  print_figures(draw_or_explain(dir, std::nullopt, figures));
  finish_result_folder(dir);
  return 0;
}

// The run's duration in a scenario: the column's or the bed's [s].
double& run_duration(Scenario& s) { return s.experiment == kExperimentBed ? s.bed_run.duration_s : s.onset.duration_s; }

// The default snapshots (no --snapshots): the paper's times within the run's
// duration; a run resumed to a longer one takes those it now reaches, as one run would.
std::vector<double> default_snapshots(double duration_s) {
  std::vector<double> out;
  for (double t : paper_snapshot_times())
    if (t <= duration_s) out.push_back(t);
  return out;
}
constexpr const char* kDefaultSnapshotsRecord = "run.snapshots_default";
void mark_default_snapshots(CheckpointPlan& plan) {
  plan.add_records = [](CheckpointWriter& w) { w.put_int(kDefaultSnapshotsRecord, 1); };
}

}  // namespace

CheckpointPlan Commands::checkpoint_plan(const std::filesystem::path& dir) const {
  CheckpointPlan plan;
  plan.file = dir / "checkpoint";
  if (o_run_checkpoint_->count() > 0) {
    require_positive("--checkpoint-interval", run_checkpoint_s_, "s");
    plan.interval_s = run_checkpoint_s_;
  }
  return plan;
}

double Commands::derive_from_gamma(Scenario& s) const {
  if (o_run_gamma_->count() == 0) return 0.0;
  const bool f_given = o_run_frequency_->count() > 0, a_given = run_sc_.o_amplitude->count() > 0;
  if (f_given == a_given)
    throw ParameterError(fmt::format("--gamma = {:g}: give it with exactly one of --frequency [Hz] and --amplitude [m] "
                                     "(the other follows from A w^2 = Gamma g); {}",
                                     run_gamma_, f_given ? "all three were given" : "neither was given"));
  require_positive("--gamma", run_gamma_, "");
  const double g = s.model.sim.gravity_m_s2;
  if (f_given) {
    const double w = 2.0 * std::numbers::pi * run_frequency_hz_;
    s.amplitude_m = run_gamma_ * g / (w * w);  // recorded in scenario.toml as plate.amplitude_m
    if (!(s.amplitude_m > 0.0 && std::isfinite(s.amplitude_m)))
      parameter_fail("--gamma", run_gamma_, "",
                     fmt::format("with --frequency = {:g} Hz gives A = {:g} m; must give a finite A > 0",
                                 run_frequency_hz_, s.amplitude_m));
    fmt::print(stderr, "shakedem: --gamma {:g} at --frequency {:g} Hz: A = Gamma g / w^2 = {:.6g} m (g = {:g} m/s^2)\n",
               run_gamma_, run_frequency_hz_, s.amplitude_m, g);
    return 0.0;
  }
  const double f = std::sqrt(run_gamma_ * g / s.amplitude_m) / (2.0 * std::numbers::pi);
  if (!(f > 0.0 && std::isfinite(f)))
    parameter_fail("--gamma", run_gamma_, "",
                   fmt::format("with --amplitude = {:g} m gives f = {:g} Hz; must give a finite f > 0", s.amplitude_m, f));
  fmt::print(stderr, "shakedem: --gamma {:g} at --amplitude {:g} m: f = sqrt(Gamma g / A) / 2 pi = {:.6g} Hz (g = {:g} m/s^2)\n",
             run_gamma_, s.amplitude_m, f, g);
  return f;
}

int Commands::run_series() {
  if (o_run_resume_->count() > 0) return resume_run();
  if (o_run_out_->count() == 0) throw ParameterError("--out: required (the output folder DIR), or --resume DIR");
  if (collision_file(run_sc_, run_bed_)) return run_collision();
  run_bed_.resolve(run_sc_);
  run_bed_.validate(run_sc_, o_run_snapshots_);
  Scenario s = run_sc_.load(true, run_bed_.bed());
  if (o_run_integrator_->count() > 0) {
    if (run_integrator_ != "gear5" && run_integrator_ != "velocity_verlet")
      keyword_fail("--integrator", run_integrator_, "must be one of gear5, velocity_verlet");
    s.model.sim.integrator = run_integrator_;  // recorded in scenario.toml as [integrator] kind
  }
  const double derived_f = derive_from_gamma(s);
  if (run_bed_.bed()) {
    if (derived_f > 0.0) s.bed_run.frequency_hz = derived_f;  // recorded in scenario.toml
    return run_bed_series(s, checkpoint_plan(run_out_));
  }
  if (run_movie_)
    throw ParameterError("--movie: only with a bed run (--scenario bed or a bed scenario file); a column's pictures "
                         "are DIR/snapshots.png");
  if (derived_f > 0.0) run_frequency_hz_ = derived_f;  // recorded in run.json
  if (o_run_frequency_->count() == 0 && derived_f == 0.0)
    throw ParameterError("--frequency: required for a column run (the drive frequency f [Hz], > 0; or --gamma with "
                         "--amplitude)");
  if (run_sc_.o_duration->count() == 0)
    throw ParameterError("--duration: required for a column run (the run length [s], > 0)");
  check_drive_frequency("--frequency", run_frequency_hz_, dt_name(run_sc_.o_dt), s.model.sim.dt_s);
  check_plate_speed(amplitude_name(run_sc_.o_amplitude), s.amplitude_m, "--frequency", run_frequency_hz_,
                    s.model.column.material);
  warn_magnitude("--frequency", run_frequency_hz_, Magnitude::frequency);
  warn_gamma(amplitude_name(run_sc_.o_amplitude), s.amplitude_m, "--frequency", run_frequency_hz_,
             s.model.sim.gravity_m_s2);
  if (s.onset.ramp_time_s > 0.0) try {
      require_ramp_seconds(s.onset, run_frequency_hz_, "--frequency");
    } catch (const ParameterError& e) {
      rethrow_named(e, {{"onset.ramp_time_s", run_sc_.o_ramp}});
    }
  const double duration = s.onset.duration_s;
  std::vector<double> snapshots;
  if (o_run_snapshots_->count() > 0) {
    for (double t : run_snapshots_)
      if (!(t >= 0.0 && t <= duration))
        parameter_fail("--snapshots", t, "s", fmt::format("each must be in [0, --duration = {:g} s]", duration));
    snapshots = run_snapshots_;
  } else {
    snapshots = default_snapshots(duration);
  }
  const double vtk_interval = !run_vtk_                         ? 0.0
                              : o_run_vtk_interval_->count() > 0 ? run_vtk_interval_s_
                                                                 : default_vtk_interval(run_frequency_hz_, s.model.sim.dt_s);
  if (run_vtk_) check_vtk_interval(vtk_interval, s.model.sim.dt_s, duration);
  const std::filesystem::path dir(run_out_);
  CheckpointPlan plan = checkpoint_plan(dir);
  (void)Checkpointer(plan, s.model.sim.dt_s);  // its interval checked before the folder is made
  if (o_run_snapshots_->count() == 0) mark_default_snapshots(plan);
  say_magnitude_warnings();
  const ColumnRun run = run_column(s, run_frequency_hz_, dir, snapshots, vtk_interval,
                                   &interrupted_, plan, force_);
  return finish_column(run, dir, s.model.sim.dt_s, !run_no_figures_);
}

int Commands::resume_run() {
  const std::filesystem::path dir(run_resume_);
  const std::filesystem::path file = dir / "checkpoint";
  // Only what leaves the bits alone may be given again.
  for (const CLI::Option* o : run_->get_options()) {
    if (o->count() == 0 || o == o_run_resume_ || o == run_sc_.o_duration || o == o_run_checkpoint_ ||
        o == run_bed_.o_threads || o->get_name() == "--no-figures" || o->get_name() == "--cache-dir" || o->get_name() == "--style")
      continue;
    if (o == o_run_out_ && std::filesystem::path(run_out_) == dir) continue;
    throw ParameterError(
        fmt::format("{}: not with --resume (the run continues with the settings in {}; allowed: --duration, "
                    "--checkpoint-interval, --threads, --cache-dir, --no-figures, --style)",
                    o->get_name().empty() ? "the scenario file" : o->get_name(), file.string()));
  }
  if (!std::filesystem::is_regular_file(file))
    throw ParameterError(
        fmt::format("--resume = {}: no checkpoint in it (a run writes DIR/checkpoint with "
                    "--checkpoint-interval, or when it is interrupted)",
                    dir.string()));
  const CheckpointReader r = CheckpointReader::load(file);
  if (r.text("run.version") != git_describe())
    r.fail(fmt::format("written by shakedem {}, this is {}: continue it with that version (the bits depend on it)",
                       r.text("run.version"), git_describe()));
  Scenario s = parse_scenario(r.text("run.scenario"), file.string());
  s.source = r.text("run.scenario_source");
  // The folder's scenario.toml must be the same run (a resumed run may have
  // changed only its duration).
  {
    Scenario folder = load_scenario(dir / "scenario.toml");
    run_duration(folder) = run_duration(s);
    folder.model.sim.threads = s.model.sim.threads;
    folder.source = s.source;
    if (to_toml(folder) != to_toml(s))
      throw ParameterError(
          fmt::format("--resume = {}: its scenario.toml is not the scenario of its checkpoint (edited "
                      "since?); restore it or start a new run",
                      dir.string()));
  }
  const std::string experiment = r.text("run.experiment");
  if (experiment == kExperimentCollision) {
    if (run_sc_.o_duration->count() > 0)
      throw ParameterError(fmt::format("--duration: not with a collision run ({} continues the impact speeds of its "
                                       "scenario; a collision has no duration)",
                                       file.string()));
    CheckpointPlan plan = checkpoint_plan(dir);
    if (o_run_checkpoint_->count() == 0) plan.interval_s = r.f64("run.checkpoint_interval_s");
    plan.resume = &r;
    const std::size_t done = r.f64s("collision.speed_m_s").size();
    fmt::print(stderr, "shakedem: resuming {} after {} of {} collisions\n", escape::path(dir), done,
               s.collision.speeds().size());
    run_out_ = dir.string();
    return collision_experiment(s, &run_out_, false, !run_no_figures_, plan);
  }
  const double saved_at = static_cast<double>(r.i64("sim.step")) * r.f64("sim.dt_s");
  if (run_sc_.o_duration->count() > 0) {
    require_positive("--duration", run_sc_.duration_s, "s");
    if (!(run_sc_.duration_s >= saved_at))
      parameter_fail("--duration", run_sc_.duration_s, "s",
                     fmt::format("the total from t = 0: must be >= the checkpoint's time {:.9g} s", saved_at));
    run_duration(s) = run_sc_.duration_s;
  }
  CheckpointPlan plan = checkpoint_plan(dir);
  if (o_run_checkpoint_->count() == 0) plan.interval_s = r.f64("run.checkpoint_interval_s");
  plan.resume = &r;
  if (run_bed_.o_threads->count() > 0) {
    check_threads(run_bed_.threads);
    s.model.sim.threads = run_bed_.threads;
  }
  fmt::print(stderr, "shakedem: resuming {} from t = {:.9g} s to {:.9g} s\n", escape::path(dir), saved_at, run_duration(s));
  if (experiment == kExperimentBed) {
    run_out_ = dir.string();
    if (run_bed_.o_cache_dir->count() == 0 && r.has("run.cache_dir")) run_bed_.cache_dir = r.text("run.cache_dir");
    return run_bed_series(s, plan);
  }
  if (experiment != kExperimentColumn)
    r.fail(fmt::format("run.experiment = {}: this shakedem resumes column, bed and collision runs", experiment));
  std::vector<double> snapshots = r.f64s("run.snapshots_s");
  if (r.has(kDefaultSnapshotsRecord)) {
    snapshots = default_snapshots(run_duration(s));
    mark_default_snapshots(plan);
  }
  const ColumnRun run =
      run_column(s, r.f64("run.frequency_hz"), dir, snapshots, r.f64("run.vtk_interval_s"), &interrupted_, plan);
  return finish_column(run, dir, s.model.sim.dt_s, !run_no_figures_);
}

}  // namespace shakedem::cli
