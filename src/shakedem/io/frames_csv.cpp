#include "shakedem/io/frames_csv.hpp"
#include "shakedem/base/parse.hpp"

#include <cmath>
#include <fstream>
#include <iterator>
#include <sstream>

#include <fmt/format.h>

#include "shakedem/base/error.hpp"

namespace shakedem {

std::string frame_csv_rows(const Frame& f, int frame_index) {
  std::string out;
  const double plate = f.wall_level("plate");
  const std::string plate_text = std::isfinite(plate) ? fmt::format("{:.12g}", plate) : "";
  for (std::size_t i = 0; i < f.size(); ++i)
    fmt::format_to(std::back_inserter(out), "{},{:.9g},{},{:.12g},{:.12g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{},{}\n",
                   frame_index, f.time_s, i, f.position[i][0], f.position[i][1], f.radius[i], f.velocity[i][0],
                   f.velocity[i][1], f.angular_velocity[i][2], f.contact_force[i][0], f.contact_force[i][1],
                   f.contacts[i], plate_text);
  return out;
}

std::vector<FrameDigest> read_frames_csv(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw ParameterError(fmt::format("{}: cannot read", path.string()));
  std::string line;
  std::getline(in, line);
  if (line != kFramesCsvHeader)
    throw ParameterError(fmt::format("{}:1: not a frames table written by shakedem", path.string()));
  std::vector<FrameDigest> out;
  int lineno = 1;
  while (std::getline(in, line)) {
    ++lineno;
    if (line.empty()) continue;
    std::vector<std::string> c;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) c.push_back(cell);
    try {
      if (c.size() < 12) throw std::invalid_argument("wrong number of columns");
      const int frame = std::stoi(c[0]);
      if (out.empty() || out.back().frame != frame) {
        FrameDigest d;
        d.frame = frame;
        d.time_s = parse_double(c[1]);
        d.top_y_m = -INFINITY;
        out.push_back(d);
      }
      FrameDigest& d = out.back();
      ++d.grains;
      if (std::stoi(c[11]) == 0) ++d.in_flight;
      d.top_y_m = std::max(d.top_y_m, parse_double(c[4]));
    } catch (const std::exception& e) {
      throw ParameterError(fmt::format("{}:{}: unreadable row ({})", path.string(), lineno, e.what()));
    }
  }
  return out;
}

}  // namespace shakedem
