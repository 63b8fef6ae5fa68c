#include "report.hpp"
#include "shakedem/base/version.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include <fmt/format.h>

#include "shakedem/base/atomic_file.hpp"
#include "shakedem/base/escape.hpp"
#include "shakedem/base/number_text.hpp"
#include "shakedem/io/frames_csv.hpp"
#include "shakedem/io/gnuplot.hpp"
#include "shakedem/io/run_summary.hpp"

namespace shakedem::cli {

namespace fs = std::filesystem;

namespace {

struct Range {
  double lo = INFINITY, hi = -INFINITY;
  double f_lo = INFINITY, f_hi = -INFINITY;
  int found = 0, missing = 0;
};

// Per column size and protocol, in the order N, then ramp, paper, wiggle, chirp.
std::vector<std::pair<std::pair<int, std::string>, Range>> gamma_ranges(const std::vector<OnsetRow>& rows) {
  std::map<std::pair<int, int>, std::pair<std::string, Range>> by;
  for (const OnsetRow& row : rows) {
    const OnsetResult& r = row.result;
    auto& [name, g] = by[{r.balls, static_cast<int>(r.protocol)}];
    name = std::string(keyword(r.protocol));
    if (r.detached) {
      g.lo = std::min(g.lo, r.gamma), g.hi = std::max(g.hi, r.gamma), ++g.found;
      g.f_lo = std::min(g.f_lo, r.critical_frequency_hz), g.f_hi = std::max(g.f_hi, r.critical_frequency_hz);
    } else {
      ++g.missing;
    }
  }
  std::vector<std::pair<std::pair<int, std::string>, Range>> out;
  for (const auto& [key, v] : by) out.push_back({{key.first, v.first}, v.second});
  return out;
}

std::string percent(double x) { return std::abs(x) < 0.1 ? fmt::format("{:.1f}", x * 100) : fmt::format("{:.0f}", x * 100); }

// "3-6 % below Gamma = 1", "from 2 % below to 1 % above Gamma = 1", ...
std::string below_one(double lo, double hi) {
  if (hi < 1.0) {
    if (percent(1.0 - hi) == percent(1.0 - lo)) return fmt::format("{} % below Gamma = 1", percent(1.0 - hi));
    return fmt::format("{}-{} % below Gamma = 1", percent(1.0 - hi), percent(1.0 - lo));
  }
  if (lo > 1.0) {
    if (percent(lo - 1.0) == percent(hi - 1.0)) return fmt::format("{} % above Gamma = 1", percent(hi - 1.0));
    return fmt::format("{}-{} % above Gamma = 1", percent(lo - 1.0), percent(hi - 1.0));
  }
  return fmt::format("from {} % below to {} % above Gamma = 1", percent(1.0 - lo), percent(hi - 1.0));
}

// Simulated critical acceleration of (N, protocol) at frequency f, linear in f
// between the simulated points; NaN outside them.
double simulated_acceleration(const std::vector<OnsetRow>& rows, int balls, Protocol p, double f) {
  std::vector<std::pair<double, double>> pts;
  for (const OnsetRow& row : rows)
    if (row.result.detached && row.result.balls == balls && row.result.protocol == p)
      pts.push_back({row.result.critical_frequency_hz, row.result.critical_acceleration_m_s2});
  std::sort(pts.begin(), pts.end());
  for (std::size_t k = 0; k + 1 < pts.size(); ++k)
    if (f >= pts[k].first && f <= pts[k + 1].first) {
      const double w = pts[k + 1].first > pts[k].first ? (f - pts[k].first) / (pts[k + 1].first - pts[k].first) : 0;
      return pts[k].second + w * (pts[k + 1].second - pts[k].second);
    }
  return kNaN;
}


}  // namespace

std::vector<std::string> onset_reading(const std::vector<OnsetRow>& rows, double g, const ExperimentData* experiment) {
  std::vector<std::string> out;
  for (const auto& [key, r] : gamma_ranges(rows)) {
    if (!r.found) {
      out.push_back(fmt::format("N = {}, {}: no onset inside the search range.", key.first, key.second));
      continue;
    }
    out.push_back(fmt::format("N = {}, {}: Gamma_c from {:.4f} to {:.4f} (f_c {:.2f}-{:.2f} Hz, {} amplitudes{}): "
                              "the top ball separates {}.",
                              key.first, key.second, r.lo, r.hi, r.f_lo, r.f_hi, r.found,
                              r.missing ? fmt::format("; {} with no onset inside the range", r.missing) : "",
                              below_one(r.lo, r.hi)));
  }
  out.push_back(
      "Under a slow ramp (and the slow chirp) the column separates close to the quasi-static threshold Gamma = 1, "
      "slightly below it; the 20-ball column separates at a lower Gamma than the 2-ball one, because the Hertz "
      "contacts near the top carry little load and are soft, so the column does not follow the plate rigidly.");
  out.push_back(
      "With the paper's abrupt start the plate's acceleration jumps from 0 to -A w^2 at t = 0. The loaded contacts "
      "answer this step like a spring: the response overshoots the static value (up to a factor 2 for an undamped "
      "oscillator), and the top ball flies off at roughly half the quasi-static acceleration. The onset \"below "
      "Gamma = 1\" that the paper reports is, in this model, mostly this start-up transient, not a property of the "
      "steady vibration.");
  if (experiment) {
    std::string cmp;
    for (Protocol p : {Protocol::chirp, Protocol::ramp, Protocol::paper, Protocol::wiggle}) {
      double sum = 0, lo = INFINITY, hi = -INFINITY;
      int n = 0;
      for (const ExperimentPoint& e : experiment->points) {
        const double a = simulated_acceleration(rows, e.balls, p, e.frequency_hz);
        if (!std::isfinite(a)) continue;
        const double d = e.critical_acceleration_m_s2 / a - 1.0;
        sum += d, lo = std::min(lo, d), hi = std::max(hi, d), ++n;
      }
      if (n)
        cmp += fmt::format("{}{}: {:+.1f} % on average ({:+.1f} to {:+.1f} %, {} points)", cmp.empty() ? "" : "; ",
                           keyword(p), 100 * sum / n, 100 * lo, 100 * hi, n);
    }
    std::vector<int> sizes;
    for (const ExperimentPoint& e : experiment->points)
      if (std::find(sizes.begin(), sizes.end(), e.balls) == sizes.end()) sizes.push_back(e.balls);
    std::string ns;
    for (int n : sizes) ns += (ns.empty() ? "" : ", ") + std::to_string(n);
    out.push_back(fmt::format(
        "Measured points ({} points for N = {}, from {}) are overlaid as stars (Gamma = a / g with g = {:g} m/s^2). "
        "{}",
        experiment->points.size(), ns, fs::path(experiment->source).filename().string(), g,
        cmp.empty() ? "None of them lies inside the frequency range of a simulated series of the same N, so no "
                      "difference is computed."
                    : "Measured minus simulated critical acceleration, relative to the simulation at the same "
                      "frequency and N (linear between simulated points): " + cmp + "."));
  } else {
    out.push_back(
        "The experiment (Renard, Schwager, Poschel & Saluena, Eur. Phys. J. E 4, 233 (2001)) raised the frequency "
        "slowly, which the chirp protocol imitates. Its measured values are not reproduced in the paper's text and "
        "are not available to this project, so no experimental points are shown; enter them from the publication "
        "with --experiment FILE.csv (docs/experiment-data.md).");
  }
  return out;
}

std::string reproduce_readme(const Scenario& s, const SweepOutcome& out, std::string_view command) {
  const bool with_run = command == "reproduce";
  std::string md;
  md += with_run ? "# Onset of fluidization of a vibrated column: shakedem's reproduction\n\n"
                 : "# Onset of fluidization of a vibrated column: a shakedem sweep\n\n";
  md += fmt::format(
      "Generated by `shakedem {}` (shakedem {}, {}). {} points in {:.1f} s of wall time "
      "({} computed now, {} reused from an earlier run).{}\n\n",
      command, version_number(), git_describe(), out.rows.size(), out.wall_time_s, out.computed, out.reused,
      out.cancelled ? " **Interrupted: some points are missing; rerun to complete.**" : "");
  md += "Files: `index.html` (the report with the figures: open it in a browser), `onset.csv` (one row per point, SI "
        "units in the column names), `onset.json` (the same), `scenario.toml` (every parameter used), "
        "`onset_acceleration.{png,svg}` and `onset_gamma.{png,svg}` (the paper's Figs. 8 and 9), ";
  if (with_run)
    md += "`run/` (one driven column: `series.csv`, `frames.csv`, `run_heights.{png,svg}`, `snapshots.{png,svg}`, "
          "the paper's Fig. 7), ";
  md += "`plots/` (the gnuplot scripts that drew them; `shakedem plot DIR` redraws).\n\n";
  md += "## What was computed\n\n";
  md += fmt::format(
      "A column of N steel balls (R = {:g} mm, {:g} kg/m^3, Y = {:g} GPa, nu = {:g}) in a tube on a plate vibrating "
      "with amplitude A; for each N and A the critical frequency f_c at which the top ball first loses contact with "
      "the ball below (its overlap becomes negative), searched over {:g}-{:g} Hz. Critical acceleration A w_c^2 "
      "(the paper's Fig. 8) and Gamma_c = A w_c^2 / g (its Fig. 9). Normal force {} (A_d = {:g} s), tangential {}, "
      "{} with dt = {:g} s.\n\n",
      s.model.column.radius_m * 1e3, s.model.column.material.density_kg_m3, s.model.column.material.young_pa * 1e-9,
      s.model.column.material.poisson, s.onset.fmin_hz, s.onset.fmax_hz, s.model.sim.contact.normal,
      s.model.sim.contact.dissipation_s, s.model.sim.contact.tangential, s.model.sim.integrator, s.model.sim.dt_s);
  md += "Protocols: **ramp**, the amplitude switched on slowly (envelope over 10 periods, then 10 periods held), "
        "bisection in f; **paper**, y = A cos(w t) switched on abruptly at t = 0 from the resting column, as in the "
        "paper, scanned upward and refined; **chirp**, one run with the frequency raised slowly at fixed amplitude, "
        "as in the experiment.\n\n";
  md += "## Table (Fig. 8 and Fig. 9 as numbers)\n\n";
  md += onset_markdown_table(out.rows);
  md += "\n## Reading\n\n";
  for (const std::string& line : onset_reading(out.rows, s.model.sim.gravity_m_s2, nullptr)) md += "- " + line + "\n";
  md += "\n## Parameters\n\n```toml\n" + to_toml(s) + "```\n";
  return md;
}

// ---- the HTML report ----------------------------------------------------

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string html_escape(std::string_view s) { return escape::html(s); }

namespace {


// The unit of a scenario key, from its suffix (every key carries its unit in its name).
std::string unit_of(const std::string& key) {
  static const std::vector<std::pair<std::string, std::string>> suffixes{
      {"_kg_m3", "kg/m^3"}, {"_kg_s", "kg/s"}, {"_m_s2", "m/s^2"}, {"_m_s", "m/s"}, {"_hz_s", "Hz/s"},
      {"_n_m", "N/m"},      {"_pa", "Pa"},     {"_hz", "Hz"},      {"_s", "s"},     {"_m", "m"}};
  for (const auto& [suffix, unit] : suffixes)
    if (key.size() > suffix.size() && key.ends_with(suffix)) return unit;
  return "-";
}

struct Param {
  std::string key, value, unit, comment;
};

// The `key = value  # comment` lines of a scenario.toml written by shakedem, with [section] prefixes.
std::vector<Param> parse_parameters(const std::string& toml) {
  std::vector<Param> out;
  std::string section;
  std::istringstream in(toml);
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    if (line[0] == '[') {
      section = line.substr(1, line.find(']') - 1);
      continue;
    }
    const auto eq = line.find(" = ");
    if (eq == std::string::npos) continue;
    Param p;
    const std::string name = line.substr(0, eq);
    p.key = section.empty() ? name : section + "." + name;
    std::string rest = line.substr(eq + 3);
    bool quoted = false;
    std::size_t hash = std::string::npos;
    for (std::size_t k = 0; k < rest.size(); ++k) {
      if (rest[k] == '"') quoted = !quoted;
      if (rest[k] == '#' && !quoted) {
        hash = k;
        break;
      }
    }
    p.value = rest.substr(0, hash);
    while (!p.value.empty() && p.value.back() == ' ') p.value.pop_back();
    if (p.value.size() >= 2 && p.value.front() == '"' && p.value.back() == '"') p.value = p.value.substr(1, p.value.size() - 2);
    if (hash != std::string::npos) p.comment = rest.substr(hash + 1), p.comment.erase(0, p.comment.find_first_not_of(' '));
    p.unit = unit_of(name);
    out.push_back(p);
  }
  return out;
}

std::string parameter_table(const std::vector<Param>& params) {
  std::string h = "<table class=\"params\">\n<tr><th>key</th><th>value</th><th>unit</th><th>meaning</th></tr>\n";
  for (const Param& p : params)
    h += fmt::format("<tr><td><code>{}</code></td><td>{}</td><td>{}</td><td>{}</td></tr>\n", html_escape(p.key), html_escape(p.value),
                     html_escape(p.unit), html_escape(p.comment));
  return h + "</table>\n";
}

std::string onset_table_html(const std::vector<OnsetRow>& rows) {
  std::string h =
      "<table class=\"onset\">\n<tr><th>N</th><th>A [mm]</th><th>protocol</th><th>f<sub>c</sub> [Hz]</th>"
      "<th>A &omega;<sub>c</sub><sup>2</sup> [m/s<sup>2</sup>]</th><th>&Gamma;<sub>c</sub> [-]</th>"
      "<th>separation at t [s]</th><th>runs</th><th>note</th></tr>\n";
  for (const OnsetRow& row : rows) {
    const OnsetResult& r = row.result;
    if (const OnsetText t = onset_text(r); r.detached)
      h += fmt::format(
          "<tr><td>{}</td><td>{:g}</td><td>{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td>"
          "<td class=\"num\">{}</td><td class=\"num\">{:.4f}</td><td class=\"num\">{}</td><td>{}</td></tr>\n",
          r.balls, r.amplitude_m * 1e3, keyword(r.protocol), t.frequency_hz, t.acceleration_m_s2, t.gamma,
          r.at_onset.time_s, r.runs, html_escape(r.note));
    else
      h += fmt::format(
          "<tr><td>{}</td><td>{:g}</td><td>{}</td><td colspan=\"4\">no onset in range</td><td class=\"num\">{}</td>"
          "<td>{}</td></tr>\n",
          r.balls, r.amplitude_m * 1e3, keyword(r.protocol), r.runs, html_escape(r.note));
  }
  return h + "</table>\n";
}

std::string figure_html(const Figure& f, const std::string& prefix, int number, const std::string& script,
                        const std::string& data) {
  const std::string base = prefix + f.name;
  return fmt::format(
      "<figure id=\"{0}\">\n<a href=\"{1}.svg\"><img src=\"{1}.png\" alt=\"{2}\"></a>\n"
      "<figcaption><b>Figure {3}.</b> {2}. <a href=\"{1}.svg\">SVG</a> &middot; <a href=\"{1}.png\">PNG</a> &middot; "
      "drawn by <a href=\"{4}plots/{5}\">plots/{5}</a> from <a href=\"{4}{6}\">{6}</a></figcaption>\n</figure>\n",
      html_escape(f.name), html_escape(base), html_escape(f.title), number, html_escape(prefix), html_escape(script), html_escape(data));
}

std::string script_of(const std::string& figure) {
  if (figure.starts_with("onset_")) return "onset.gp";
  if (figure == "snapshots") return "snapshots.gp";
  return "run.gp";
}
std::string data_of(const std::string& figure) {
  if (figure.starts_with("onset_")) return "onset.csv";
  if (figure == "snapshots") return "frames.csv";
  return "series.csv";
}

std::string bullets(const std::vector<std::string>& items) {
  std::string h = "<ul>\n";
  for (const std::string& s : items) h += "<li>" + html_escape(s) + "</li>\n";
  return h + "</ul>\n";
}

std::string seconds(double s) {
  if (!std::isfinite(s)) return "unknown";
  if (s < 120) return fmt::format("{:.1f} s", s);
  return fmt::format("{:.1f} s ({:.1f} min)", s, s / 60);
}

// A run folder (DIR or DIR/run): what the report says about it.
struct RunSection {
  std::string prefix;  // "" or "run/"
  RunSummary summary;
  SeriesDigest digest;
  std::vector<FrameDigest> frames;
  std::string scenario_toml;
  Scenario scenario = default_scenario();
  std::vector<Figure> figures;
};

std::vector<std::string> run_reading(const RunSection& r) {
  const RunSummary& s = r.summary;
  std::vector<std::string> out;
  out.push_back(fmt::format(
      "The run: N = {}, A = {:g} mm, f = {:g} Hz (Gamma = {:.3f}), protocol {}, {:g} s ({} steps of {:g} s, {} rows "
      "in series.csv{}).",
      s.balls, s.amplitude_m * 1e3, s.frequency_hz, s.gamma, s.protocol, s.duration_s, s.steps, s.dt_s, s.rows,
      s.interrupted ? "; interrupted" : ""));
  if (s.separation.detached) {
    out.push_back(fmt::format(
        "The top grain first lost contact with the one below at t = {:.6f} s (drive phase {:.3f} rad, plate "
        "acceleration {:.3f} m/s^2){}.",
        s.separation.time_s, s.separation.phase_rad, s.separation.plate_acceleration_m_s2,
        s.protocol == "paper" || s.protocol == "wiggle"
            ? ": the abrupt start kicks the column, so the first flight comes at once, whatever the steady state does"
            : ""));
    out.push_back(fmt::format(
        "Over the run its contact was open in {:.0f} % of the recorded rows; the gap between the top two grains "
        "reached {:.3g} mm (at t = {:.3f} s) and the top grain rose at most {:.3g} mm above its resting height. On "
        "the scale of the grains (R = {:g} mm) the flights are small: the snapshots colour a grain in flight "
        "instead.",
        100 * r.digest.flight_fraction, r.digest.max_top_gap_m * 1e3, r.digest.time_of_max_gap_s,
        r.digest.max_top_rise_m * 1e3, r.scenario.model.column.radius_m * 1e3));
  } else {
    out.push_back("The top grain never lost contact with the one below in this run: the column followed the plate.");
  }
  if (!r.frames.empty()) {
    std::string f;
    for (const FrameDigest& d : r.frames)
      f += fmt::format("{}t = {:g} s: {} of {} in flight", f.empty() ? "" : "; ", d.time_s, d.in_flight, d.grains);
    out.push_back("Snapshots (grains touching nothing are in flight): " + f + ".");
  }
  return out;
}

}  // namespace

FolderReport draw_folder(const fs::path& dir, const std::optional<fs::path>& experiment_file, bool figures) {
  FolderReport rep;
  if (!fs::is_directory(dir)) throw ParameterError(fmt::format("DIR = {}: not a folder", dir.string()));
  // What is there to draw.
  rep.onset = fs::exists(dir / "onset.csv");
  for (const char* sub : {".", "run"})
    if (fs::exists(dir / sub / "series.csv") && fs::exists(dir / sub / "run.json")) rep.runs.push_back(sub);
  if (!rep.onset && rep.runs.empty())
    throw ParameterError(fmt::format(
        "DIR = {}: nothing to draw (no onset.csv, and no series.csv with run.json here or in run/)", dir.string()));

  if (experiment_file && !rep.onset)
    throw ParameterError(fmt::format("--experiment = {}: {} has no onset.csv to overlay measured points on",
                                     experiment_file->string(), dir.string()));
  // Read and validate everything before drawing anything.
  std::optional<ExperimentData> experiment;
  if (experiment_file) experiment = read_experiment_csv(*experiment_file);
  else if (rep.onset && fs::exists(dir / "experiment.csv")) experiment = read_experiment_csv(dir / "experiment.csv");
  std::vector<OnsetRow> rows;
  Scenario onset_scenario = default_scenario();
  std::string onset_toml;
  if (rep.onset) {
    rows = read_onset_csv(dir / "onset.csv");
    if (fs::exists(dir / "scenario.toml")) {
      onset_scenario = load_scenario(dir / "scenario.toml");
      onset_toml = read_text(dir / "scenario.toml");
    }
  }
  std::vector<RunSection> runs;
  for (const std::string& sub : rep.runs) {
    RunSection r;
    const fs::path rd = dir / sub;
    r.prefix = sub == "." ? "" : sub + "/";
    r.summary = read_run_summary(rd / "run.json");
    r.digest = read_series_digest(rd / "series.csv");
    if (fs::exists(rd / "frames.csv")) r.frames = read_frames_csv(rd / "frames.csv");
    if (fs::exists(rd / "scenario.toml")) {
      r.scenario_toml = read_text(rd / "scenario.toml");
      r.scenario = load_scenario(rd / "scenario.toml");
    }
    runs.push_back(std::move(r));
  }
  std::optional<ReproduceInfo> info;
  if (fs::exists(dir / "reproduce.json")) info = read_reproduce_info(dir / "reproduce.json");

  if (experiment_file && rep.onset) write_file_atomically(dir / "experiment.csv", experiment_csv(*experiment));
  std::vector<Figure> onset_figures;
  if (figures) {
    if (rep.onset) {
      onset_figures = draw_onset_figures(dir, rows, onset_scenario.model.sim.gravity_m_s2,
                                         experiment ? &*experiment : nullptr, onset_scenario.onset.fmin_hz,
                                         onset_scenario.onset.fmax_hz);
      rep.figures.insert(rep.figures.end(), onset_figures.begin(), onset_figures.end());
    }
    for (RunSection& r : runs) {
      r.figures = draw_run_figures(dir / r.prefix, r.summary, r.scenario);
      for (Figure f : r.figures) rep.figures.push_back({r.prefix + f.name, f.title});
    }
  } else {
    // Without drawing, show the figures that an earlier drawing left.
    auto have = [&](const fs::path& base) { return fs::exists(base.string() + ".png"); };
    for (const char* n : {"onset_acceleration", "onset_gamma"})
      if (rep.onset && have(dir / n)) onset_figures.push_back({n, n});
    for (RunSection& r : runs)
      for (const char* n : {"run_heights", "snapshots"})
        if (have(dir / r.prefix / n)) r.figures.push_back({n, n});
  }

  // ---- index.html ----
  const double g = onset_scenario.model.sim.gravity_m_s2;
  std::string h;
  h += "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
       "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n"
       "<title>shakedem: onset of fluidization of a vibrated column</title>\n<style>\n"
       "body { font-family: sans-serif; max-width: 1150px; margin: 2em auto; padding: 0 1em; color: #222; "
       "line-height: 1.45; }\n"
       "h1 { font-size: 1.6em; } h2 { border-bottom: 1px solid #ccc; padding-bottom: 0.2em; margin-top: 2em; }\n"
       "figure { margin: 1.5em 0; } figure img { max-width: 100%; height: auto; border: 1px solid #ddd; }\n"
       "figcaption { font-size: 0.92em; color: #444; }\n"
       "table { border-collapse: collapse; font-size: 0.9em; margin: 1em 0; }\n"
       "th, td { border: 1px solid #ccc; padding: 0.2em 0.6em; text-align: left; vertical-align: top; }\n"
       "th { background: #f2f2f2; } td.num { text-align: right; }\n"
       "code { font-size: 0.95em; } .meta { color: #555; }\n"
       "</style>\n</head>\n<body>\n";
  h += "<h1>Onset of fluidization of a vibrated column of balls: shakedem's reproduction</h1>\n";
  const std::string version = info ? info->version : (!runs.empty() ? runs.front().summary.version : "");
  const std::string date = info ? info->date_utc : (!runs.empty() ? runs.front().summary.date_utc : "");
  h += "<p class=\"meta\">";
  h += fmt::format("Software: shakedem {} (git {}).", html_escape(version_number()), html_escape(git_describe()));
  if (!version.empty() && version != git_describe())
    h += fmt::format(" The results were computed by version {}.", html_escape(version));
  if (!date.empty()) h += fmt::format(" Computed {}", html_escape(date));
  if (info)
    h += fmt::format(", run time {} for {} onset points ({} computed, {} reused from an earlier run{}).",
                     seconds(info->wall_time_s), info->points, info->computed, info->reused,
                     info->cancelled ? "; interrupted, some points are missing" : "");
  else if (!runs.empty())
    h += fmt::format(", run time {}.", seconds(runs.front().summary.wall_time_s));
  else if (!date.empty())
    h += ".";
  h += fmt::format(" This page was written {}.</p>\n", html_escape(utc_now()));
  h += "<p>The source paper (J. Goharian, H. Ekhteraee Toosi, \"Investigation of the fluidization phenomenon in a "
       "vibrated column of particles\") simulates a column of steel balls on a plate vibrating as y = A cos(&omega; "
       "t) and records the frequency at which the top ball first loses contact with the ball below (the overlap of "
       "the two becomes negative). It plots the critical acceleration A&omega;<sub>c</sub><sup>2</sup> (its Fig. 8) "
       "and &Gamma;<sub>c</sub> = A&omega;<sub>c</sub><sup>2</sup>/g (its Fig. 9) against the frequency, and shows "
       "the column at t = 0, 0.2, 0.35 and 0.5 s (its Fig. 7). This page shows shakedem's version of each.</p>\n";

  int number = 0;
  if (rep.onset) {
    h += "<h2>Onset: critical acceleration and &Gamma; vs frequency</h2>\n";
    if (onset_figures.empty())
      h += rows.empty() || std::none_of(rows.begin(), rows.end(), [](const OnsetRow& r) { return r.result.detached; })
               ? "<p>No point of the table has an onset inside the search range: there is nothing to draw.</p>\n"
               : "<p>The figures were not drawn (run <code>shakedem plot DIR</code> with gnuplot installed).</p>\n";
    for (const Figure& f : onset_figures) h += figure_html(f, "", ++number, script_of(f.name), data_of(f.name));
    h += "<p>Colour and filling tell the column size (the first filled, the next open), marker and dash the "
         "protocol (ramp circle, paper square, chirp cross, wiggle diamond); the bars span the bisection's last "
         "bracket, in which the onset lies (the point is its upper end, the lowest frequency seen to separate); the "
         "dashed grey line, drawn behind the points, is the quasi-static threshold &Gamma; = 1 "
         "(A&omega;<sup>2</sup> = g). The table gives f<sub>c</sub>, A&omega;<sub>c</sub><sup>2</sup> and "
         "&Gamma;<sub>c</sub> to the leading digit of that bracket.</p>\n";
    h += "<h3>Reading</h3>\n" + bullets(onset_reading(rows, g, experiment ? &*experiment : nullptr));
    h += "<h3>The table</h3>\n" + onset_table_html(rows);
  }
  for (const RunSection& r : runs) {
    h += fmt::format("<h2>One driven column{}</h2>\n", r.prefix.empty() ? "" : " (folder <code>run/</code>)");
    for (const Figure& f : r.figures) h += figure_html(f, r.prefix, ++number, script_of(f.name), data_of(f.name));
    if (r.figures.empty()) h += "<p>The figures were not drawn.</p>\n";
    h += "<h3>Reading</h3>\n" + bullets(run_reading(r));
    if (!r.summary.vtk_pvd.empty() && fs::exists(dir / r.prefix / r.summary.vtk_pvd))
      h += fmt::format("<p>ParaView: open <a href=\"{0}\">{0}</a> ({1} frames; apply Glyph with a sphere scaled by "
                       "<code>radius</code> to part 0).</p>\n",
                       html_escape(r.prefix + r.summary.vtk_pvd), r.summary.vtk_frames);
  }

  h += "<h2>Parameters</h2>\n";
  if (rep.onset && !onset_toml.empty()) {
    std::vector<Param> params = parse_parameters(onset_toml);
    std::vector<int> ns;
    std::vector<double> as;
    std::vector<std::string> ps;
    for (const OnsetRow& row : rows) {
      if (std::find(ns.begin(), ns.end(), row.result.balls) == ns.end()) ns.push_back(row.result.balls);
      if (std::find(as.begin(), as.end(), row.result.amplitude_m) == as.end()) as.push_back(row.result.amplitude_m);
      const std::string p(keyword(row.result.protocol));
      if (std::find(ps.begin(), ps.end(), p) == ps.end()) ps.push_back(p);
    }
    std::string n_text, a_text, p_text;
    for (int n : ns) n_text += (n_text.empty() ? "" : ", ") + std::to_string(n);
    for (double a : as) a_text += (a_text.empty() ? "" : ", ") + shortest(a);
    for (const auto& p : ps) p_text += (p_text.empty() ? "" : ", ") + p;
    for (Param& p : params) {
      if (p.key == "grains.count") p.value = n_text, p.comment = "varied over the table: " + p.comment;
      if (p.key == "plate.amplitude_m") p.value = a_text, p.comment = "varied over the table: " + p.comment;
      if (p.key == "onset.protocol") p.value = p_text, p.comment = "varied over the table: " + p.comment;
    }
    h += "<h3>The onset table (<a href=\"scenario.toml\">scenario.toml</a>)</h3>\n" + parameter_table(params);
  }
  for (const RunSection& r : runs) {
    std::vector<Param> params = parse_parameters(r.scenario_toml);
    const RunSummary& s = r.summary;
    params.push_back({"run.frequency_hz", fmt::format("{:g}", s.frequency_hz), "Hz", "drive frequency f"});
    params.push_back({"run.duration_s", fmt::format("{:g}", s.duration_s), "s", "run length"});
    params.push_back({"run.protocol", s.protocol, "-", "how the drive is switched on"});
    h += fmt::format("<h3>The run (<a href=\"{0}scenario.toml\">{0}scenario.toml</a>, <a href=\"{0}run.json\">"
                     "{0}run.json</a>)</h3>\n",
                     html_escape(r.prefix)) +
         parameter_table(params);
  }

  h += "<h2>Files</h2>\n<ul>\n";
  auto link = [&](const std::string& rel, const std::string& what) {
    if (fs::exists(dir / rel)) h += fmt::format("<li><a href=\"{0}\">{0}</a>: {1}</li>\n", html_escape(rel), html_escape(what));
  };
  link("onset.csv", "the onset table, one row per point, SI units in the column names");
  link("onset.json", "the same as JSON");
  link("scenario.toml", "every parameter of the onset table");
  link("reproduce.json", "version, date and run time of the reproduction");
  link("README.md", "the same results as Markdown");
  link("experiment.csv", "the measured points overlaid on the onset figures");
  for (const RunSection& r : runs) {
    link(r.prefix + "series.csv", "the run's time series");
    link(r.prefix + "frames.csv", "the column at the snapshot times");
    link(r.prefix + "run.json", "the run's summary");
    if (!r.prefix.empty()) link(r.prefix + "scenario.toml", "the run's parameters");
  }
  for (const std::string& name : plot_script_names()) {
    link("plots/" + name, "gnuplot script");
    for (const RunSection& r : runs)
      if (!r.prefix.empty()) link(r.prefix + "plots/" + name, "gnuplot script");
  }
  h += "</ul>\n";
  h += "<p class=\"meta\">Redraw the figures and this page from the tables: <code>shakedem plot DIR [--experiment "
       "FILE.csv]</code>. The units are SI throughout; every key of the parameter tables carries its unit in its "
       "name.</p>\n";
  // For automated checks (a headless browser): records whether every image loaded.
  h += "<script>\nwindow.addEventListener('load', function () {\n"
       "  var imgs = Array.prototype.slice.call(document.images);\n"
       "  var ok = imgs.filter(function (i) { return i.complete && i.naturalWidth > 0; }).length;\n"
       "  document.body.setAttribute('data-images-loaded', ok + '/' + imgs.length);\n"
       "});\n</script>\n";
  h += "</body>\n</html>\n";
  rep.index = dir / "index.html";
  write_file_atomically(rep.index, h);
  return rep;
}

}  // namespace shakedem::cli
