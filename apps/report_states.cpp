// A states folder as a report: its figures (io/plot.hpp) and DIR/index.html from
// its tables, written by `shakedem states` after its points and by `shakedem plot
// DIR` again without simulating. The titles come from the rows of states.csv (the
// grains and the held drive parameter of every point there, also of earlier grids).
#include "report_states.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>
#include <string>
#include <string_view>

#include "report.hpp"
#include "shakedem/base/atomic_file.hpp"
#include "shakedem/base/error.hpp"
#include "shakedem/base/number_text.hpp"
#include "shakedem/base/parse.hpp"
#include "shakedem/base/version.hpp"
#include "shakedem/io/gnuplot.hpp"
#include "shakedem/io/scenario.hpp"
#include "shakedem/io/states_table.hpp"
#include "shakedem/io/surface_csv.hpp"

namespace shakedem::cli {

namespace fs = std::filesystem;

namespace {

// states.csv as written: its header and rows, split into their fields (views into `text`).
struct StatesTable {
  std::string text;
  std::vector<std::string_view> header;
  std::vector<std::vector<std::string_view>> rows;

  // The column `name`'s index (header.size() if there is none).
  std::size_t column(std::string_view name) const {
    return static_cast<std::size_t>(std::find(header.begin(), header.end(), name) - header.begin());
  }
};

StatesTable read_states_table(const fs::path& csv) {
  StatesTable t;
  t.text = read_prefix(csv, 64u << 20);
  std::vector<std::string_view> lines;
  for (std::string_view line : split_fields(t.text, '\n'))
    if (!line.empty()) lines.push_back(line);
  if (lines.empty()) return t;
  if (lines[0] != kStatesCsvHeader)
    throw ParameterError(
        fmt::format("{}: not a table of `shakedem states` (its header differs); rerun `shakedem "
                    "states` into another folder",
                    csv.string()));
  t.header = split_fields(lines[0]);
  for (std::size_t k = 1; k < lines.size(); ++k) t.rows.push_back(split_fields(lines[k]));
  return t;
}

// One row's cells by column name ("" where the row is short).
struct StatesRow {
  const StatesTable& table;
  const std::vector<std::string_view>& row;

  std::string cell(std::string_view name) const {
    const std::size_t i = table.column(name);
    return i < row.size() ? std::string(row[i]) : std::string();
  }
  // The cell to `digits` significant digits, scaled; "-" if empty, as written if not a number.
  std::string number(std::string_view name, int digits = 3, double scale = 1) const {
    const std::string c = cell(name);
    try {
      return c.empty() ? std::string("-") : fmt::format("{:.{}g}", parse_double(c) * scale, digits);
    } catch (const std::invalid_argument&) {
      return c;
    }
  }
};

// A row's verdict in words, from its columns state .. verdict_threshold (docs/model.md
// section 18.2).
std::string verdict_in_words(const StatesRow& r) {
  const std::string state = r.cell("state"), period = r.cell("period_drive_periods"),
                    measure = r.cell("verdict_measure");
  const std::string value = r.number("verdict_value"), noise = r.number("verdict_noise"),
                    threshold = r.number("verdict_threshold");
  if (measure.starts_with("f") && measure.ends_with("_line_m")) {
    const std::string line = "f/" + measure.substr(1, measure.size() - 8);
    if (state == "bouncing" && period == measure.substr(1, measure.size() - 8))
      return fmt::format(
          "bouncing with period {}: the {} lines stand out of the noise, the largest {} m against a "
          "noise floor of {} m and the threshold {} m (false alarm 1e-3); the window tests no longer "
          "period",
          period, line, value, noise, threshold);
    return fmt::format(
        "{} with period {}: no {} line stands out of the noise, the largest {} m against a noise "
        "floor of {} m and the threshold {} m (false alarm 1e-3){}",
        state, period, line, value, noise, threshold,
        period == "1" ? "" : fmt::format(", while the f/{} lines do", period));
  }
  if (measure == "harmonic_fraction")
    return state == "aperiodic"
               ? fmt::format(
                     "aperiodic: the period lines carry {} of the centre of mass's variance, under {} "
                     "(white noise: {}); the motion is broadband",
                     value, threshold, noise)
               : fmt::format(
                     "{} with period {}: the lines carry {} of the variance (at least {}; white noise: {}); "
                     "the window is too short to test a subharmonic",
                     state, period, value, threshold, noise);
  if (measure == "takeoffs") return "solid: no take-off in the observed window";
  if (measure == "airborne_fraction")
    return fmt::format("aperiodic: no take-off, but in flight {} of the window (over {}): one flight outlasts it",
                       value, threshold);
  if (measure == "peak_packing")
    return fmt::format("gas: the samples' densest packing, {} on average, is under {}", value, threshold);
  if (measure == "inverted_fraction")
    return fmt::format("Leidenfrost: the density is inverted in {} of the samples (at least {})", value, threshold);
  if (measure == "weaker_roll_circulation_m2_s")
    return fmt::format("convection: the mean flow turns about both halves of the bed over blocks of whole periods; "
                       "the weaker half's mean circulation {} m^2/s against its standard error {} m^2/s (at "
                       "least {} m^2/s, false alarm 1e-3)",
                       value, noise, threshold);
  if (measure == "undulation_alternation")
    return fmt::format(
        "undulations: the height profile reverses from period to period, alternation {} (at least "
        "{}), by more than a quarter of a diameter",
        value, threshold);
  return fmt::format("{}: {} = {} (noise {}, threshold {})", state, measure, value, noise, threshold);
}

// A 3D bed's surface pattern in words (docs/model.md section 18.7); "" where none was measured.
std::string pattern_in_words(const StatesRow& r) {
  const std::string pattern = r.cell("pattern");
  if (pattern.empty()) return "";
  if (pattern == "flat")
    return fmt::format("its surface is flat: no height field repeats at f/2 or f/4 (coherence {}, at least {})",
                       r.number("pattern_coherence"), r.number("pattern_coherence_threshold"));
  return fmt::format(
      "its surface pattern is {} at f/{}: wavelength {} mm, coherence {} (standard error {}, at least {}), angular "
      "harmonics C2 {}, C4 {}, C6 {} on its ring (at least 0.5 names a lattice)",
      pattern, r.cell("pattern_period_drive_periods"), r.number("pattern_wavelength_m", 3, 1e3),
      r.number("pattern_coherence"), r.number("pattern_coherence_se"), r.number("pattern_coherence_threshold"),
      r.number("pattern_order_2", 2), r.number("pattern_order_4", 2), r.number("pattern_order_6", 2));
}

// The row's point folder inside DIR, "fields/gamma_3_grains_300_f_15"; "" for a row not
// of this program.
std::string point_folder(const StatesRow& r, bool hold_frequency) {
  try {
    return "fields/" + fields_name(parse_double(r.cell("gamma")), std::stoi(r.cell("grains")), hold_frequency,
                                   parse_double(r.cell(hold_frequency ? "frequency_hz" : "amplitude_m")));
  } catch (const std::exception&) {
    return "";
  }
}

// A row's point folder holding its surface's tables (a 3D bed); "" if none.
std::string surface_folder(const fs::path& dir, const StatesRow& r, bool hold_frequency) {
  const std::string folder = r.cell("pattern").empty() ? "" : point_folder(r, hold_frequency);
  return !folder.empty() && fs::exists(dir / folder / kSurfaceHeightCsv) && fs::exists(dir / folder / kSurfaceSpectrumCsv)
             ? folder
             : "";
}

// "stripes f/2, 10.1 mm", "flat", "" (none measured).
std::string pattern_cell(const StatesRow& r) {
  const std::string pattern = r.cell("pattern");
  if (pattern.empty() || pattern == "flat") return pattern;
  return fmt::format("{} f/{}, {} mm", pattern, r.cell("pattern_period_drive_periods"),
                     r.number("pattern_wavelength_m", 3, 1e3));
}

// What a verdict's measure (states.csv's verdict_measure) is, with its unit.
std::string measure_in_words(const std::string& measure) {
  if (measure.starts_with("f") && measure.ends_with("_line_m"))
    return fmt::format("f/{} line amplitude [m]", measure.substr(1, measure.size() - 8));
  static constexpr std::pair<std::string_view, std::string_view> kNames[] = {
      {"harmonic_fraction", "variance on the period lines [-]"},
      {"takeoffs", "take-offs in the window"},
      {"airborne_fraction", "time in flight [-]"},
      {"peak_packing", "samples' densest packing [-]"},
      {"inverted_fraction", "samples with inverted density [-]"},
      {"weaker_roll_circulation_m2_s", "weaker half's mean circulation over blocks [m^2/s]"},
      {"undulation_alternation", "height profile's alternation [-]"}};
  for (const auto& [name, words] : kNames)
    if (measure == name) return std::string(words);
  return measure;
}

// "bouncing, period 2", "aperiodic".
std::string state_with_period(const std::string& state, const std::string& period) {
  return state == "bouncing" && !period.empty() ? fmt::format("{}, period {}", state, period) : state;
}

// The points' table: the parameters, the state and the measure behind it.
std::string points_table_html(const fs::path& dir, const StatesTable& t, bool bed, bool hold_frequency) {
  std::string h = "<table>\n<tr><th>&Gamma;</th><th>N</th><th>f [Hz]</th><th>A [mm]</th>";
  if (bed) h += "<th>depth [layers]</th>";
  bool patterns = false;
  for (const auto& row : t.rows) patterns |= !StatesRow{t, row}.cell("pattern").empty();
  h += "<th>state</th><th>deciding measure</th><th>value</th><th>noise</th><th>threshold</th><th>inelastic "
       "ball</th>";
  if (patterns) h += "<th>surface pattern</th>";
  h += "</tr>\n";
  for (const auto& row : t.rows) {
    const StatesRow r{t, row};
    const auto td = [](const std::string& text, bool left = false) {
      return fmt::format("<td{}>{}</td>", left ? " class=\"l\"" : "", html_escape(text));
    };
    const std::string measure = r.cell("verdict_measure");
    h += "<tr>" + td(shortest_number_text(r.cell("gamma"))) + td(r.cell("grains")) + td(r.number("frequency_hz", 4)) +
         td(r.number("amplitude_m", 4, 1e3));
    if (bed) h += td(r.number("layers", 4));
    h += td(state_with_period(r.cell("state"), r.cell("period_drive_periods")), true);
    h += fmt::format("<td class=\"l\">{} <code>{}</code></td>", html_escape(measure_in_words(measure)),
                     html_escape(measure));
    h += td(r.number("verdict_value")) + td(r.number("verdict_noise")) + td(r.number("verdict_threshold")) +
         td(state_with_period(r.cell("inelastic_ball_state"), r.cell("inelastic_ball_period")), true);
    if (patterns) {
      // Its picture beside it, where one was drawn (a 3D bed's point), linked to its SVG.
      const std::string folder = surface_folder(dir, r, hold_frequency);
      if (!folder.empty() && fs::exists(dir / folder / "states_pattern.png"))
        h += fmt::format(
            "<td class=\"l\">{0}<br><a href=\"{1}/states_pattern.svg\"><img src=\"{1}/states_pattern.png\" "
            "alt=\"the surface's top view and spectrum\" width=\"320\"></a></td>",
            html_escape(pattern_cell(r)), html_escape(folder));
      else
        h += td(pattern_cell(r), true);
    }
    h += "</tr>\n";
  }
  return h + "</table>\n";
}

// DIR/index.html: the figures, each verdict in words, the points' table (the full
// table linked) and, for a bed, each point's fields for ParaView.
std::string states_index_html(const fs::path& dir, const StatesTable& t, const std::string& what,
                              const std::vector<Figure>& figures, bool bed, bool hold_frequency) {
  std::string h =
      "<!doctype html>\n<html><head><meta charset=\"utf-8\"><title>shakedem states</title>\n"
      "<style>body{font-family:sans-serif;margin:2em}table{border-collapse:collapse;font-size:85%}"
      "td,th{border:1px solid #bbb;padding:2px 6px;text-align:right}td.l{text-align:left}"
      "th{background:#eee}code{font-size:90%;color:#555}</style></head><body>\n";
  h += fmt::format("<h1>States past the onset: {}</h1>\n", html_escape(what));
  h += fmt::format(
      "<p>Written by shakedem {} (<code>shakedem states</code>; <code>shakedem plot DIR</code> redraws "
      "the figures and this page from the tables). The criteria and thresholds of each verdict are in "
      "docs/model.md, section 18; published boundaries with their sources are in <a "
      "href=\"published_boundaries.csv\">published_boundaries.csv</a>.</p>\n",
      html_escape(git_describe()));
  for (const Figure& f : figures)
    h += fmt::format(
        "<figure><img src=\"{0}.svg\" alt=\"{1}\" style=\"max-width:100%\"><figcaption>{1} "
        "(<a href=\"{0}.png\">png</a>)</figcaption></figure>\n",
        html_escape(f.name), html_escape(f.title));
  if (!t.rows.empty()) {
    h += "<h2>Verdicts</h2>\n<ul>\n";
    for (const auto& row : t.rows) {
      const StatesRow r{t, row};
      const std::string pattern = pattern_in_words(r);
      h += fmt::format("<li>Gamma = {}, N = {}, f = {} Hz: {}{}.</li>\n", html_escape(r.cell("gamma")),
                       html_escape(r.cell("grains")), html_escape(r.cell("frequency_hz")),
                       html_escape(verdict_in_words(r)),
                       pattern.empty() ? std::string() : fmt::format("; {}", html_escape(pattern)));
    }
    h += "</ul>\n<h2>The points</h2>\n<p>Each point's drive, its state and the measure that decided it: its value, "
         "its noise (- where none is estimated) and the threshold it was held against, in the measure's unit. "
         "Every measure of every point is in <a href=\"states.csv\">states.csv</a>.</p>\n";
    h += points_table_html(dir, t, bed, hold_frequency);
  }
  h += "<p>Tables: <a href=\"states.csv\">states.csv</a> (every measure of every point), "
       "<a href=\"takeoff.csv\">takeoff.csv</a>";
  if (bed) h += ", <a href=\"profiles.csv\">profiles.csv</a>";
  h += ", <a href=\"scenario.toml\">scenario.toml</a>.</p>\n";
  if (bed && !t.rows.empty()) {
    h += "<h2>Fields (ParaView)</h2>\n<p>Coarse-grained density, solid fraction, velocity, granular temperature and "
         "stress (Gaussian kernel of one mean radius): the time average and the phase-resolved series of each "
         "point.</p>\n<ul>\n";
    for (const auto& row : t.rows) {
      const StatesRow r{t, row};
      const std::string folder = point_folder(r, hold_frequency);
      if (folder.empty()) continue;  // a row not of this program: no link
      const std::string surface = surface_folder(dir, r, hold_frequency);
      h += fmt::format(
          "<li>Gamma = {0}, N = {1}: <a href=\"{2}.vti\">{3}.vti</a>, <a href=\"{2}.pvd\">{3}.pvd</a>{4}</li>\n",
          html_escape(r.cell("gamma")), html_escape(r.cell("grains")), html_escape(folder),
          html_escape(folder.substr(7)),
          surface.empty() ? std::string()
                          : fmt::format("; the surface: <a href=\"{0}/{1}\">{1}</a>, <a href=\"{0}/{2}\">{2}</a>",
                                        html_escape(surface), kSurfaceHeightCsv, kSurfaceSpectrumCsv));
    }
    h += "</ul>\n";
  }
  return h + "</body></html>\n";
}

// The rows' distinct values of a column, ascending; a ParameterError naming the row
// for a cell that is not a number.
std::vector<double> distinct_values(const StatesTable& t, std::string_view name, const fs::path& csv) {
  std::set<double> values;
  const std::size_t i = t.column(name);
  for (std::size_t k = 0; k < t.rows.size(); ++k) {
    const std::string cell = i < t.rows[k].size() ? std::string(t.rows[k][i]) : std::string();
    try {
      const double v = parse_double(cell);
      if (!std::isfinite(v)) throw std::invalid_argument(cell);
      values.insert(v);
    } catch (const std::invalid_argument&) {
      throw ParameterError(fmt::format("{}:{}: {} = \"{}\": not a number", csv.string(), k + 2, name, cell));
    }
  }
  return {values.begin(), values.end()};
}

std::string listed(const std::vector<double>& v, double scale) {
  std::string out;
  for (double x : v) out += (out.empty() ? "" : ", ") + fmt::format("{:g}", x * scale);
  return out;
}

}  // namespace

StatesReport write_states_report(const fs::path& dir, bool bed, bool hold_frequency, bool figures) {
  const fs::path csv = dir / "states.csv";
  const StatesTable t = read_states_table(csv);
  const std::vector<double> grains = distinct_values(t, "grains", csv);
  const std::vector<double> held = distinct_values(t, hold_frequency ? "frequency_hz" : "amplitude_m", csv);
  const std::string sizes = listed(grains, 1);
  const std::string fixed = held.empty()     ? std::string()
                            : hold_frequency ? fmt::format("f = {} Hz", listed(held, 1))
                                             : fmt::format("A = {} mm", listed(held, 1e3));
  StatesReport out;
  if (figures && !t.rows.empty()) {  // (no figure of an empty table: every point failed)
    // The diagram's vertical axis: the depth, or the held drive parameter when it alone varies.
    const char* y =
        grains.size() == 1 && held.size() > 1 ? (hold_frequency ? "frequency_hz" : "amplitude_m") : "layers";
    try {
      out.figures = draw_states_figures(dir, sizes, bed, fixed, y);
    } catch (const ToolError&) {  // the report is written all the same, without figures
      out.not_drawn = std::current_exception();
    }
  }
  const std::string system = bed ? "bed" : "column";
  const std::string what =
      sizes.empty() ? "a " + system : fmt::format("a {} of N = {} grains, {}", system, sizes, fixed);
  if (figures && !out.not_drawn) {  // each 3D point's surface, into its own folder
    for (const auto& row : t.rows) {
      const StatesRow r{t, row};
      const std::string folder = surface_folder(dir, r, hold_frequency);
      if (folder.empty()) continue;
      PatternLabels l;
      l.point = fmt::format("Γ = {}, N = {}, {}", shortest_number_text(r.cell("gamma")), r.cell("grains"),
                            hold_frequency ? fmt::format("f = {} Hz", r.number("frequency_hz", 4))
                                           : fmt::format("A = {} mm", r.number("amplitude_m", 4, 1e3)));
      l.pattern = r.cell("pattern");
      const auto value = [&](const char* name) -> double {
        try {
          return parse_double(r.cell(name));
        } catch (const std::invalid_argument&) {
          return NAN;
        }
      };
      const double period = value("pattern_period_drive_periods");
      l.period = std::isfinite(period) ? static_cast<int>(period) : 0;
      l.wavelength_m = value("pattern_wavelength_m");
      l.ring = value("pattern_ring_cycles");
      try {
        out.point_figures.push_back(draw_states_pattern_figure(dir, folder, l));
      } catch (const ToolError&) {
        out.not_drawn = std::current_exception();
        break;
      }
    }
  }
  write_file_atomically(dir / "index.html", states_index_html(dir, t, what, out.figures, bed, hold_frequency));
  return out;
}

bool is_states_folder(const fs::path& dir) {
  return fs::exists(dir / "states.csv") && fs::exists(dir / "states_plan.txt");
}

std::vector<Figure> plot_states_folder(const fs::path& dir, bool figures) {
  Scenario s = load_scenario(dir / "scenario.toml");
  finalize(s);
  if (s.is_collision())
    throw ParameterError(
        fmt::format("DIR = {}: its scenario.toml holds a collision, which has no states", dir.string()));
  // The held drive parameter: states_plan.txt's line "hold frequency_hz" or "hold amplitude_m".
  const std::string plan = read_prefix(dir / "states_plan.txt", 1 << 16);
  std::string hold;
  for (std::string_view line : split_fields(plan, '\n'))
    if (line.starts_with("hold ")) hold = std::string(line.substr(5));
  if (!plan.starts_with("shakedem states\n") || (hold != "frequency_hz" && hold != "amplitude_m"))
    throw ParameterError(
        fmt::format("DIR = {}: its states_plan.txt is not one of `shakedem states` (a line "
                    "\"hold frequency_hz\" or \"hold amplitude_m\")",
                    dir.string()));
  if (!fs::exists(dir / "published_boundaries.csv"))
    write_file_atomically(dir / "published_boundaries.csv", published_boundaries_csv());
  const StatesReport r = write_states_report(dir, s.is_bed(), hold == "frequency_hz", figures);
  if (r.not_drawn) std::rethrow_exception(r.not_drawn);
  std::vector<Figure> all = r.figures;
  all.insert(all.end(), r.point_figures.begin(), r.point_figures.end());
  return all;
}

}  // namespace shakedem::cli
