// `states [FILE.toml] --gamma LIST|START:STOP:STEP (--frequency HZ | --amplitude M)
// --out DIR [--jobs N]`: the column past its onset, one point per Gamma
// (experiment/states/states.hpp), in parallel; DIR/states.csv and
// DIR/takeoff.csv rewritten after every finished point (io/states_table.hpp),
// DIR/scenario.toml and DIR/states_plan.txt (what a rerun must match to keep
// the finished points), the figures and index.html (report_states.hpp).
#include <exception>

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <numbers>
#include <set>

#include "commands.hpp"
#include "shakedem/base/version.hpp"
#include "shakedem/base/escape.hpp"
#include "report.hpp"
#include "report_states.hpp"
#include "shakedem/base/atomic_file.hpp"
#include "shakedem/base/parse.hpp"
#include "shakedem/io/gnuplot.hpp"
#include "shakedem/io/plot.hpp"
#include "shakedem/io/point_pool.hpp"
#include "shakedem/io/states_table.hpp"
#include "shakedem/io/surface_csv.hpp"
#include "shakedem/io/vtk.hpp"

namespace shakedem::cli {

void StatesArgs::add_to(CLI::App& cmd) {
  cmd.add_option("scenario", file, "column or bed scenario TOML file (default: the paper's Table 1)");
  cmd.add_option("--gamma", gamma,
                 "Gamma = A w^2 / g [-]: a comma-separated list, or START:STOP:STEP (STOP included)")
      ->required();
  o_frequency = cmd.add_option("--frequency", frequency,
                               "hold the drive frequency f [Hz]; A = Gamma g / w^2 (a list or START:STOP:STEP: an axis)");
  o_amplitude = cmd.add_option("--amplitude", amplitude,
                               "hold the plate amplitude A [m]; f = sqrt(Gamma g / A) / 2 pi (a list or range: an axis)");
  o_balls = cmd.add_option("--balls", balls,
                           "column: its number of grains N, a list or START:STOP:STEP (default: the scenario's)");
  o_grains = cmd.add_option("--grains", grains,
                            "bed: its number of grains N (its depth), a list or START:STOP:STEP (default: its [bed] grains)");
  cmd.add_option("--cache-dir", cache_dir, kCacheDirHelp);
  o_dt = cmd.add_option("--dt", dt_s, "time step [s] (default: the scenario's)");
  cmd.add_option("--ramp-periods", options.ramp_periods, "drive envelope [drive periods]")->capture_default_str();
  cmd.add_option("--transient-periods", options.transient_periods, "then unobserved [drive periods]")
      ->capture_default_str();
  cmd.add_option("--observe-periods", options.observe_periods, "then observed, a multiple of 4 [drive periods]")
      ->capture_default_str();
  cmd.add_option("--stress-samples", options.stress_samples_per_period,
                 "bed: samples of the contact stress per drive period, at most 64 (0: none; a gas needs them "
                 "closer than its contact time)")
      ->capture_default_str();
  cmd.add_option("--out", out, "output folder DIR (states.csv, takeoff.csv, the figure)")->required();
  cmd.add_option("--jobs", jobs, "worker threads (default: all cores)");
  cmd.add_flag("--no-figures", no_figures, "do not draw the figure (gnuplot)");
  add_force_flag(cmd, force);
}

namespace {

constexpr std::size_t kMaxStatePoints = 10000;

// One axis of the grid: `option`'s comma-separated list or START:STOP:STEP (STOP
// included), each value in (lo, hi] [unit], integers if `integer`; no value twice.
std::vector<double> axis_grid(const char* option, const std::string& text, double lo, double hi, const char* unit,
                              bool integer) {
  const char* form = integer ? "a list 2,20 or START:STOP:STEP" : "a list 1,2.5,3 or START:STOP:STEP";
  const auto number = [&](std::string_view s) {
    try {
      return parse_double(s);
    } catch (const std::invalid_argument&) {
      throw ParameterError(fmt::format("{} = {}: \"{}\" is not a number ({})", option, text, std::string(s), form));
    }
  };
  std::vector<double> g;
  const std::vector<std::string_view> range = split_fields(text, ':');
  if (range.size() > 1) {
    if (range.size() != 3) throw ParameterError(fmt::format("{} = {}: a range is START:STOP:STEP", option, text));
    const double start = number(range[0]), stop = number(range[1]), step = number(range[2]);
    if (!(step > 0) || !(stop >= start) || !std::isfinite(start) || !std::isfinite(stop))
      throw ParameterError(fmt::format("{} = {}: needs START <= STOP and STEP > 0", option, text));
    const double count = std::floor((stop - start) / step * (1 + 1e-12) + 1e-9) + 1;
    if (!(count <= static_cast<double>(kMaxStatePoints)))
      throw ParameterError(fmt::format("{} = {}: {:g} points; at most {} allowed", option, text, count, kMaxStatePoints));
    // START + i STEP to 12 digits: 1.7, not 1.7000000000000002 (the rows' key).
    for (int i = 0; i < static_cast<int>(count); ++i)
      g.push_back(parse_double(fmt::format("{:.12g}", start + step * i)));
  } else {
    for (std::string_view v : split_fields(text)) {
      g.push_back(number(v));
      if (g.size() > kMaxStatePoints)
        throw ParameterError(fmt::format("{}: more than {} points", option, kMaxStatePoints));
    }
  }
  std::set<std::string> keys;
  for (double x : g) {
    if (!(x > lo && x <= hi) || (integer && x != std::floor(x)))
      parameter_fail(option, x, unit,
                     fmt::format("each must be {} in ({:g}, {:g}]", integer ? "an integer" : "a number", lo, hi));
    if (!keys.insert(fmt::format("{}", x)).second)
      throw ParameterError(fmt::format("{} = {}: {:g} is given twice", option, text, x));
  }
  return g;
}

}  // namespace

int Commands::states() {
  StatesArgs& a = states_args_;
  Scenario s = a.file.empty() ? default_scenario() : load_scenario(a.file);
  if (s.is_collision())
    throw ParameterError(fmt::format("scenario = {}: holds a collision, which has no states; give a column or a bed",
                                     a.file));
  const bool bed = s.is_bed();
  if (bed && a.o_balls->count() > 0)
    throw ParameterError("--balls: only for a column (a bed's size is --grains, or its [bed] grains)");
  if (!bed && a.o_grains->count() > 0)
    throw ParameterError("--grains: only for a bed (a column's size is --balls)");
  if (a.o_dt->count() > 0) require_positive("--dt", a.dt_s, "s"), s.model.sim.dt_s = a.dt_s;
  finalize(s);
  if ((a.o_frequency->count() > 0) == (a.o_amplitude->count() > 0))
    throw ParameterError("--frequency or --amplitude: give exactly one (the drive parameter held along the grid)");
  const bool hold_f = a.o_frequency->count() > 0;
  validate(a.options);
  check_jobs(a.jobs);
  const std::vector<double> gammas = axis_grid("--gamma", a.gamma, 0, 1000, "", false);
  const std::vector<double> held = hold_f ? axis_grid("--frequency", a.frequency, 0, 1e6, "Hz", false)
                                          : axis_grid("--amplitude", a.amplitude, 0, 1e3, "m", false);
  warn_magnitude("--gamma", *std::max_element(gammas.begin(), gammas.end()), Magnitude::gamma);
  if (hold_f)
    warn_magnitude("--frequency", *std::max_element(held.begin(), held.end()), Magnitude::frequency);
  else
    warn_magnitude("--amplitude", *std::max_element(held.begin(), held.end()), Magnitude::amplitude);
  const std::vector<double> sizes = [&] {
    if (a.o_balls->count() > 0) return axis_grid("--balls", a.balls, 0, kMaxColumnBalls, "", true);
    if (a.o_grains->count() > 0) return axis_grid("--grains", a.grains, 0, kMaxBedGrains, "", true);
    return std::vector<double>{};
  }();
  if (gammas.size() * held.size() * std::max<std::size_t>(1, sizes.size()) > kMaxStatePoints)
    throw ParameterError(fmt::format("--gamma x --{} x --{}: {} x {} x {} points; at most {} allowed",
                                     hold_f ? "frequency" : "amplitude", bed ? "grains" : "balls", gammas.size(),
                                     held.size(), std::max<std::size_t>(1, sizes.size()), kMaxStatePoints));
  const double g = s.model.sim.gravity_m_s2;
  // The systems: one per grain count (a bed settles each once, when first needed).
  struct System {
    int grains = 0;
    Scenario column;
    BedModel model;
    SettledBed settled;
    std::once_flag settle_once;
  };
  const BedModel base_model = [&] {
    BedOptions defaults;
    defaults.cache_dir = a.cache_dir;
    return bed ? defaults.model(s, ScenarioOptions{}) : default_bed_model();
  }();
  std::vector<std::unique_ptr<System>> systems;
  for (double n : sizes.empty() ? std::vector<double>{bed ? double(base_model.bed.grains) : double(s.model.column.balls)}
                                : sizes) {
    auto sys = std::make_unique<System>();
    sys->grains = static_cast<int>(n);
    sys->column = s;
    sys->column.model.column.balls = sys->grains;
    sys->model = base_model;
    sys->model.bed.grains = sys->grains;
    if (bed) shakedem::validate(sys->model.bed);
    systems.push_back(std::move(sys));
  }

  const std::filesystem::path dir(a.out);
  const bool writer = !is_cluster_worker();  // under mpirun only rank 0 touches the folder
  if (writer) open_result_folder(dir, "--out", kStatesFolder, FolderOpen::fresh, a.force);
  // What a rerun must match to keep the finished points (the points are the rows' keys).
  const std::string plan = fmt::format(
      "shakedem states\nversion {}\nhold {}\nramp_periods {}\ntransient_periods {}\nobserve_periods {}\n"
      "stress_samples {}\n",
      git_describe(), hold_f ? "frequency_hz" : "amplitude_m", a.options.ramp_periods,
      a.options.transient_periods, a.options.observe_periods, a.options.stress_samples_per_period);
  std::map<std::string, std::string> old_rows, old_takeoffs, old_profiles;
  if (writer && std::filesystem::exists(dir / "states_plan.txt")) {
    const std::string old = read_prefix(dir / "states_plan.txt", kMaxScenarioBytes);
    // The folder's scenario: the same text, or read back the same scenario wherever its
    // file lay (the source line) and whatever its threads and pair search (they change the
    // speed, never the numbers).
    const auto same_scenario = [&] {
      try {
        return scenario_fingerprint(load_scenario(dir / "scenario.toml")) == scenario_fingerprint(s);
      } catch (const ParameterError&) {
        return false;
      }
    };
    if (old != plan || !same_scenario())
      throw ParameterError(fmt::format("--out = {}: holds the states of another scenario, drive or version "
                                       "(its scenario.toml, states_plan.txt); choose another folder",
                                       dir.string()));
    old_rows = rows_by_point(dir / "states.csv", kStatesCsvHeader);
    old_takeoffs = rows_by_point(dir / "takeoff.csv", kTakeoffCsvHeader);
    if (bed) old_profiles = rows_by_point(dir / "profiles.csv", profiles_csv_header(a.options.field_phases));
  }
  if (writer) {
    write_file_atomically(dir / "scenario.toml", to_toml(s));
    write_file_atomically(dir / "states_plan.txt", plan);
    write_file_atomically(dir / "published_boundaries.csv", published_boundaries_csv());
  }

  // The points, Gamma fastest, then the held parameter, then the size: the finished ones
  // kept, the rest computed.
  struct Slot {
    double gamma, f, amp, held;
    System* system;
    std::string key, row, takeoffs, profiles;  // empty row: not done
  };
  std::vector<Slot> slots;
  for (const auto& sys : systems)
    for (double h : held)
      for (double gm : gammas) {
        Slot sl{gm, hold_f ? h : std::sqrt(gm * g / h) / (2 * std::numbers::pi),
                hold_f ? gm * g / std::pow(2 * std::numbers::pi * h, 2) : h, h, sys.get(), "", "", "", ""};
        sl.key = point_key(sl.gamma, sys->grains, sl.f);
        if (auto it = old_rows.find(sl.key); it != old_rows.end()) {
          sl.row = it->second;
          if (auto jt = old_takeoffs.find(sl.key); jt != old_takeoffs.end()) sl.takeoffs = jt->second;
          if (auto jt = old_profiles.find(sl.key); jt != old_profiles.end()) sl.profiles = jt->second;
        }
        slots.push_back(sl);
      }
  // The finished points of an earlier grid that this one lacks are kept, after its own.
  std::vector<Slot> earlier;
  for (const auto& [key, row] : old_rows) {
    const std::string& k = key;  // clang 14 cannot capture a structured binding
    if (std::none_of(slots.begin(), slots.end(), [&](const Slot& sl) { return sl.key == k; }))
      earlier.push_back({0, 0, 0, 0, nullptr, k, row, old_takeoffs[k], old_profiles[k]});
  }
  const auto publish = [&] {  // states.csv, the table of finished points, last
    std::string states = std::string(kStatesCsvHeader) + "\n", takeoff = std::string(kTakeoffCsvHeader) + "\n",
                profiles = profiles_csv_header(a.options.field_phases) + "\n";
    for (const std::vector<Slot>* group : {&slots, &earlier})
      for (const Slot& sl : *group) states += sl.row, takeoff += sl.takeoffs, profiles += sl.profiles;
    write_file_atomically(dir / "takeoff.csv", takeoff);
    if (bed) write_file_atomically(dir / "profiles.csv", profiles);
    write_file_atomically(dir / "states.csv", states);
  };
  std::vector<std::size_t> todo;
  for (std::size_t i = 0; i < slots.size(); ++i)
    if (slots[i].row.empty()) todo.push_back(i);
  const std::size_t reused = slots.size() - todo.size();
  // Longest first (a point lasts a number of drive periods of its grains: the lowest
  // frequency, the most grains), so that the workers finish together; the tables keep
  // the grid's order.
  std::stable_sort(todo.begin(), todo.end(), [&](std::size_t i, std::size_t j) {
    return slots[i].system->grains / slots[i].f > slots[j].system->grains / slots[j].f;
  });
  if (writer) publish();
  StatesOptions o = a.options;
  o.cancel = &interrupted_;
  // A point's result travels as text: its three tables' rows and its progress line, apart.
  constexpr char kSep = '\x1e';
  const std::string kFailed = "\x15";  // leads the text of a point whose simulation stopped: its message
  const auto compute = [&](std::size_t k) {
    if (k >= slots.size()) throw std::runtime_error("a point outside the grid: the ranks were given different grids");
    const Slot& sl = slots[k];
    System& sys = *sl.system;
    if (bed) std::call_once(sys.settle_once, [&] { sys.settled = settled_bed_logged(sys.model, &interrupted_); });
    StatePoint p;
    try {
      p = bed ? bed_state(sys.model, sys.settled, sl.amp, sl.f, o) : column_state(sys.column, sl.amp, sl.f, o);
    } catch (const SimulationError& e) {  // which point of the grid; the others go on
      return kFailed + fmt::format("the point Gamma = {:.4g}, N = {} (f = {:.4g} Hz, A = {:.4g} mm): {}", sl.gamma,
                                   sys.grains, sl.f, sl.amp * 1e3, e.what());
    }
    p.gamma = sl.gamma;  // the grid's values, not A w^2 / g recomputed (the rows' key)
    p.frequency_hz = sl.f, p.amplitude_m = sl.amp;
    add_inelastic_ball(p, o);
    const std::string line = fmt::format(
        "Gamma = {:.4g}, N = {} (f = {:.4g} Hz, A = {:.4g} mm): {}{} ; inelastic ball: {}{} ({:.1f} s)", p.gamma,
        p.grains, p.frequency_hz, p.amplitude_m * 1e3, p.state,
        p.verdict.period > 0 ? fmt::format(" {}", p.verdict.period) : "", p.ball.state,
        p.ball.period > 0 ? fmt::format(" {}", p.ball.period) : "", p.wall_time_s);
    std::string text = states_csv_row(p) + kSep + takeoff_csv_rows(p, bed ? "bed" : "column") + kSep +
                       profile_csv_rows(p) + kSep + line;
    // A bed's fields: (name, size, document) each, written by store into DIR/fields. The
    // documents are binary (any byte, kSep too): their sizes frame them.
    const auto add_file = [&](const std::string& name, const std::string& doc) {
      for (const std::string& part : {name, std::to_string(doc.size())}) text += kSep, text += part;
      text += kSep;
      text += doc;
    };
    if (bed) {
      const std::string key = fields_name(sl.gamma, sys.grains, hold_f, sl.held);
      const double period = 1.0 / sl.f;
      add_file(key + ".vti", vti_fields(p.fields, p.area_per_mass, 0.0));
      std::vector<PvdEntry> phases;
      const auto bins = p.phase_fields.size();
      for (std::size_t k = 0; k < bins; ++k) {
        // The bin's centre as a time from the plate's top (phase 0) [s].
        const double t = ((static_cast<double>(k) + 0.5) / static_cast<double>(bins) - 0.5) * period;
        const std::string name = fmt::format("{}/phase_{:02d}.vti", key, k);
        add_file(name, vti_fields(p.phase_fields[k], p.area_per_mass, t));
        phases.push_back({t, 0, name});
      }
      add_file(key + ".pvd", pvd_collection(phases));
      if (has_surface(p)) {  // a 3D bed: its surface, the picture's tables
        add_file(key + "/" + kSurfaceHeightCsv, surface_height_csv(p));
        add_file(key + "/" + kSurfaceSpectrumCsv, surface_spectrum_csv(p));
      }
    }
    return text;
  };
  std::size_t done = 0;
  std::vector<std::string> failures;
  const auto store = [&](std::size_t k, const std::string& text) {
    if (text.starts_with(kFailed)) {
      failures.push_back(text.substr(kFailed.size()));
      fmt::print(stderr, "[failed] {}\n", failures.back());
      return;
    }
    // The four text parts, then (name, size, document) per file.
    std::vector<std::string> parts;
    std::size_t at = 0;
    const auto next_part = [&] {
      const std::size_t end = std::min(text.find(kSep, at), text.size());
      parts.push_back(text.substr(at, end - at));
      at = end + 1;
    };
    while (parts.size() < 4 && at <= text.size()) next_part();
    if (parts.size() < 4) throw std::runtime_error("a computed point came back without its rows");
    std::vector<std::pair<std::string, std::string>> files;
    while (at < text.size()) {
      next_part();
      next_part();
      const std::size_t size = std::stoul(parts.back());
      if (at + size > text.size()) throw std::runtime_error("a computed point's fields came back cut");
      files.emplace_back(parts[parts.size() - 2], text.substr(at, size));
      at += size + 1;  // and the separator before the next file's name
    }
    Slot& sl = slots[k];
    sl.row = parts[0], sl.takeoffs = parts[1], sl.profiles = parts[2];
    if (!files.empty()) {
      make_subfolder(dir, "fields", "--out");
      make_subfolder(dir / "fields", fields_name(sl.gamma, sl.system->grains, hold_f, sl.held), "--out");
      for (const auto& [name, doc] : files) write_file_atomically(dir / "fields" / name, doc);
    }
    publish();
    fmt::print(stderr, "[{}/{}] {}\n", ++done, todo.size(), parts[3]);
  };
  const auto t0 = std::chrono::steady_clock::now();
  say_magnitude_warnings();
  run_points(writer ? todo : std::vector<std::size_t>{}, a.jobs, interrupted_, compute, store);
  if (!writer) return interrupted_.load() ? 130 : 0;
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  fmt::print("{} points ({} computed, {} reused{}) in {:.1f} s -> {}\n", slots.size(), done, reused,
             failures.empty() ? "" : fmt::format(", {} failed", failures.size()), wall, escape::path(dir / "states.csv"));
  if (interrupted_.load()) {
    fmt::print(stderr, "shakedem: interrupted; finished points are saved, rerun to complete\n");
    return 130;
  }
  const StatesReport report = write_states_report(dir, bed, hold_f, !a.no_figures);
  std::vector<Figure> drawn = report.figures;
  drawn.insert(drawn.end(), report.point_figures.begin(), report.point_figures.end());
  for (const Figure& f : drawn)
    fmt::print("figure {}.png, {}.svg: {}\n", escape::path(dir / f.name), escape::path(dir / f.name), f.title);
  fmt::print("report {}\n", escape::path(dir / "index.html"));
  if (!failures.empty())  // exit 3, the finished points kept: a rerun computes only the failed ones
    throw SimulationError(fmt::format("{} of {} points failed (the others are in {}; a rerun computes only the "
                                      "failed ones); the first: {}",
                                      failures.size(), todo.size(), dir.string(), failures.front()));
  finish_result_folder(dir);
  if (report.not_drawn) std::rethrow_exception(report.not_drawn);  // exit 4, the tables and the report kept
  return 0;
}

}  // namespace shakedem::cli
