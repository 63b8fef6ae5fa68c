// A bed's folder as a report: DIR/index.html (the figures, the run's facts,
// the scenario used) and `shakedem plot DIR` for a bed folder (its figures
// again from bed.csv or bed_onset.csv and scenario.toml, without simulating).
#include "report_bed.hpp"
#include "shakedem/base/parse.hpp"

#include "report.hpp"

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include <fmt/format.h>

#include "shakedem/base/atomic_file.hpp"
#include "shakedem/base/error.hpp"
#include "shakedem/base/escape.hpp"
#include "shakedem/base/number_text.hpp"
#include "shakedem/experiment/bed/pictures.hpp"
#include "shakedem/geometry/drive.hpp"
#include "shakedem/io/plot.hpp"
#include "shakedem/io/run_summary.hpp"
#include "shakedem/io/scenario.hpp"

namespace shakedem::cli {

namespace fs = std::filesystem;

namespace {

// The onset Gamma_c (lowest Gamma fluidized) and the highest Gamma at rest
// below it, from bed_onset.csv (ascending frequency; NaN where none).
std::pair<double, double> onset_from_table(const fs::path& csv) {
  std::ifstream in(csv);
  std::string line;
  if (!std::getline(in, line) || line.rfind("frequency_hz,gamma,fluidized", 0) != 0)
    throw ParameterError(fmt::format("{}: not a bed onset table (header frequency_hz,gamma,fluidized,...)",
                                     csv.string()));
  double gamma_c = NAN, low = NAN;
  for (int row = 2; std::getline(in, line); ++row) {
    std::istringstream fields(line);
    std::string f, g, fl;
    if (!std::getline(fields, f, ',') || !std::getline(fields, g, ',') || !std::getline(fields, fl, ','))
      throw ParameterError(fmt::format("{}:{}: a row needs frequency_hz, gamma, fluidized", csv.string(), row));
    double gamma = 0;
    try {
      gamma = parse_double(g);
    } catch (const std::exception&) {
      throw ParameterError(fmt::format("{}:{}: gamma = {}: not a number", csv.string(), row, g));
    }
    if (fl == "1" || fl == "true") {
      if (std::isnan(gamma_c)) gamma_c = gamma;
    } else if (std::isnan(gamma_c)) {
      low = gamma;
    }
  }
  return {gamma_c, low};
}

// A fact of run.json as the page shows it: a result whose precision is known
// to that precision (the onset's frequency and Gamma_c to the bisection's last
// bracket; the restitution to its largest deviation from the theory, that
// deviation to 2 significant digits; the wall time to 3, as runs of the same
// input differ by more than a millisecond; a run's Gamma = A w^2 / g of its
// inputs to 6, as the command prints it), any other number in its shortest
// form that reads back to the same double, text as it is.
std::string fact_text(const std::map<std::string, std::string>& facts, const std::string& key) {
  const std::string& v = facts.at(key);
  auto number = [&](const char* k) {
    const auto it = facts.find(k);
    try {
      return it == facts.end() ? NAN : parse_double(it->second);
    } catch (const std::exception&) {
      return static_cast<double>(NAN);
    }
  };
  const double x = number(key.c_str());
  if (std::isnan(x)) return v;  // text, null
  if (key == "wall_time_s") return fmt::format("{:.3g}", x);
  const double f_c = number("critical_frequency_hz"), f_low = number("bracket_low_hz");
  if (key == "critical_frequency_hz") return to_precision(x, f_c - f_low);
  if (key == "gamma" && facts.count("bracket_low_hz")) return to_precision(x, x * (1.0 - (f_low / f_c) * (f_low / f_c)));
  if (key == "gamma") return fmt::format("{:.6g}", x);  // A w^2 / g of the inputs, as the command prints it
  if (key == "restitution_min" || key == "restitution_max")
    return to_precision(x, number("max_restitution_deviation_from_theory"));
  if (key == "max_restitution_deviation_from_theory") return fmt::format("{:.2g}", x);
  return shortest_number_text(v);
}

}  // namespace

void write_folder_index(const fs::path& dir, const std::string& title, const std::vector<Figure>& figures,
                        const std::string& tables) {
  std::string facts;
  if (fs::exists(dir / "run.json"))
    for (const auto& map = parse_flat_json(read_text(dir / "run.json"), (dir / "run.json").string());
         const auto& [k, v] : map)
      facts += fmt::format("<tr><td>{}</td><td>{}</td></tr>\n", html_escape(k), html_escape(fact_text(map, k)));
  std::string figs;
  for (const Figure& f : figures)
    figs += fmt::format("<figure><img src=\"{0}.png\" alt=\"{1}\"><figcaption>{1} (<a href=\"{0}.svg\">SVG</a>)"
                        "</figcaption></figure>\n",
                        html_escape(f.name), html_escape(f.title));
  if (fs::exists(dir / "bed_movie.gif"))
    figs += "<figure><img src=\"bed_movie.gif\" alt=\"The bed's last drive periods, 20 frames each\"><figcaption>"
            "The bed's last drive periods, 20 frames each (<a href=\"bed_movie.csv\">bed_movie.csv</a>)"
            "</figcaption></figure>\n";
  const std::string scenario = fs::exists(dir / "scenario.toml") ? read_text(dir / "scenario.toml") : "";
  const std::string page = fmt::format(
      "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>{0}</title>\n"
      "<style>body{{font-family:sans-serif;max-width:60em;margin:2em auto}}img{{max-width:100%}}"
      "td{{padding:0 1em 0 0}}pre{{background:#f4f4f4;padding:1em;overflow:auto}}</style></head><body>\n"
      "<h1>{0}</h1>\n{1}<h2>The run</h2>\n<table>\n{2}</table>\n"
      "<h2>The scenario (scenario.toml: <code>shakedem run scenario.toml --out DIR</code> runs it again)</h2>\n"
      "<pre>{3}</pre>\n<p>Tables: {4}. Redraw with <code>shakedem plot {5}</code>.</p>\n</body></html>\n",
      html_escape(title), figs, facts, html_escape(scenario), html_escape(tables), html_escape(dir.string()));
  write_file_atomically(dir / "index.html", page);
}

void write_bed_index(const fs::path& dir, const std::string& title, const std::vector<Figure>& figures) {
  write_folder_index(dir, title, figures, fs::exists(dir / "bed.csv") ? "bed.csv" : "bed_onset.csv, rigid_bed.csv");
}

std::vector<Figure> draw_bed_pictures(const fs::path& dir, const Scenario& s, bool movie, std::FILE* out) {
  BedPictureLabels b;
  b.dimension = s.bed.dimension;
  b.grains = s.bed.grains;
  b.amplitude_m = s.amplitude_m;
  b.frequency_hz = s.bed_run.frequency_hz;
  b.gamma = drive_gamma(s.amplitude_m, b.frequency_hz, s.model.sim.gravity_m_s2);
  b.width_m = s.bed.width_m;
  b.cylinder = s.bed.container == "cylinder";
  std::vector<Figure> figures;
  if (fs::exists(dir / "bed_snapshots.csv")) figures = draw_bed_snapshot_figures(dir, b);
  if (movie && fs::exists(dir / "bed_movie.csv")) {
    draw_bed_movie(dir, b);
    fmt::print(out, "movie {}: the last drive periods, {} frames each\n", escape::path(dir / "bed_movie.gif"),
               kMovieFramesPerPeriod);
  }
  return figures;
}

bool is_bed_folder(const fs::path& dir) {
  return fs::exists(dir / "scenario.toml") && (fs::exists(dir / "bed.csv") || fs::exists(dir / "bed_onset.csv")) &&
         !fs::exists(dir / "onset.csv") && !fs::exists(dir / "series.csv");
}

std::vector<Figure> plot_bed_folder(const fs::path& dir) {
  Scenario s = load_scenario(dir / "scenario.toml");
  finalize(s);
  if (!s.is_bed())
    throw ParameterError(fmt::format("DIR = {}: its scenario.toml holds a {}, not a bed", dir.string(), s.experiment));
  const double g = s.model.sim.gravity_m_s2;
  std::vector<Figure> figures;
  std::string title;
  if (fs::exists(dir / "bed.csv")) {
    const double f = s.bed_run.frequency_hz;
    figures = draw_bed_figures(dir, s.bed.grains, s.amplitude_m, f, drive_gamma(s.amplitude_m, f, g));
    for (const Figure& p : draw_bed_pictures(dir, s, true, stdout)) figures.push_back(p);
    title = fmt::format("A driven bed: {} grains ({}D), f = {:g} Hz, A = {:g} m", s.bed.grains, s.bed.dimension, f,
                        s.amplitude_m);
  } else {
    const auto [gamma_c, low] = onset_from_table(dir / "bed_onset.csv");
    figures = draw_bed_onset_figures(dir, s.bed.grains, s.bed.dimension, s.amplitude_m,
                                     s.bed_onset.airborne_threshold, gamma_c, low);
    title = fmt::format("Onset of surface fluidization: {} grains ({}D), A = {:g} m", s.bed.grains, s.bed.dimension,
                        s.amplitude_m);
  }
  write_bed_index(dir, title, figures);
  return figures;
}

}  // namespace shakedem::cli
