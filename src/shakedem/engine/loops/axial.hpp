// The fast paths of a column on one vertical line: axial mode (the vertical
// component alone, exact) and chain mode (the pairs (k, k+1), no pair list).
// Each is tested against the reference loop (tests/unit_axial_test.cpp).
// (Part of Simulation<D>: included by engine/simulation.hpp.)
#pragma once

#include "shakedem/engine/simulation.hpp"

namespace shakedem {

template <int D>
inline bool Simulation<D>::detect_axial() const {
  const std::size_t n = s_.n;
  for (int d = 0; d < D - 1; ++d)
    for (std::size_t i = 0; i < n; ++i)
      if (s_.pos[d * n + i] != s_.pos[d * n] || s_.vel[d * n + i] != 0.0) return false;
  for (double w : s_.angvel)
    if (w != 0.0) return false;
  for (const Wall<D>& w : walls_) {
    const Plane<D>* p = w.plane();
    if (!p) return false;        // only planes: the 1D kernels know no other shape
    if (p->vertical()) continue;  // a floor or plate: met along the axis
    if (!p->horizontal() || w.drive.kind() != DriveKind::none) return false;
    // A fixed side wall: the axis must stay at least R away from it.
    for (std::size_t i = 0; i < n; ++i)
      if (p->placed(0.0).distance(s_.position(i)) < s_.radius[i]) return false;
  }
  return true;
}

// The contact loop of axial mode: contact_loop() on the vertical component,
// in the same order, with the exact 1D geometry (distance |d|, normal
// sign(d), no tangential projection) and without the lateral components,
// rotation and side walls that stay exactly zero. It differs from the
// general loop by round-off only (tests/unit_axial_test.cpp).
template <int D>
template <class NL>
inline void Simulation<D>::axial_contact_loop(const NL& nl) {
  const std::size_t n = s_.n;
  constexpr std::size_t up = D - 1;
  double* __restrict fy = s_.force.data() + up * n;
  const double* __restrict y = s_.pos.data() + up * n;
  const double* __restrict vy = s_.vel.data() + up * n;
  const double* __restrict r = s_.radius.data();
  const double g = gravity_[up];
  for (std::size_t i = 0; i < n; ++i) fy[i] = s_.mass[i] * g;
  std::size_t contacts = 0;
  double max_rel = 0.0;
  for (std::size_t k = 0; k < pairs_.size(); ++k) {
    const std::size_t i = pairs_[k].i, j = pairs_[k].j;
    // On a line the geometry is exact: distance |d|, normal sign(d).
    const double d = y[j] - y[i];
    const double dist = std::abs(d);
    const double xi = r[i] + r[j] - dist;
    if (xi <= 0.0) continue;
    const double nrm = std::copysign(1.0, d);
    const double rate = (vy[i] - vy[j]) * nrm;
    const double fn = nl.force(pair_coef(k), xi, rate);
    const double fi = -(nrm * fn);
    fy[i] += fi;
    fy[j] += -fi;
    ++contacts;
    max_rel = std::max(max_rel, xi * pair_inv_rmin_[k]);
  }
  axial_wall_loop(nl, contacts, max_rel);
  contacts_ = contacts;
  max_rel_overlap_ = max_rel;
}

// The walls of axial mode (floors and ceilings; side walls are never
// touched), after the grain contacts, adding to contacts and max_rel.
template <int D>
template <class NL>
inline void Simulation<D>::axial_wall_loop(const NL& nl, std::size_t& contacts, double& max_rel) {
  const std::size_t n = s_.n;
  constexpr std::size_t up = D - 1;
  double* __restrict fy = s_.force.data() + up * n;
  const double* __restrict y = s_.pos.data() + up * n;
  const double* __restrict vy = s_.vel.data() + up * n;
  const double* __restrict r = s_.radius.data();
  for (std::size_t w = 0; w < walls_.size(); ++w) {
    const Plane<D>& wall = *walls_[w].plane();  // axial mode: planes only (detect_axial)
    const double ny = wall.normal[up];
    if (ny == 0.0) continue;  // side walls: never touched in axial mode
    const double level = wall.offset_m + wall_kin_[w].position_m;
    const double wall_vy = ny * wall_kin_[w].velocity_m_s;
    for (std::size_t c = wall_cand_begin_[w]; c < wall_cand_begin_[w + 1]; ++c) {
      const std::size_t i = wall_cand_[c];
      const double xi = r[i] - (ny * y[i] - level);
      if (xi <= 0.0) continue;
      const double nrm = -ny;
      const double rate = (vy[i] - wall_vy) * nrm;
      const double fn = nl.force(wall_coef_[w * n + i], xi, rate);
      fy[i] += -(nrm * fn);
      ++contacts;
      max_rel = std::max(max_rel, xi / r[i]);
    }
  }
}

// Chain mode: the grains numbered bottom to top with strictly increasing
// heights (then they stay in that order: see engine/loops/chain.hpp).
template <int D>
inline bool Simulation<D>::detect_chain() const {
  const double* y = s_.pos.data() + (D - 1) * s_.n;
  for (std::size_t i = 0; i + 1 < s_.n; ++i)
    if (!(y[i + 1] > y[i])) return false;
  return true;
}

// The chain's pair coefficients, and the walls' candidates: only the lowest
// grain can reach a floor and only the highest a ceiling (any other would
// have to overlap a neighbour by more than a radius first).
template <int D>
inline void Simulation<D>::setup_chain() {
  const std::size_t n = s_.n;
  const std::size_t m = n > 0 ? n - 1 : 0;
  chain_rho_.resize(m);
  chain_m_eff_.resize(m);
  chain_inv_rmin_.resize(m);
  chain_fn_.assign(n + 1, 0.0);
  for (std::size_t k = 0; k + 1 < n; ++k) {
    const PairCoefficients pc = pair_coefficients(k, k + 1);
    chain_rho_[k] = pc.rho;
    chain_m_eff_[k] = pc.m_eff;
    chain_inv_rmin_[k] = 1.0 / std::min(s_.radius[k], s_.radius[k + 1]);
  }
  weight_.resize(n);
  for (std::size_t i = 0; i < n; ++i) weight_[i] = s_.mass[i] * gravity_[D - 1];
  wall_cand_.clear();
  for (std::size_t w = 0; w < walls_.size(); ++w) {
    wall_cand_begin_[w] = wall_cand_.size();
    const double ny = walls_[w].plane()->normal[D - 1];  // axial mode: planes only
    if (n > 0 && ny > 0.0) wall_cand_.push_back(0);
    if (n > 0 && ny < 0.0) wall_cand_.push_back(static_cast<std::uint32_t>(n - 1));
  }
  wall_cand_begin_[walls_.size()] = wall_cand_.size();
}

template <int D>
template <class NL>
inline void Simulation<D>::chain_contact_loop(const NL& nl) {
  const std::size_t n = s_.n;
  constexpr std::size_t up = D - 1;
  const ChainArrays a{
      s_.pos.data() + up * n, s_.vel.data() + up * n, s_.radius.data(), weight_.data(),           chain_rho_.data(),
      chain_m_eff_.data(),    chain_inv_rmin_.data(), chain_fn_.data(), s_.force.data() + up * n, n};
  const ChainResult res = chain_forces(normal_, a);  // the law variant: chain.cpp compiles the kernel per law
  std::size_t contacts = res.contacts;
  double max_rel = res.max_rel_overlap;
  axial_wall_loop(nl, contacts, max_rel);
  contacts_ = contacts;
  max_rel_overlap_ = max_rel;
  // The walls touch only grain 0 and grain n - 1 (their forces changed after the kernel).
  const double* fy = s_.force.data() + up * n;
  chain_finite_check_ = n > 0 ? res.finite_check + fy[0] + fy[n - 1] : 0.0;
}

}  // namespace shakedem
