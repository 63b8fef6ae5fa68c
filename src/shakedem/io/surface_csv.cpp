#include "shakedem/io/surface_csv.hpp"

#include <fmt/format.h>

#include <cmath>
#include <iterator>

namespace shakedem {

namespace {

std::string num(double v) { return std::isfinite(v) ? fmt::format("{}", v) : "nan"; }
// A number in the comment lines, for the reader: 6 digits.
std::string say(double v) { return std::isfinite(v) ? fmt::format("{:.6g}", v) : "none"; }

std::size_t side(const StatePoint& p) { return static_cast<std::size_t>(std::lround(std::sqrt(p.surface_m.size()))); }

// The first comment line: which point.
std::string point_line(const StatePoint& p, const char* what) {
  return fmt::format("# shakedem states: {} of the point Gamma = {}, N = {}, f = {} Hz, A = {} m (docs/model.md 18.7)\n",
                     what, say(p.gamma), p.grains, say(p.frequency_hz), say(p.amplitude_m));
}

std::string verdict_line(const StatePoint& p) {
  const PatternVerdict& v = p.pattern;
  if (v.period == 0)
    return fmt::format(
        "# verdict: flat (no field repeats at f/2 or f/4; coherence {}): the spectrum of the f/2 demodulation, "
        "shown for the picture; its ring is not measured\n",
        say(v.coherence));
  return fmt::format(
      "# verdict: {} at f/{}; dominant ring {} cycles across the box, wavelength {} m; C2 {}, C4 {}, C6 {}\n",
      v.pattern, v.period, num(v.ring), num(v.wavelength_m), say(v.order2), say(v.order4), say(v.order6));
}

}  // namespace

bool has_surface(const StatePoint& p) {
  const std::size_t n = side(p);
  return !p.surface_m.empty() && n * n == p.surface_m.size() && p.pattern.field.size() == p.surface_m.size() &&
         p.pattern.spectrum.size() == p.surface_m.size() && p.pattern_cell_m > 0;
}

std::string surface_height_csv(const StatePoint& p) {
  if (!has_surface(p)) return "";
  const std::size_t n = side(p);
  const double c = p.pattern_cell_m;
  std::string out = point_line(p, "the surface height field h(x, y)");
  fmt::format_to(std::back_inserter(out),
                 "# {0} x {0} cells of {1} m (the grid [0, {2}] m from the box's corner, grains beyond it in its edge "
                 "cells); h_m: the grains' mean height above the floor "
                 "less its mean over the cells ({3} m), at the first sample from drive phase {4} rad (the quarter of "
                 "the pattern verdict: the strongest coherence) of the last observed period\n",
                 n, say(c), say(c * static_cast<double>(n)), say(p.surface_mean_m), say(p.pattern_phase_rad));
  fmt::format_to(std::back_inserter(out),
                 "# pattern_m: the fields of every observed period at that phase demodulated at f/{} (their "
                 "alternating mean{})\n",
                 p.pattern.demodulated_period, p.pattern.demodulated_period == 4 ? ", first quadrature" : "");
  out += verdict_line(p);
  out += kSurfaceHeightCsvHeader;
  out += '\n';
  for (std::size_t iy = 0; iy < n; ++iy)
    for (std::size_t ix = 0; ix < n; ++ix)
      fmt::format_to(std::back_inserter(out), "{},{},{},{}\n", num((static_cast<double>(ix) + 0.5) * c),
                     num((static_cast<double>(iy) + 0.5) * c), num(p.surface_m[iy * n + ix]),
                     num(p.pattern.field[iy * n + ix]));
  return out;
}

std::string surface_spectrum_csv(const StatePoint& p) {
  if (!has_surface(p)) return "";
  const std::size_t n = side(p);
  const auto offset = static_cast<std::ptrdiff_t>(n / 2) - 1 + static_cast<std::ptrdiff_t>(n % 2);
  std::string out = point_line(p, "the 2D power spectrum of the surface's pattern");
  fmt::format_to(std::back_inserter(out),
                 "# S(q) = |DFT of the demodulated pattern (f/{}) under a Hann window|^2 / n^2, the verdict's own "
                 "numbers; q in cycles across the grid of {} m (q / that in 1/m), from -{} to {}\n",
                 p.pattern.demodulated_period, say(p.pattern_cell_m * static_cast<double>(n)), offset,
                 static_cast<std::ptrdiff_t>(n) - 1 - offset);
  out += verdict_line(p);
  out += kSurfaceSpectrumCsvHeader;
  out += '\n';
  for (std::size_t iy = 0; iy < n; ++iy)
    for (std::size_t ix = 0; ix < n; ++ix)
      fmt::format_to(std::back_inserter(out), "{},{},{}\n", static_cast<std::ptrdiff_t>(ix) - offset,
                     static_cast<std::ptrdiff_t>(iy) - offset, num(p.pattern.spectrum[iy * n + ix]));
  return out;
}

}  // namespace shakedem
