#include "shakedem/io/run_summary.hpp"
#include "shakedem/base/parse.hpp"

#include <algorithm>
#include <cctype>

#include <chrono>
#include <cmath>
#include <ctime>
#include <fstream>
#include <limits>
#include <sstream>
#include <vector>

#include <fmt/format.h>

#include "shakedem/io/json.hpp"

namespace shakedem {

namespace {

std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ParameterError(fmt::format("{}: cannot read", path.string()));
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

struct Fields {
  std::map<std::string, std::string> map;
  std::string source;
  const std::string* find(const std::string& key) const {
    const auto it = map.find(key);
    return it == map.end() ? nullptr : &it->second;
  }
  double num(const std::string& key) const {
    const std::string* v = find(key);
    if (!v || v->empty()) return kNaN;
    try {
      return parse_double(*v);
    } catch (const std::exception&) {
      throw ParameterError(fmt::format("{}: {} = {}: must be a number", source, key, *v));
    }
  }
  // A whole number (a fraction is cut off); missing or null: 0. One beyond
  // the type is refused (converting it would be undefined).
  std::int64_t integer(const std::string& key) const {
    const double v = num(key);
    if (!std::isfinite(v)) return 0;
    if (!(v > -9.2e18 && v < 9.2e18))
      throw ParameterError(fmt::format("{}: {} = {}: must be an integer", source, key, escaped(*find(key))));
    return static_cast<std::int64_t>(v);
  }
  int int32(const std::string& key) const {
    const std::int64_t v = integer(key);
    if (v < std::numeric_limits<int>::min() || v > std::numeric_limits<int>::max())
      throw ParameterError(fmt::format("{}: {} = {}: must be an integer of at most 10 digits", source, key,
                                       escaped(*find(key))));
    return static_cast<int>(v);
  }
  std::string str(const std::string& key) const {
    const std::string* v = find(key);
    return v ? *v : "";
  }
  bool boolean(const std::string& key) const { return str(key) == "true"; }
};

}  // namespace

std::map<std::string, std::string> parse_flat_json(const std::string& text, const std::string& source) {
  std::map<std::string, std::string> out;
  std::size_t k = 0;
  auto fail = [&](const char* what) {
    throw ParameterError(fmt::format("{}: not a shakedem summary ({} at character {})", source, what, k));
  };
  auto ws = [&] {
    while (k < text.size() && std::isspace(static_cast<unsigned char>(text[k]))) ++k;
  };
  auto string_at = [&] {
    if (k >= text.size() || text[k] != '"') fail("expected a string");
    ++k;
    std::string s;
    while (k < text.size() && text[k] != '"') {
      char c = text[k++];
      if (c == '\\') {
        if (k >= text.size()) fail("broken escape");
        const char e = text[k++];
        switch (e) {
          case 'n': c = '\n'; break;
          case 't': c = '\t'; break;
          case 'u': {  // four hex digits; the code point as UTF-8
            unsigned cp = 0;
            for (int d = 0; d < 4; ++d, ++k) {
              const char h = k < text.size() ? text[k] : '\0';
              if (!std::isxdigit(static_cast<unsigned char>(h))) fail("a \\u escape needs four hex digits");
              cp = cp * 16 + static_cast<unsigned>(std::isdigit(static_cast<unsigned char>(h)) ? h - '0'
                                                                                               : (h | 0x20) - 'a' + 10);
            }
            if (cp >= 0x80) {
              if (cp >= 0x800) s += static_cast<char>(0xe0 | (cp >> 12)), s += static_cast<char>(0x80 | ((cp >> 6) & 0x3f));
              else s += static_cast<char>(0xc0 | (cp >> 6));
              c = static_cast<char>(0x80 | (cp & 0x3f));
            } else {
              c = static_cast<char>(cp);
            }
            break;
          }
          default: c = e;
        }
      }
      s += c;
    }
    if (k >= text.size()) fail("unterminated string");
    ++k;
    return s;
  };
  ws();
  if (k >= text.size() || text[k] != '{') fail("expected {");
  ++k;
  ws();
  if (k < text.size() && text[k] == '}') return out;
  for (;;) {
    ws();
    const std::string key = string_at();
    ws();
    if (k >= text.size() || text[k] != ':') fail("expected :");
    ++k;
    ws();
    if (k < text.size() && text[k] == '"') {
      out[key] = string_at();
    } else {
      const std::size_t b = k;
      while (k < text.size() && text[k] != ',' && text[k] != '}' && !std::isspace(static_cast<unsigned char>(text[k])))
        ++k;
      const std::string v = text.substr(b, k - b);
      if (v.empty() || v == "[" || v == "{") fail("expected a number, string, true, false or null");
      out[key] = v == "null" ? "" : v;
    }
    ws();
    if (k < text.size() && text[k] == ',') {
      ++k;
      continue;
    }
    if (k < text.size() && text[k] == '}') break;
    fail("expected , or }");
  }
  return out;
}

std::string run_summary_json(const RunSummary& r) {
  json::Object o;
  o.integer("balls", r.balls)
      .num("amplitude_m", r.amplitude_m)
      .num("frequency_hz", r.frequency_hz)
      .str("protocol", r.protocol)
      .num("duration_s", r.duration_s)
      .num("dt_s", r.dt_s)
      .num("gravity_m_s2", r.gravity_m_s2)
      .num("gamma", r.gamma)
      .integer("rows", r.rows)
      .integer("steps", r.steps)
      .boolean("interrupted", r.interrupted)
      .boolean("separated", r.separation.detached)
      .num("separation_time_s", r.separation.time_s)
      .num("separation_phase_rad", r.separation.phase_rad)
      .num("separation_plate_acceleration_m_s2", r.separation.plate_acceleration_m_s2)
      .integer("snapshot_frames", r.snapshot_frames)
      .integer("vtk_frames", r.vtk_frames)
      .str("vtk_pvd", r.vtk_pvd)
      .num("wall_time_s", r.wall_time_s)
      .str("date_utc", r.date_utc)
      .str("version", r.version);
  return o.str() + "\n";
}

RunSummary read_run_summary(const std::filesystem::path& path) {
  const Fields f{parse_flat_json(read_text(path), path.string()), path.string()};
  RunSummary r;
  r.balls = f.int32("balls");
  r.amplitude_m = f.num("amplitude_m");
  r.frequency_hz = f.num("frequency_hz");
  r.protocol = f.str("protocol");
  r.duration_s = f.num("duration_s");
  r.dt_s = f.num("dt_s");
  r.gravity_m_s2 = f.num("gravity_m_s2");
  r.gamma = f.num("gamma");
  r.rows = f.integer("rows");
  r.steps = f.integer("steps");
  r.interrupted = f.boolean("interrupted");
  r.separation.detached = f.boolean("separated");
  r.separation.time_s = f.num("separation_time_s");
  r.separation.phase_rad = f.num("separation_phase_rad");
  r.separation.plate_acceleration_m_s2 = f.num("separation_plate_acceleration_m_s2");
  r.snapshot_frames = f.int32("snapshot_frames");
  r.vtk_frames = f.int32("vtk_frames");
  r.vtk_pvd = f.str("vtk_pvd");
  r.wall_time_s = f.num("wall_time_s");
  r.date_utc = f.str("date_utc");
  r.version = f.str("version");
  if (r.balls < 1) throw ParameterError(fmt::format("{}: balls missing or < 1: not a run summary", path.string()));
  // The ParaView collection is linked from index.html: a plain file name in
  // the folder, nothing a browser would run or leave the folder for.
  const bool plain = !r.vtk_pvd.empty() && r.vtk_pvd.ends_with(".pvd") && r.vtk_pvd.front() != '.' &&
                     std::all_of(r.vtk_pvd.begin(), r.vtk_pvd.end(), [](char c) {
                       return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.';
                     });
  if (!r.vtk_pvd.empty() && !plain)
    throw ParameterError(fmt::format("{}: vtk_pvd = \"{}\": must be a file name in the folder ending in .pvd "
                                     "(letters, digits, . _ -)",
                                     path.string(), escaped(r.vtk_pvd)));
  return r;
}

std::string reproduce_info_json(const ReproduceInfo& r) {
  json::Object o;
  o.str("version", r.version)
      .str("date_utc", r.date_utc)
      .num("wall_time_s", r.wall_time_s)
      .integer("points", r.points)
      .integer("computed", r.computed)
      .integer("reused", r.reused)
      .boolean("cancelled", r.cancelled)
      .str("experiment", r.experiment);
  return o.str() + "\n";
}

ReproduceInfo read_reproduce_info(const std::filesystem::path& path) {
  const Fields f{parse_flat_json(read_text(path), path.string()), path.string()};
  ReproduceInfo r;
  r.version = f.str("version");
  r.date_utc = f.str("date_utc");
  r.wall_time_s = f.num("wall_time_s");
  r.points = f.int32("points");
  r.computed = f.int32("computed");
  r.reused = f.int32("reused");
  r.cancelled = f.boolean("cancelled");
  r.experiment = f.str("experiment");
  return r;
}

SeriesDigest read_series_digest(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw ParameterError(fmt::format("{}: cannot read", path.string()));
  std::string line;
  std::getline(in, line);
  std::vector<std::string> names;
  {
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) names.push_back(c);
  }
  auto index_of = [&](const std::string& name) {
    for (std::size_t k = 0; k < names.size(); ++k)
      if (names[k] == name) return static_cast<int>(k);
    return -1;
  };
  const int t_col = index_of("time_s"), xi_col = index_of("top_overlap_m");
  int top_col = -1;
  for (std::size_t k = 0; k < names.size(); ++k)
    if (names[k].size() > 3 && names[k][0] == 'y' && names[k].ends_with("_m") && names[k] != "plate_y_m")
      top_col = static_cast<int>(k);  // the last grain column is the top grain
  if (t_col < 0 || xi_col < 0 || top_col < 0)
    throw ParameterError(fmt::format("{}:1: not a time series written by shakedem", path.string()));
  SeriesDigest d;
  std::int64_t open = 0;
  double top0 = kNaN;
  int lineno = 1;
  std::vector<double> cells;
  while (std::getline(in, line)) {
    ++lineno;
    if (line.empty()) continue;
    cells.clear();
    std::stringstream ss(line);
    try {
      for (std::string c; std::getline(ss, c, ',');) cells.push_back(parse_double(c));
    } catch (const std::exception&) {
      throw ParameterError(fmt::format("{}:{}: unreadable row", path.string(), lineno));
    }
    if (cells.size() != names.size())
      throw ParameterError(fmt::format("{}:{}: {} columns, the header has {}", path.string(), lineno, cells.size(),
                                       names.size()));
    const double t = cells[static_cast<std::size_t>(t_col)], xi = cells[static_cast<std::size_t>(xi_col)];
    const double top = cells[static_cast<std::size_t>(top_col)];
    if (d.rows == 0) top0 = top;
    ++d.rows;
    d.duration_s = t;
    if (xi < 0) ++open;
    if (-xi > d.max_top_gap_m) d.max_top_gap_m = -xi, d.time_of_max_gap_s = t;
    d.max_top_rise_m = std::max(d.max_top_rise_m, top - top0);
  }
  d.flight_fraction = d.rows ? static_cast<double>(open) / static_cast<double>(d.rows) : 0.0;
  return d;
}

std::string utc_now() {
  const std::time_t t = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[64];
  std::strftime(buf, sizeof buf, "%Y-%m-%d %H:%M:%S UTC", &tm);
  return buf;
}

}  // namespace shakedem
