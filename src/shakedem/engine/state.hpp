// The particles' state, structure of arrays, SI units, double precision.
//
// Vector quantities are stored component-major: pos[d * n + i] is component d
// of grain i. Rotational quantities have kRot<D> components (1 in 2D). No
// orientation is kept: no force depends on it (round grains).
// Resting overlaps are ~1e-7 m at heights ~0.5 m, which is why everything is
// double: 1e-7 / 0.5 leaves 9 significant digits in the overlap.
#pragma once

#include <cstddef>
#include <vector>

#include "shakedem/base/vec.hpp"

namespace shakedem {

template <int D>
struct State {
  static constexpr int kR = kRot<D>;
  std::size_t n = 0;
  std::vector<double> pos, vel, force;         // D * n  [m], [m/s], [N]
  std::vector<double> angvel, torque;          // kR * n [rad/s], [N m]
  std::vector<double> radius, mass, inertia;   // n      [m], [kg], [kg m^2]
  std::vector<double> inv_mass, inv_inertia;   // n      [1/kg], [1/(kg m^2)]
  std::vector<int> material;                   // n      index into the material table

  Vec<D> position(std::size_t i) const { return gather<D>(pos, i); }
  Vec<D> velocity(std::size_t i) const { return gather<D>(vel, i); }
  Vec<D> force_on(std::size_t i) const { return gather<D>(force, i); }
  Vec<kR> angular_velocity(std::size_t i) const { return gather<kR>(angvel, i); }

  template <int M>
  Vec<M> gather(const std::vector<double>& a, std::size_t i) const {
    Vec<M> v;
    for (int d = 0; d < M; ++d) v[d] = a[static_cast<std::size_t>(d) * n + i];
    return v;
  }
  template <int M>
  void scatter(std::vector<double>& a, std::size_t i, const Vec<M>& v) {
    for (int d = 0; d < M; ++d) a[static_cast<std::size_t>(d) * n + i] = v[d];
  }
};

}  // namespace shakedem
