#include "shakedem/io/experiment_data.hpp"

#include "shakedem/base/atomic_file.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

#include <fmt/format.h>

#include "shakedem/base/error.hpp"

namespace shakedem {

namespace {

constexpr std::array<const char*, 4> kColumns{"balls", "frequency_hz", "critical_acceleration_m_s2",
                                              "uncertainty_m_s2"};

std::string trim(std::string s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  for (std::string cell; std::getline(ss, cell, ',');) out.push_back(trim(cell));
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

// A whole-cell number (no trailing characters), or NaN.
double to_number(const std::string& s) {
  double v = 0;
  const char* end = s.data() + s.size();
  const auto [p, ec] = std::from_chars(s.data(), end, v);
  if (ec != std::errc() || p != end) return std::numeric_limits<double>::quiet_NaN();
  return v;
}

}  // namespace

ExperimentData parse_experiment_csv(const std::string& text, const std::string& source) {
  ExperimentData data;
  data.source = source;
  std::stringstream in(text);
  std::string line;
  int lineno = 0;
  std::vector<int> column_of(kColumns.size(), -1);  // field index of each known column
  std::size_t fields = 0;
  bool have_header = false;
  auto fail = [&](const std::string& what) { throw ParameterError(fmt::format("{}:{}: {}", source, lineno, what)); };
  while (std::getline(in, line)) {
    ++lineno;
    if (lineno == 1 && line.rfind("\xEF\xBB\xBF", 0) == 0) line.erase(0, 3);  // a UTF-8 byte order mark
    const std::string t = trim(line);
    if (t.empty()) continue;
    if (t[0] == '#') {
      data.comments.push_back(trim(t.substr(1)));
      continue;
    }
    const auto cells = split(t);
    if (!have_header) {
      for (std::size_t k = 0; k < cells.size(); ++k) {
        std::size_t c = 0;
        while (c < kColumns.size() && cells[k] != kColumns[c]) ++c;
        if (c == kColumns.size())
          fail(fmt::format("column {} = \"{}\": unknown column; valid columns: balls, frequency_hz, "
                           "critical_acceleration_m_s2, uncertainty_m_s2 (optional)",
                           k + 1, cells[k]));
        if (column_of[c] >= 0) fail(fmt::format("column {} = \"{}\": given twice", k + 1, cells[k]));
        column_of[c] = static_cast<int>(k);
      }
      for (std::size_t c = 0; c < 3; ++c)
        if (column_of[c] < 0)
          fail(fmt::format("header: column \"{}\" is missing (needed: balls, frequency_hz, "
                           "critical_acceleration_m_s2; optional: uncertainty_m_s2)",
                           kColumns[c]));
      fields = cells.size();
      have_header = true;
      continue;
    }
    if (cells.size() != fields)
      fail(fmt::format("{} columns, the header has {}", cells.size(), fields));
    auto cell = [&](std::size_t c) -> const std::string& { return cells[static_cast<std::size_t>(column_of[c])]; };
    auto bad = [&](std::size_t c, const char* allowed) {
      fail(fmt::format("column {} ({}) = \"{}\": {}", column_of[c] + 1, kColumns[c], cell(c), allowed));
    };
    ExperimentPoint p;
    p.line = lineno;
    const double n = to_number(cell(0));
    if (!(n >= 1 && n <= 1e6 && n == std::floor(n))) bad(0, "must be an integer >= 1 (the number of balls)");
    p.balls = static_cast<int>(n);
    p.frequency_hz = to_number(cell(1));
    if (!(p.frequency_hz > 0) || !std::isfinite(p.frequency_hz)) bad(1, "must be a number in Hz, finite and > 0");
    p.critical_acceleration_m_s2 = to_number(cell(2));
    if (!(p.critical_acceleration_m_s2 > 0) || !std::isfinite(p.critical_acceleration_m_s2))
      bad(2, "must be a number in m/s^2, finite and > 0");
    p.uncertainty_m_s2 = std::numeric_limits<double>::quiet_NaN();
    if (column_of[3] >= 0 && !cell(3).empty()) {
      p.uncertainty_m_s2 = to_number(cell(3));
      if (!(p.uncertainty_m_s2 >= 0) || !std::isfinite(p.uncertainty_m_s2))
        bad(3, "must be a number in m/s^2, finite and >= 0, or empty");
    }
    data.points.push_back(p);
  }
  if (!have_header)
    throw ParameterError(fmt::format("{}: no header line (balls,frequency_hz,critical_acceleration_m_s2[,uncertainty_m_s2])",
                                     source));
  if (data.points.empty()) throw ParameterError(fmt::format("{}: no data rows after the header", source));
  return data;
}

ExperimentData read_experiment_csv(const std::filesystem::path& path) {
  return parse_experiment_csv(read_input_file(path, "--experiment", 16 << 20), path.string());
}

std::string experiment_csv(const ExperimentData& data) {
  std::string out = fmt::format("# measured onsets, copied by shakedem from {}\n", data.source);
  for (const std::string& c : data.comments)
    if (c.rfind("measured onsets, copied by shakedem", 0) != 0) out += "# " + c + "\n";
  out += "balls,frequency_hz,critical_acceleration_m_s2,uncertainty_m_s2\n";
  for (const ExperimentPoint& p : data.points)
    out += fmt::format("{},{},{},{}\n", p.balls, p.frequency_hz, p.critical_acceleration_m_s2,
                       std::isfinite(p.uncertainty_m_s2) ? fmt::format("{}", p.uncertainty_m_s2) : "");
  return out;
}

}  // namespace shakedem
