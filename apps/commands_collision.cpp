// The collision's commands: `collide [FILE.toml] [options]` (the options
// override the file) and `run COLLISION.toml --out DIR`. Both simulate the
// scenario's impact speeds one after the other; with a folder they write
// scenario.toml (everything used, rereadable), run.json, collision.csv,
// collision_theory.csv (hertz_brilliantov), the figure and index.html.
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>

#include "commands.hpp"
#include "shakedem/base/version.hpp"
#include "shakedem/base/escape.hpp"
#include "report_collision.hpp"
#include "shakedem/base/atomic_file.hpp"
#include "shakedem/base/checkpoint.hpp"
#include "shakedem/io/collision_table.hpp"
#include "shakedem/io/gnuplot.hpp"
#include "shakedem/io/json.hpp"
#include "shakedem/io/run_summary.hpp"

namespace shakedem::cli {

namespace {
bool given(const CLI::Option* o) { return o && o->count() > 0; }
}  // namespace

void GrainOptions::apply_to(Scenario& s) const {
  if (given(o_radius)) require_positive("--radius", radius_m, "m"), s.collision.radius_m = radius_m;
  Material& m = s.model.column.material;
  if (given(o_young)) m.young_pa = material.young_pa;
  if (given(o_poisson)) m.poisson = material.poisson;
  if (given(o_density)) m.density_kg_m3 = material.density_kg_m3;
  if (given(o_young) || given(o_poisson) || given(o_density)) validate_material_options(m);
  ContactSpec& c = s.model.sim.contact;
  if (given(o_normal)) c.normal = contact.normal;
  if (given(o_stiffness)) c.stiffness_n_m = contact.stiffness_n_m;
  if (given(o_law_restitution)) {
    c.restitution = contact.restitution;
    if (c.normal == LinearDashpot::keyword) s.restitution = contact.restitution;  // the scenario's key of that law
  }
  if (given(o_no_clamp)) c.clamp_attractive = !no_clamp;
  if (given(o_integrator)) s.model.sim.integrator = integrator;
  if (given(o_gear_c0)) s.model.sim.gear_c0 = gear_c0;
  if (given(o_dt)) require_non_negative("--dt", dt_s, "s"), s.model.sim.dt_s = dt_s;
}

namespace {

// The scenario as run, rereadable: a restitution at a reference speed is
// already A_d (hertz_brilliantov); linear_dashpot's restitution is its own.
Scenario collision_used(const Scenario& s) {
  Scenario used = s;
  const ContactSpec& c = s.model.sim.contact;
  used.restitution = c.normal == LinearDashpot::keyword ? c.restitution : 0.0;
  return used;
}

void print_collision(const CollisionSpec& spec, const CollisionPoint& p) {
  const bool clamp = spec.contact.clamp_attractive;
  fmt::print("head-on collision of two grains, R = {:g} m, v = {:g} m/s, normal law {} ({}), dt = {:.3g} s\n",
             spec.radius_m, p.speed_m_s, spec.contact.normal, clamp ? "clamped" : "unclamped", p.sim.dt_s);
  fmt::print("  restitution      {:.6f}\n  contact time     {:.6g} s\n  max overlap      {:.6g} m\n", p.sim.restitution,
             p.sim.contact_time_s, p.sim.max_overlap_m);
  if (p.has_theory) {
    fmt::print("theory (scaled equation, a = A_d (rho/m_eff)^(2/5) v^(1/5) = {:.5g}):\n", p.damping_parameter_a);
    fmt::print("  restitution      {:.6f}\n  contact time     {:.6g} s\n  max overlap      {:.6g} m\n",
               p.theory.restitution, p.theory.contact_time, p.theory.max_overlap);
  }
}

// Several speeds: one line each.
void print_collision_table(const Scenario& s, const std::vector<CollisionPoint>& points) {
  const ContactSpec& c = s.model.sim.contact;
  fmt::print("head-on collisions of two grains, R = {:g} m, normal law {} ({}), {} impact speeds\n",
             s.collision.radius_m, c.normal, c.clamp_attractive ? "clamped" : "unclamped", points.size());
  fmt::print("  {:>12} {:>12} {:>12} {:>14} {:>14} {:>10}\n", "v [m/s]", "restitution", "theory", "contact [s]",
             "theory [s]", "dt [s]");
  // A law without a theory: "-" in its columns.
  auto theory = [](double v, const char* spec) { return std::isfinite(v) ? fmt::format(fmt::runtime(spec), v) : "-"; };
  for (const CollisionPoint& p : points)
    fmt::print("  {:12.6g} {:12.6f} {:>12} {:14.6g} {:>14} {:10.3g}\n", p.speed_m_s, p.sim.restitution,
               theory(p.theory.restitution, "{:.6f}"), p.sim.contact_time_s, theory(p.theory.contact_time, "{:.6g}"),
               p.sim.dt_s);
}

// DIR/run.json: the run's facts and, for one speed, its numbers.
std::string collision_run_json(const Scenario& s, const std::vector<CollisionPoint>& points, double wall_s,
                               bool interrupted) {
  const ContactSpec& c = s.model.sim.contact;
  double v_min = INFINITY, v_max = 0, e_min = INFINITY, e_max = 0, deviation = 0;
  long steps = 0;
  bool theory = !points.empty();
  for (const CollisionPoint& p : points) {
    v_min = std::min(v_min, p.speed_m_s), v_max = std::max(v_max, p.speed_m_s);
    e_min = std::min(e_min, p.sim.restitution), e_max = std::max(e_max, p.sim.restitution);
    steps += p.sim.steps;
    theory = theory && p.has_theory;
    if (p.has_theory) deviation = std::max(deviation, std::abs(p.sim.restitution - p.theory.restitution));
  }
  json::Object j;
  j.str("command", "run")
      .str("experiment", "collision")
      .str("version", git_describe())
      .str("date_utc", utc_now())
      .str("normal", c.normal)
      .boolean("clamp_attractive", c.clamp_attractive)
      .num("radius_m", s.collision.radius_m)
      .str("integrator", s.model.sim.integrator)
      .integer("speeds", static_cast<long long>(points.size()))
      .num("speed_min_m_s", v_min)
      .num("speed_max_m_s", v_max)
      .num("restitution_min", e_min)
      .num("restitution_max", e_max)
      .num("max_restitution_deviation_from_theory", theory ? deviation : NAN);
  if (points.size() == 1) {
    const CollisionPoint& p = points.front();
    j.num("speed_m_s", p.speed_m_s)
        .num("restitution", p.sim.restitution)
        .num("restitution_theory", p.theory.restitution)
        .num("contact_time_s", p.sim.contact_time_s)
        .num("contact_time_theory_s", p.theory.contact_time)
        .num("max_overlap_m", p.sim.max_overlap_m)
        .num("max_overlap_theory_m", p.theory.max_overlap)
        .num("damping_parameter_a", p.damping_parameter_a)
        .num("dt_s", p.sim.dt_s);
  }
  j.integer("steps", steps)
      .boolean("interrupted", interrupted)
      .num("wall_time_s", wall_s)
      .str("scenario", "scenario.toml")
      .str("table", "collision.csv");
  return j.str() + "\n";
}

}  // namespace

bool Commands::collision_file(const ScenarioOptions& so, const BedOptions& bed) const {
  return bed.scenario.empty() && !so.file.empty() && load_scenario(so.file).is_collision();
}

namespace {

// The finished points into a collision checkpoint's records, and back
// (docs/checkpoint.md, "The collision").
void put_points(CheckpointWriter& w, const std::vector<CollisionPoint>& points) {
  const CollisionColumns c = to_columns(points);
  w.put("collision.speed_m_s", c.speed_m_s);
  w.put("collision.restitution", c.restitution);
  w.put("collision.contact_time_s", c.contact_time_s);
  w.put("collision.max_overlap_m", c.max_overlap_m);
  w.put("collision.dt_s", c.dt_s);
  w.put_int("collision.steps", c.steps);
  w.put_int("collision.has_theory", c.has_theory);
  w.put("collision.damping_parameter_a", c.damping_parameter_a);
  w.put("collision.theory_restitution", c.theory_restitution);
  w.put("collision.theory_contact_time_s", c.theory_contact_time_s);
  w.put("collision.theory_max_overlap_m", c.theory_max_overlap_m);
}

std::vector<CollisionPoint> points_of(const CheckpointReader& r, const std::vector<double>& speeds) {
  CollisionColumns c;
  c.speed_m_s = r.f64s("collision.speed_m_s");
  const std::size_t n = c.speed_m_s.size();
  if (n > speeds.size())
    r.fail(fmt::format("{} finished collisions, more than the scenario's {} impact speeds", n, speeds.size()));
  for (std::size_t i = 0; i < n; ++i)
    if (!(c.speed_m_s[i] == speeds[i]))
      r.fail(fmt::format("finished collision {} at {:g} m/s, the scenario's speed {} is {:g} m/s", i + 1,
                         c.speed_m_s[i], i + 1, speeds[i]));
  c.restitution = r.f64s("collision.restitution", n);
  c.contact_time_s = r.f64s("collision.contact_time_s", n);
  c.max_overlap_m = r.f64s("collision.max_overlap_m", n);
  c.dt_s = r.f64s("collision.dt_s", n);
  c.steps = r.i64s("collision.steps", n);
  c.has_theory = r.i64s("collision.has_theory", n);
  c.damping_parameter_a = r.f64s("collision.damping_parameter_a", n);
  c.theory_restitution = r.f64s("collision.theory_restitution", n);
  c.theory_contact_time_s = r.f64s("collision.theory_contact_time_s", n);
  c.theory_max_overlap_m = r.f64s("collision.theory_max_overlap_m", n);
  for (std::size_t i = 0; i < n; ++i)
    if (!(c.steps[i] >= 0 && c.steps[i] <= static_cast<std::int64_t>(kMaxCollisionSteps)))
      r.fail(fmt::format("record collision.steps: {} steps for collision {}, allowed 0 to {:g}", c.steps[i], i + 1,
                         kMaxCollisionSteps));
  return from_columns(c);
}

}  // namespace

int Commands::collision_experiment(const Scenario& s, const std::string* out, bool json, bool figures,
                                   CheckpointPlan ck) {
  const Scenario used = collision_used(s);
  const std::filesystem::path dir = out ? *out : "";
  if (out) {  // before simulating: a bad folder fails at once
    open_result_folder(dir, ck.resume ? "--resume" : "--out", kCollisionRunFolder,
                       ck.resume ? FolderOpen::resume : FolderOpen::fresh, force_);
    write_file_atomically(dir / "scenario.toml", to_toml(used));
  } else {
    ck = {};
  }
  const std::vector<double> speeds = used.collision.speeds();
  std::vector<CollisionPoint> points;
  double wall_before = 0.0;
  if (ck.resume) {
    points = points_of(*ck.resume, speeds);
    wall_before = ck.resume->f64("collision.wall_time_s");
  }
  bool interrupted = false;
  int checkpoints = 0;
  const auto t0 = std::chrono::steady_clock::now();
  const auto wall = [&] { return wall_before + std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
  const auto save = [&] {
    CheckpointWriter w;
    put_run_records(w, kExperimentCollision, used, ck.interval_s);
    put_points(w, points);
    w.put("collision.wall_time_s", wall());
    w.save(ck.file);
    ++checkpoints;
  };
  double since_checkpoint_s = 0.0;  // simulated time of the collisions since the last [s]
  for (std::size_t i = points.size(); i < speeds.size(); ++i) {
    if (interrupted_.load()) {
      interrupted = true;
      break;
    }
    CollisionSpec spec = collision_spec(used, speeds[i]);
    spec.interrupted = &interrupted_;
    CollisionPoint p = collide_with_theory(spec);
    if (p.sim.interrupted) {  // this speed is simulated again from its start on resume
      interrupted = true;
      break;
    }
    points.push_back(p);
    if (json) fmt::print("{}\n", collision_json(spec, points.back()).str());
    since_checkpoint_s += static_cast<double>(p.sim.steps) * p.sim.dt_s;
    if (ck.active() && ck.interval_s > 0.0 && since_checkpoint_s >= ck.interval_s && i + 1 < speeds.size()) {
      save();
      since_checkpoint_s = 0.0;
    }
  }
  if (ck.active() && (interrupted || ck.interval_s > 0.0)) save();
  drop_unscheduled_checkpoint(ck, interrupted);
  const double wall_s = wall();
  if (!json && points.size() == 1)
    print_collision(collision_spec(used, points[0].speed_m_s), points[0]);
  else if (!json)
    print_collision_table(used, points);
  if (out) {
    std::FILE* info = json ? stderr : stdout;  // --json: stdout holds the JSON alone
    write_file_atomically(dir / "collision.csv", collision_csv(points));
    const bool theory = used.model.sim.contact.normal == HertzBrilliantov::keyword;
    if (theory) write_file_atomically(dir / "collision_theory.csv", collision_theory_csv(used));
    write_file_atomically(dir / "run.json", collision_run_json(used, points, wall_s, interrupted));
    remove_earlier_outputs(dir);  // what an earlier run here wrote and this one did not (its figure: drawn anew)
    write_collision_index(dir, used, {});
    fmt::print(info, "{} collisions to {}\n", points.size(), escape::path(dir / "collision.csv"));
    if (checkpoints > 0)
      fmt::print(info, "checkpoint after {} of {} collisions in {}\n", points.size(), speeds.size(),
                 escape::path(ck.file));
    if (figures && !interrupted) {
      try {
        const std::vector<Figure> figs = draw_collision_figures(dir, used);
        write_collision_index(dir, used, figs);
        for (const Figure& f : figs)
          fmt::print(info, "figure {}.png, {}.svg: {}\n", escape::path(dir / f.name), escape::path(dir / f.name), f.title);
      } catch (const ToolError& e) {
        throw ToolError(fmt::format("{}\ncollision.csv in {} is saved; redraw with `shakedem plot {}`", e.what(),
                                    dir.string(), dir.string()));
      }
    }
    fmt::print(info, "report {}\n", escape::path(dir / "index.html"));
  }
  if (interrupted) {
    if (out)
      fmt::print(stderr,
                 "shakedem: interrupted; the collisions up to then are kept; continue with `shakedem run "
                 "--resume {}`\n",
                 escape::path(dir));
    else
      fmt::print(stderr, "shakedem: interrupted; the collisions up to then are kept\n");
    return 130;
  }
  if (out) finish_result_folder(dir);
  return 0;
}

int Commands::collide() {
  Scenario s = collide_file_.empty() ? default_collision_scenario() : load_scenario(collide_file_);
  if (!s.is_collision())
    throw ParameterError(
        fmt::format("scenario = {}: holds a {} ([experiment] kind = \"{}\"); collide reads a "
                    "collision scenario (see `shakedem scenario collision`)",
                    collide_file_, s.experiment, s.experiment));
  collide_opts_.apply_to(s);
  if (given(o_collide_speed_)) {
    require_positive("--speed", collide_speed_, "m/s");
    s.collision.speed_m_s = collide_speed_;
    s.collision.speeds_m_s.clear();  // one speed
  }
  if (given(o_collide_speeds_)) {
    if (collide_speeds_.size() > kMaxCollisionSpeeds)
      throw ParameterError(
          fmt::format("--speeds: {} speeds; at most {} allowed", collide_speeds_.size(), kMaxCollisionSpeeds));
    for (double v : collide_speeds_) require_positive("--speeds", v, "m/s");
    s.collision.speeds_m_s = collide_speeds_;
  }
  if (given(o_collide_diss_)) {
    require_non_negative("--dissipation", collide_opts_.contact.dissipation_s, "s");
    s.model.sim.contact.dissipation_s = collide_opts_.contact.dissipation_s;
    if (s.model.sim.contact.normal != LinearDashpot::keyword) s.restitution = 0.0;  // A_d given directly
  }
  try {
    finalize(s);
  } catch (const ParameterError& e) {
    rethrow_named(e, {{"collision.speeds_m_s", o_collide_speeds_}, {"collision.speed_m_s", o_collide_speed_},
                      {"collision.radius_m", collide_opts_.o_radius}, {"grains.young_pa", collide_opts_.o_young},
                      {"grains.density_kg_m3", collide_opts_.o_density},
                      {"contact.dissipation_s", o_collide_diss_}, {"integrator.dt_s", collide_opts_.o_dt},
                      {"integrator.gear_c0", collide_opts_.o_gear_c0}});
  }
  CheckpointPlan plan;
  if (given(o_collide_out_)) plan.file = std::filesystem::path(collide_out_) / "checkpoint";
  return collision_experiment(s, given(o_collide_out_) ? &collide_out_ : nullptr, collide_json_, !collide_no_figures_,
                              plan);
}

int Commands::run_collision() {
  for (const CLI::Option* o : run_->get_options())
    if (o->count() > 0 && o->get_name() != "scenario" && o->get_name() != "--out" && o->get_name() != "--no-figures" &&
        o->get_name() != "--style" && o != o_run_checkpoint_)
      throw ParameterError(
          fmt::format("{}: not an option of a collision run ({} holds a collision; its speeds and "
                      "grains are its [collision] keys, and `shakedem collide {} --speed V --out "
                      "DIR` overrides them)",
                      o->get_name(), run_sc_.file, run_sc_.file));
  Scenario s = load_scenario(run_sc_.file);
  finalize(s);
  return collision_experiment(s, &run_out_, false, !run_no_figures_, checkpoint_plan(run_out_));
}

}  // namespace shakedem::cli
