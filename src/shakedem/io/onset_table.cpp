#include "shakedem/io/onset_table.hpp"
#include "shakedem/base/parse.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

#include "shakedem/base/number_text.hpp"
#include "shakedem/io/json.hpp"
#include "shakedem/io/record.hpp"

namespace shakedem {

namespace {

std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> cells(1);
  bool quoted = false;
  for (std::size_t k = 0; k < line.size(); ++k) {
    const char c = line[k];
    if (quoted) {
      if (c == '"' && k + 1 < line.size() && line[k + 1] == '"') cells.back() += '"', ++k;
      else if (c == '"') quoted = false;
      else cells.back() += c;
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      cells.emplace_back();
    } else {
      cells.back() += c;
    }
  }
  if (quoted) throw std::invalid_argument("a quoted cell is not closed: the row is cut short");
  return cells;
}

double parse_num(const std::string& s) { return s.empty() ? kNaN : parse_double(s); }

// The table's columns, in order: the CSV header and rows and the JSON objects all come from this list
// (read_onset_csv reads them back by position).
Record onset_record(const OnsetRow& row) {
  const OnsetResult& r = row.result;
  Record o;
  o.integer("balls", r.balls)
      .num("amplitude_m", r.amplitude_m)
      .word("protocol", keyword(r.protocol))
      .boolean("detached", r.detached)
      .num("critical_frequency_hz", r.critical_frequency_hz)
      .num("critical_acceleration_m_s2", r.critical_acceleration_m_s2)
      .num("gamma", r.gamma)
      .num("bracket_low_hz", r.bracket_low_hz)
      .num("separation_time_s", r.at_onset.time_s)
      .num("force_zero_time_s", r.at_onset.force_zero_time_s)
      .num("separation_phase_rad", r.at_onset.phase_rad)
      .num("plate_acceleration_m_s2", r.at_onset.plate_acceleration_m_s2)
      .integer("runs", r.runs)
      .integer("steps", r.steps)
      .num("wall_time_s", row.wall_time_s)
      .text("note", r.note);
  return o;
}

const std::string& csv_header() {
  static const std::string header = onset_record(OnsetRow{}).csv_header();
  return header;
}

}  // namespace

std::string onset_csv(const std::vector<OnsetRow>& rows) {
  std::string out = csv_header() + "\n";
  for (const OnsetRow& row : rows) out += onset_record(row).csv_row() + "\n";
  return out;
}

std::string onset_row_json(const OnsetRow& row) { return onset_record(row).json(); }

std::string onset_json(const std::vector<OnsetRow>& rows) {
  std::vector<std::string> objects;
  for (const OnsetRow& row : rows) objects.push_back(onset_row_json(row));
  return json::array(objects, true) + "\n";
}

namespace {
std::vector<OnsetRow> parse_onset_rows(std::istream& in, const std::string& name) {
  std::string line;
  std::getline(in, line);
  if (line != csv_header()) throw ParameterError(fmt::format("{}:1: not an onset table written by shakedem", name));
  std::vector<OnsetRow> rows;
  int lineno = 1;
  while (std::getline(in, line)) {
    ++lineno;
    if (line.empty()) continue;
    try {
      const auto c = split_csv(line);
      if (c.size() != 16) throw std::invalid_argument("wrong number of columns");
      OnsetRow row;
      OnsetResult& r = row.result;
      r.balls = std::stoi(c[0]);
      r.amplitude_m = parse_num(c[1]);
      r.protocol = protocol_from(c[2]);
      r.detached = c[3] == "true";
      r.critical_frequency_hz = parse_num(c[4]);
      r.critical_acceleration_m_s2 = parse_num(c[5]);
      r.gamma = parse_num(c[6]);
      r.bracket_low_hz = parse_num(c[7]);
      r.at_onset.detached = r.detached;
      r.at_onset.time_s = parse_num(c[8]);
      r.at_onset.force_zero_time_s = parse_num(c[9]);
      r.at_onset.phase_rad = parse_num(c[10]);
      r.at_onset.plate_acceleration_m_s2 = parse_num(c[11]);
      r.runs = std::stoi(c[12]);
      r.steps = std::stoll(c[13]);
      row.wall_time_s = parse_num(c[14]);
      r.note = c[15];
      rows.push_back(row);
    } catch (const std::exception& e) {
      throw ParameterError(fmt::format("{}:{}: unreadable row ({})", name, lineno, e.what()));
    }
  }
  return rows;
}
}  // namespace

std::vector<OnsetRow> read_onset_csv(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw ParameterError(fmt::format("{}: cannot read", path.string()));
  return parse_onset_rows(in, path.string());
}

std::vector<OnsetRow> parse_onset_csv(const std::string& text, const std::string& name) {
  std::istringstream in(text);
  return parse_onset_rows(in, name);
}

OnsetText onset_text(const OnsetResult& r) {
  const double f = r.critical_frequency_hz, lo = r.bracket_low_hz;
  if (!(std::isfinite(lo) && lo < f))
    return {fmt::format("{:.3f}", f), fmt::format("{:.3f}", r.critical_acceleration_m_s2), fmt::format("{:.4f}", r.gamma)};
  const double shrink = 1.0 - (lo / f) * (lo / f);  // A w^2 and Gamma at lo, relative to f_c's
  return {to_precision(f, f - lo), to_precision(r.critical_acceleration_m_s2, r.critical_acceleration_m_s2 * shrink),
          to_precision(r.gamma, r.gamma * shrink)};
}

std::string onset_markdown_table(const std::vector<OnsetRow>& rows) {
  std::string out =
      "| N | A [mm] | protocol | f_c [Hz] | A w_c^2 [m/s^2] | Gamma_c | separation at t [s] | runs | note |\n"
      "|---|---|---|---|---|---|---|---|---|\n";
  for (const OnsetRow& row : rows) {
    const OnsetResult& r = row.result;
    if (const OnsetText t = onset_text(r); r.detached)
      out += fmt::format("| {} | {:g} | {} | {} | {} | {} | {:.4f} | {} | {} |\n", r.balls, r.amplitude_m * 1e3,
                         keyword(r.protocol), t.frequency_hz, t.acceleration_m_s2, t.gamma, r.at_onset.time_s, r.runs,
                         r.note);
    else
      out += fmt::format("| {} | {:g} | {} | none in range | | | | {} | {} |\n", r.balls, r.amplitude_m * 1e3,
                         keyword(r.protocol), r.runs, r.note);
  }
  return out;
}

}  // namespace shakedem
