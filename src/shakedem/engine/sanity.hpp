// The sanity check after each force evaluation: non-finite values or a
// runaway overlap stop the run with a diagnostic.
// (Part of Simulation<D>: included by engine/simulation.hpp.)
#pragma once

#include "shakedem/engine/simulation.hpp"

namespace shakedem {

// The sum of the forces and positions of grains [a, e), components d0 ..
// D-1: NaN or inf if any is (check_sanity; the threaded loop, per block;
// only whether it is finite is used, so the order does not matter). Eight
// running sums in four two-lane vectors, written as such (GNU vector
// extension): one sum is a chain of dependent additions, and the same eight
// sums as an array of doubles, left to the vectorizer, took 2.5 us per step
// of the 5184 bench bed in the serial loop but 8 us inside the threaded
// loop's region (these take 2.5 us in both).
template <int D>
inline double Simulation<D>::finite_sum(std::size_t d0, std::size_t a, std::size_t e) const {
  using V2 = double __attribute__((vector_size(16)));
  const auto load = [](const double* p) {
    V2 v;
    std::memcpy(&v, p, sizeof v);
    return v;
  };
  const std::size_t n = s_.n;
  V2 acc[4] = {};
  double tail = 0.0;
  for (std::size_t d = d0; d < static_cast<std::size_t>(D); ++d) {
    const double* __restrict f = s_.force.data() + d * n;
    const double* __restrict x = s_.pos.data() + d * n;
    std::size_t i = a;
    for (; i + 8 <= e; i += 8)
      for (std::size_t l = 0; l < 4; ++l) acc[l] += load(f + i + 2 * l) + load(x + i + 2 * l);
    for (; i < e; ++i) tail += f[i] + x[i];
  }
  const V2 s = (acc[0] + acc[1]) + (acc[2] + acc[3]);
  return s[0] + s[1] + tail;
}

// NaN anywhere, or an overlap far outside the contact law's validity, stops
// the run with a diagnostic instead of producing garbage.
// threaded: the threaded loop summed each block's forces and positions
// into threaded_finite_check_ (finite_sum, each thread its own, as for
// needs_rebuild).
template <int D>
inline void Simulation<D>::check_sanity(double t, bool threaded) const {
  double sum = chain_finite_check_;  // NaN or inf if any term is: the order of the sum does not matter
  if (threaded) {
    sum = threaded_finite_check_;
  } else if (!chain_) {
    sum = finite_sum(first_moving_component(), 0, s_.n);
  }
  if (!std::isfinite(sum)) {
    std::size_t bad = 0;
    for (std::size_t k = 0; k < s_.pos.size(); ++k)
      if (!std::isfinite(s_.pos[k]) || !std::isfinite(s_.force[k])) {
        bad = k % s_.n;
        break;
      }
    throw SimulationError(fmt::format(
        "non-finite position or force at t = {:.9g} s (step {}), grain {}: the time step {:g} s is probably "
        "too large for the contacts, or an input is not finite",
        t, step_, bad, opt_.dt_s));
  }
  if (max_rel_overlap_ > opt_.max_overlap_fraction)
    throw SimulationError(fmt::format(
        "runaway overlap at t = {:.9g} s (step {}): {:.6g} x the grain radius exceeds the limit {:g}; the "
        "contact law is far outside its range (grains passing through each other?). Reduce dt_s = {:g} s or "
        "check the impact speeds",
        t, step_, max_rel_overlap_, opt_.max_overlap_fraction, opt_.dt_s));
}

}  // namespace shakedem
