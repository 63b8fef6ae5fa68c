// Observables: numbers measured on a running simulation, each a free function
// of a const Simulation<D>&, and one table that names them. A table row is
// {CSV column name with its unit suffix, unit, help, significant digits in the
// CSV, the function}; the Sampler (observe/sampler.hpp) writes any list of
// rows as CSV columns, and the column's time series (series.csv) is such a
// list. Adding an observable is one function here and one row in
// kObservables.
//
// Column conventions, used by the observables below that speak of the plate,
// the heights and the top contact: wall 0 is the plate (normal +e_up, its
// level is a height), the grains are numbered from the bottom up, and "up" is
// the last axis (y in 2D, z in 3D).
#pragma once

#include <array>
#include <cstddef>
#include <string>
#include <string_view>

#include "shakedem/base/error.hpp"
#include "shakedem/engine/simulation.hpp"

namespace shakedem {

// --- the observables --------------------------------------------------------

// Time t [s].
template <int D>
double time_s(const Simulation<D>& s) {
  return s.time();
}
// Level of the plate (wall 0) now [m].
template <int D>
double plate_level_m(const Simulation<D>& s) {
  return s.wall_level(0, s.time());
}
// Height of grain i's centre [m].
template <int D>
double grain_height_m(const Simulation<D>& s, std::size_t i) {
  return s.state().pos[static_cast<std::size_t>(D - 1) * s.size() + i];
}
// Overlap of the top contact [m]: the top two grains, or grain 0 and the
// plate for a single grain (negative: a gap).
template <int D>
double top_overlap_m(const Simulation<D>& s) {
  const std::size_t n = s.size();
  return n == 1 ? s.wall_overlap(0, 0) : s.overlap(n - 2, n - 1);
}
// Normal force of the top contact [N] (0 without overlap).
template <int D>
double top_force_n(const Simulation<D>& s) {
  const std::size_t n = s.size();
  return n == 1 ? s.wall_normal_force(0, 0) : s.normal_force(n - 2, n - 1);
}
// Kinetic energy, translation and rotation, sum m v^2 / 2 + I w^2 / 2 [J].
template <int D>
double kinetic_energy_j(const Simulation<D>& s) {
  return s.kinetic_energy();
}
// Gravitational potential energy -sum m g . x [J] (zero at the origin).
template <int D>
double potential_energy_j(const Simulation<D>& s) {
  return s.potential_energy();
}
// Height of the grains' centre of mass above the plate,
// sum m_i y_i / sum m_i - plate level [m] (y_i: grain_height_m).
template <int D>
double com_height_m(const Simulation<D>& s) {
  double mh = 0.0, m = 0.0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    mh += s.state().mass[i] * grain_height_m(s, i);
    m += s.state().mass[i];
  }
  return mh / m - plate_level_m(s);
}

// --- the table ---------------------------------------------------------------

// One observable. A scalar row has `scalar`; a per-grain row has `per_grain`
// and gives one column per grain, named by `name` with {} replaced by the
// grain's index (y0_m, y1_m, ...).
template <int D>
struct Observable {
  std::string_view name;  // CSV column, SI unit as suffix
  std::string_view unit;
  std::string_view help;
  int digits;  // significant digits in the CSV: {:.<digits>g}
  double (*scalar)(const Simulation<D>&);
  double (*per_grain)(const Simulation<D>&, std::size_t);
};

template <int D>
inline constexpr auto kObservables = std::to_array<Observable<D>>({
    {"time_s", "s", "time t", 9, &time_s<D>, nullptr},
    {"plate_y_m", "m", "plate level (wall 0): offset + s(t)", 12, &plate_level_m<D>, nullptr},
    {"y{}_m", "m", "height of grain i's centre, one column per grain", 12, nullptr, &grain_height_m<D>},
    {"top_overlap_m", "m", "overlap of the top two grains (one grain: with the plate); < 0: a gap", 9,
     &top_overlap_m<D>, nullptr},
    {"top_force_n", "N", "normal force of the top contact", 9, &top_force_n<D>, nullptr},
    {"kinetic_energy_j", "J", "sum m v^2 / 2 + I w^2 / 2", 9, &kinetic_energy_j<D>, nullptr},
    {"potential_energy_j", "J", "-sum m g . x (zero at the origin)", 12, &potential_energy_j<D>, nullptr},
    {"com_height_m", "m", "centre of mass above the plate: sum m_i y_i / sum m_i - plate level", 12, &com_height_m<D>,
     nullptr},
});

// The table's names, comma separated.
template <int D>
std::string observable_names() {
  std::string out;
  for (const Observable<D>& o : kObservables<D>) {
    if (!out.empty()) out += ", ";
    out += o.name;
  }
  return out;
}

// The row called `name`; throws ParameterError naming `key` and listing every
// name if there is none.
template <int D>
const Observable<D>& find_observable(std::string_view key, std::string_view name) {
  for (const Observable<D>& o : kObservables<D>)
    if (o.name == name) return o;
  keyword_fail(key, name, "must be one of " + observable_names<D>());
}

}  // namespace shakedem
