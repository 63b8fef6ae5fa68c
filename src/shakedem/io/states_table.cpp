#include "shakedem/io/states_table.hpp"

#include <fmt/format.h>

#include <fstream>
#include <iterator>

#include "shakedem/base/error.hpp"
#include "shakedem/experiment/states/published.hpp"

namespace shakedem {

namespace {
std::string num(double v) { return std::isfinite(v) ? fmt::format("{}", v) : ""; }
}  // namespace

std::string states_csv_row(const StatePoint& p) {
  const MotionVerdict& v = p.verdict;
  const TakeoffStatistics& t = v.takeoff;
  const double ratio = p.com_amplitude_f_m > 0 ? p.com_amplitude_f2_m / p.com_amplitude_f_m : NAN;
  double peak = NAN, at = NAN;
  for (std::size_t k = 0; k < p.packing_profile.size(); ++k)
    if (!(p.packing_profile[k] <= peak)) peak = p.packing_profile[k], at = (static_cast<double>(k) + 0.5) * p.profile_bin_m;
  const Circulation& c = p.circulation;
  std::string lines;
  for (const LineFamily& f : v.spectrum.families)
    fmt::format_to(std::back_inserter(lines), ",{},{}", num(f.tested ? f.power_over_noise : NAN),
                   num(f.tested ? f.threshold : NAN));
  const FlowNoise& fn = p.flow_noise;
  const PatternVerdict& pt = p.pattern;
  return fmt::format("{},{},{},{},{},{},{},{},{},{}{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n",
                     point_key(p), num(p.amplitude_m), num(p.layers), p.state, v.period, p.evidence.measure,
                     num(p.evidence.value), num(p.evidence.noise), num(p.evidence.threshold),
                     num(v.spectrum.harmonic_fraction), lines, num(ratio), num(p.com_amplitude_f_m),
                     num(p.com_amplitude_f2_m), num(p.com_amplitude_f4_m), t.takeoffs, num(t.mean_phase_rad),
                     num(t.spread_rad), num(t.quantile_rad[0]), num(t.quantile_rad[1]), num(t.quantile_rad[2]),
                     num(p.airborne_fraction), num(peak), num(at), num(p.peak_packing), num(p.inversion_contrast),
                     num(p.inverted_fraction), num(c.left_m2_s), num(c.right_m2_s), num(c.roll_speed_m_s),
                     num(c.thermal_speed_m_s), num(p.undulation.alternation), num(p.undulation.amplitude_m),
                     p.ball.state, p.ball.period, p.steps, num(fn.left_mean_m2_s), num(fn.left_se_m2_s),
                     num(fn.right_mean_m2_s), num(fn.right_se_m2_s), num(fn.t_threshold), p.convection_rolls, pt.pattern,
                     pt.period, num(pt.wavelength_m), num(pt.coherence), num(pt.coherence_se),
                     num(pt.coherence_threshold), num(pt.order2), num(pt.order4), num(pt.order6), num(pt.ring),
                     num(pt.amplitude_m), num(p.pattern_phase_rad), num(p.wall_time_s));
}

std::string profiles_csv_header(int phase_bins) {
  std::string h = "gamma,grains,frequency_hz,height_m,packing_fraction";
  for (int k = 0; k < phase_bins; ++k) h += fmt::format(",packing_phase_{}", k);
  return h;
}

std::string profile_csv_rows(const StatePoint& p) {
  std::string out;
  for (std::size_t k = 0; k < p.packing_profile.size(); ++k) {
    out += fmt::format("{},{},{}", point_key(p), num((static_cast<double>(k) + 0.5) * p.profile_bin_m),
                       num(p.packing_profile[k]));
    for (const auto& phase : p.phase_packing_profiles)
      fmt::format_to(std::back_inserter(out), ",{}", num(k < phase.size() ? phase[k] : NAN));
    out += "\n";
  }
  return out;
}

std::string takeoff_csv_rows(const StatePoint& p, const char* model) {
  std::string out;
  const auto rows = [&](const char* model, const std::vector<double>& phases) {
    for (std::size_t k = 0; k < phases.size(); ++k)
      if (std::isfinite(phases[k])) out += fmt::format("{},{},{},{}\n", point_key(p), model, k, num(phases[k]));
  };
  rows(model, p.takeoff_phase_rad);
  rows("inelastic_ball", p.ball_takeoff_phase_rad);
  return out;
}

std::string published_boundaries_csv() {
  std::string out = std::string(kPublishedCsvHeader) + "\n";
  for (const PublishedBoundary& b : kPublishedBoundaries)
    out += fmt::format("{},{},{},{},{},{},{},{},{},{}\n", b.label, b.transition, num(b.gamma), b.precision,
                       num(b.layers_min), num(b.layers_max), b.conditions, b.source, b.address, b.shakedem_measure);
  return out;
}

std::string point_key(double gamma, int grains, double frequency_hz) {
  return fmt::format("{},{},{}", num(gamma), grains, num(frequency_hz));
}

std::string fields_name(double gamma, int grains, bool hold_frequency, double held) {
  return fmt::format("gamma_{}_grains_{}_{}_{}", num(gamma), grains, hold_frequency ? "f" : "A", num(held));
}

std::map<std::string, std::string> rows_by_point(const std::filesystem::path& path, const std::string& header) {
  std::map<std::string, std::string> out;
  std::ifstream in(path, std::ios::binary);
  if (!in) return out;
  std::string line;
  if (!std::getline(in, line) || line != header)
    throw ParameterError(fmt::format("{}: not a table of `shakedem states` (its header differs); move it away or "
                                     "choose another --out",
                                     path.string()));
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    std::size_t end = std::string::npos;
    for (std::size_t k = 0, at = 0; k < 3; ++k, at = end + 1)
      if ((end = line.find(',', at)) == std::string::npos) break;
    if (end == std::string::npos)
      throw ParameterError(fmt::format("{}: a row without its point (gamma, grains, frequency_hz): \"{}\"; move the "
                                       "file away or choose another --out",
                                       path.string(), line.substr(0, 80)));
    out[line.substr(0, end)] += line + "\n";
  }
  return out;
}

}  // namespace shakedem
