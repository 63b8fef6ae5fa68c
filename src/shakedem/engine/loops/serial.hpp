// The reference force loop: every listed pair in list order, then every
// wall's candidates. The threaded loop (loops/threaded.hpp) sums each grain's
// forces in the same order and is tested against it bit for bit.
// (Part of Simulation<D>: included by engine/simulation.hpp.)
#pragma once

#include <bit>
#include <cstdint>

#include "shakedem/engine/simulation.hpp"

namespace shakedem {

// One listed grain-grain pair k: false without overlap, else the force on i
// (on j: its opposite), the torques on i and j, and xi / min(R_i, R_j).
// n points from i to j; the force on i is -F_n n + F_t, F_n by the normal
// law [N], F_t by the tangential law [N] from the contact-point velocity
// (docs/model.md section 2; the same lines for D = 2 and 3).
// A law with history (cundall_strack) keeps the pair's tangential
// displacement in pair_hist_[k]: advanced here, reset to 0 without contact.
template <int D>
template <class NL, class TL>
[[gnu::always_inline]] inline bool Simulation<D>::pair_contact(std::size_t k, std::size_t i, std::size_t j,
                                                               const NL& nl, const TL& tl, V& fi, A& ti, A& tj,
                                                               double& rel) {
  if (!pair_touching(i, j)) {
    if constexpr (TL::kHistory) pair_hist_[k] = V{};
    return false;
  }
  pair_force(k, i, j, nl, tl, fi, ti, tj, rel);
  return true;
}

// Whether grains i and j overlap: |x_j - x_i| < R_i + R_j; on the way
// d = x_j - x_i [m] and dist2 = d . d [m^2].
template <int D>
[[gnu::always_inline]] inline bool Simulation<D>::pair_touching(std::size_t i, std::size_t j, V& d,
                                                                double& dist2) const {
  d = s_.position(j) - s_.position(i);
  dist2 = dot(d, d);
  const double reach = s_.radius[i] + s_.radius[j];
  return dist2 < reach * reach;
}

// pair_contact's force of a pair known to overlap (pair_touching); a law with
// history advances the pair's displacement by the step.
template <int D>
template <class NL, class TL>
[[gnu::always_inline]] inline void Simulation<D>::pair_force(std::size_t k, std::size_t i, std::size_t j, const NL& nl,
                                                             const TL& tl, V& fi, A& ti, A& tj, double& rel) {
  if constexpr (TL::kHistory) {
    pair_force_at(k, i, j, nl, tl, hist_dt_, pair_hist_[k], fi, ti, tj, rel);
  } else {
    V none{};
    pair_force_at(k, i, j, nl, tl, 0.0, none, fi, ti, tj, rel);
  }
}

// The force of an overlapping pair k = (i, j) with the tangential
// displacement `hist` advanced by dt (a law with history; 0: evaluated as it
// stands), the state untouched otherwise (loops/pair_kernel.hpp).
template <int D>
template <class NL, class TL>
[[gnu::always_inline]] inline void Simulation<D>::pair_force_at(std::size_t k, std::size_t i, std::size_t j,
                                                                const NL& nl, const TL& tl, double dt, V& hist, V& fi,
                                                                A& ti, A& tj, double& rel) const {
  pair_kernel<D>(grain_view(), k, i, j, nl, tl, dt, hist, fi, ti, tj, rel);
}

// Grain i against wall w, placed where the drive has moved it (its shape's
// Placed): false without overlap, else the force and torque on the grain
// and xi / R. The inward normal m points into the grains; the contact normal
// from grain to wall is -m; the wall's surface moves with wall_vel.
// Candidate c of the wall lists (wall_cand_[c] = i) holds the history.
template <int D>
template <class NL, class TL, class Placed>
[[gnu::always_inline]] inline bool Simulation<D>::wall_contact(std::size_t w, std::size_t c, std::size_t i,
                                                               const NL& nl, const TL& tl, const Placed& shape,
                                                               const V& wall_vel, V& f, A& t, double& rel) {
  double xi;
  if constexpr (TL::kHistory) {
    const bool hit = wall_contact_at(w, i, nl, tl, shape, wall_vel, hist_dt_, wall_hist_[c], f, t, rel, xi);
    if (!hit) wall_hist_[c] = V{};
    return hit;
  } else {
    V none{};
    return wall_contact_at(w, i, nl, tl, shape, wall_vel, 0.0, none, f, t, rel, xi);
  }
}

// wall_contact with the tangential displacement `hist` advanced by dt (0: as
// it stands), the state untouched otherwise; also the overlap xi [m].
template <int D>
template <class NL, class TL, class Placed>
[[gnu::always_inline]] inline bool Simulation<D>::wall_contact_at(std::size_t w, std::size_t i, const NL& nl,
                                                                  const TL& tl, const Placed& shape, const V& wall_vel,
                                                                  double dt, V& hist, V& f, A& t, double& rel,
                                                                  double& xi) const {
  const V x = s_.position(i);
  V inward;
  xi = s_.radius[i] - shape.probe(x, inward);
  if (xi <= 0.0) return false;
  const V nrm = -inward;
  const V vrel = s_.velocity(i) - wall_vel;
  const double rate = dot(vrel, nrm);
  const double fn = nl.force(wall_coef_[w * s_.n + i], xi, rate);
  const V vc = vrel + cross(s_.angular_velocity(i), nrm * s_.radius[i]);
  const V vt = vc - nrm * rate;  // the rotational part is perpendicular to n
  V ft;
  if constexpr (TL::kHistory)
    ft = tl.template force<D>(vt, std::max(fn, 0.0), nrm, nl.stiffness(wall_coef_[w * s_.n + i], xi), dt, hist);
  else
    ft = tl.template force<D>(vt, std::max(fn, 0.0));
  f = ft - nrm * fn;
  t = torque(nrm * s_.radius[i], ft);
  rel = xi / s_.radius[i];
  return true;
}

template <int D>
template <class NL, class TL>
inline void Simulation<D>::contact_loop(const NL& nl, const TL& tl) {
  std::size_t contacts = 0;
  double max_rel = 0.0;
  block_forces(nl, tl, kSerial, 0, s_.n, 0, contacts, max_rel);
  for (std::size_t w = 0; w < walls_.size(); ++w)
    block_walls(nl, tl, w, wall_cand_begin_[w], wall_cand_begin_[w + 1], contacts, max_rel);
  contacts_ = contacts;
  max_rel_overlap_ = max_rel;
}

// The grain-grain forces of the block of grains [a, e): gravity, then the
// pairs in list order, in three passes.
// 1. Which listed pairs overlap, in list order, into touching_ (the
//    block's pairs' own range of it; own_ the same without the boundary
//    slots): every index is written and the count advances only over those
//    that touch, so there is no branch on the outcome. (As a branch in the
//    force loop, the test made the cost per grain grow with N: 55 ns per
//    particle-step on the 5184 bench bed, 82 on the 20 000 one; the predictor can apparently learn the sequence of
//    outcomes, which repeats from step to step, only on a small bed.
//    docs/model.md, Threads.)
// 2. The force of each touching pair (pair_batch, several pairs per vector:
//    loops/pair_kernel.hpp), into pair_out_.
// 3. Each one added to i and (negated) to j in memory, in list order: grain
//    i's terms come after everything it received from pairs (h, i), h < i,
//    the same additions in the same order as the serial loop.
// A pair whose j lies beyond the block (threaded loop only) was computed
// into boundary slot `cursor` (the next one, in list order): it enters pass
// 3 as that slot (flagged, if it touched), from which i takes its share;
// j's block added j's before. `block` is the block's index t in part_
// (kSerial for the serial loop: no boundary pairs).
template <int D>
template <class NL, class TL>
[[gnu::always_inline]] inline void Simulation<D>::block_forces(const NL& nl, const TL& tl, std::size_t block,
                                                               std::size_t a, std::size_t e, std::size_t cursor,
                                                               std::size_t& contacts, double& max_rel) {
  const std::size_t n = s_.n;
  for (int d = 0; d < D; ++d)
    for (std::size_t i = a; i < e; ++i) s_.force[d * n + i] = s_.mass[i] * gravity_[d];
  for (int d = 0; d < kR; ++d)
    for (std::size_t i = a; i < e; ++i) s_.torque[d * n + i] = 0.0;
  if (const double c = drag_; c > 0.0) {  // background damping (SimulationOptions::drag_per_s)
    for (int d = 0; d < D; ++d)
      for (std::size_t i = a; i < e; ++i) s_.force[d * n + i] -= c * s_.mass[i] * s_.vel[d * n + i];
    for (int d = 0; d < kR; ++d)
      for (std::size_t i = a; i < e; ++i) s_.torque[d * n + i] = -c * s_.inertia[i] * s_.angvel[d * n + i];
  }
  if (block != kSerial) add_incoming(block);
  const std::size_t k0 = pair_row_[a], k1 = pair_row_[e];
  std::uint32_t* const hit = touching_.data() + k0;
  std::uint32_t* const own = own_.data() + k0;
  const std::size_t stride = k1 - k0;
  double* const geo = pair_geo_.data() + k0 * pair_geo_rows<D>(TL::kHistory);
  std::size_t m = 0, q = 0;
  for (std::size_t k = k0; k < k1; ++k) {
    const std::size_t i = pairs_[k].i, j = pairs_[k].j;
    if (j >= e) {  // a boundary pair: computed into its slot (rare; the same pairs at every step)
      const std::size_t b = cursor++;
      hit[m] = static_cast<std::uint32_t>(b) | kSlotFlag;
      m += bnd_hit_[b];
      continue;
    }
    V d;  // d and d . d kept for pass 2
    double dist2;
    const bool touch = pair_touching(i, j, d, dist2);
    hit[m] = static_cast<std::uint32_t>(k);
    own[q] = static_cast<std::uint32_t>(k);
    for (int c = 0; c < D; ++c) geo[c * stride + q] = d[c];
    geo[D * stride + q] = dist2;
    if constexpr (TL::kHistory) {
      // A pair without contact is reset to +0, by a mask and not a branch on
      // the outcome (as above: it would be mispredicted).
      const std::uint64_t keep = touch ? ~std::uint64_t{0} : 0;
      for (int c = 0; c < D; ++c)
        pair_hist_[k][c] = std::bit_cast<double>(std::bit_cast<std::uint64_t>(pair_hist_[k][c]) & keep);
    }
    m += touch;
    q += touch;
  }
  if constexpr (TL::kHistory)  // the touching pairs' displacements, handed to pass 2 in a row
    for (std::size_t p = 0; p < q; ++p)
      for (int c = 0; c < D; ++c) geo[(D + 1 + c) * stride + p] = pair_hist_[own[p]][c];
  double* const out = pair_out_.data() + k0 * kPairOut<D>;
  pair_batch<D>(kernel_isa_, grain_view(), pairs_.data(), own, q, geo, stride, nl, tl,
                TL::kHistory ? hist_dt_ : 0.0, out);
  for (std::size_t c = 0, p = 0; c < m; ++c) {
    const std::uint32_t u = hit[c];
    if (u & kSlotFlag) {
      const std::size_t b = u & ~kSlotFlag, i = pairs_[bnd_[b]].i;
      const double* o = bnd_out_.data() + b * kPairSlot;
      for (int d = 0; d < D; ++d) s_.force[d * n + i] += o[d];
      for (int d = 0; d < kR; ++d) s_.torque[d * n + i] += o[D + d];
      continue;
    }
    const std::size_t i = pairs_[u].i, j = pairs_[u].j;
    for (int d = 0; d < D; ++d) {
      const double f = out[d * q + p];
      s_.force[d * n + i] += f;
      s_.force[d * n + j] += -f;
    }
    for (int d = 0; d < kR; ++d) {
      s_.torque[d * n + i] += out[(D + d) * q + p];
      s_.torque[d * n + j] += out[(D + kR + d) * q + p];
    }
    max_rel = std::max(max_rel, out[(D + 2 * kR) * q + p]);
    if constexpr (TL::kHistory)
      for (int d = 0; d < D; ++d) pair_hist_[u][d] = geo[(D + 1 + d) * stride + p];
    ++p;
  }
  contacts += q;
}

// The boundary pairs whose j lies in block t, in list order: j's share
// (-F on j, its torque), before any of the block's own pairs.
template <int D>
inline void Simulation<D>::add_incoming(std::size_t t) {
  for (std::size_t c = incoming_begin_[t]; c < incoming_begin_[t + 1]; ++c) {
    const std::size_t b = incoming_[c];
    if (!bnd_hit_[b]) continue;
    const std::size_t j = pairs_[bnd_[b]].j;
    const double* o = bnd_out_.data() + b * kPairSlot;
    for (int d = 0; d < D; ++d) s_.force[d * s_.n + j] += -o[d];
    for (int d = 0; d < kR; ++d) s_.torque[d * s_.n + j] += o[D + kR + d];
  }
}

// Wall w against its candidates c0 .. c1 (ascending grains), after the pairs:
// the shape resolved once, then its own monomorphic loop.
template <int D>
template <class NL, class TL>
[[gnu::always_inline]] inline void Simulation<D>::block_walls(const NL& nl, const TL& tl, std::size_t w, std::size_t c0,
                                                              std::size_t c1, std::size_t& contacts, double& max_rel) {
  std::visit(
      [&](const auto& sh) {
        const auto placed = sh.placed(wall_kin_[w].position_m);
        const V wall_vel = sh.motion_axis() * wall_kin_[w].velocity_m_s;
        for (std::size_t c = c0; c < c1; ++c) {
          const std::size_t i = wall_cand_[c];
          V f;
          A t;
          double rel;
          if (!wall_contact(w, c, i, nl, tl, placed, wall_vel, f, t, rel)) continue;
          add_force(i, f);
          add_torque(i, t);
          ++contacts;
          max_rel = std::max(max_rel, rel);
        }
      },
      walls_[w].shape);
}

// Every contact now, by the reference loop's own force lines, the state
// untouched (a law with history: its displacements evaluated as they stand,
// not advanced): visit(i, j, f, branch) for each overlapping listed pair, f
// the force on i [N] (on j: -f) and branch = x_j - x_i [m]; then visit(i,
// kWallPartner, f, branch) for each grain touching a wall, f the wall's force
// on it and branch from its centre to the contact point, the middle of the
// overlap, (R_i - xi / 2) along the contact normal. The walls at their place
// and velocity at time(). Not in the axial or chain mode (logic_error): their
// kernels have no pair list of D-dimensional contacts.
template <int D>
template <class Visit>
void Simulation<D>::for_each_contact(Visit&& visit) const {
  if (axial_) throw std::logic_error("for_each_contact: not in the axial (1D) mode");
  std::visit(
      [&](const auto& nl, const auto& tl) {
        using TL = std::decay_t<decltype(tl)>;
        for (std::size_t k = 0; k < pairs_.size(); ++k) {
          const std::size_t i = pairs_[k].i, j = pairs_[k].j;
          if (!pair_touching(i, j)) continue;
          V hist{};
          if constexpr (TL::kHistory) hist = pair_hist_[k];
          V fi;
          A ti, tj;
          double rel;
          pair_force_at(k, i, j, nl, tl, 0.0, hist, fi, ti, tj, rel);
          visit(i, j, fi, s_.position(j) - s_.position(i));
        }
        for (std::size_t w = 0; w < walls_.size(); ++w)
          std::visit(
              [&](const auto& sh) {
                const auto kin = walls_[w].drive.at(time_);
                const auto placed = sh.placed(kin.position_m);
                const V wall_vel = sh.motion_axis() * kin.velocity_m_s;
                for (std::size_t c = wall_cand_begin_[w]; c < wall_cand_begin_[w + 1]; ++c) {
                  const std::size_t i = wall_cand_[c];
                  V hist{};
                  if constexpr (TL::kHistory) hist = wall_hist_[c];
                  V f;
                  A t;
                  double rel, xi;
                  if (!wall_contact_at(w, i, nl, tl, placed, wall_vel, 0.0, hist, f, t, rel, xi)) continue;
                  V inward;
                  placed.probe(s_.position(i), inward);
                  visit(i, kWallPartner, f, inward * (-(s_.radius[i] - 0.5 * xi)));
                }
              },
              walls_[w].shape);
      },
      normal_, tangential_);
}

}  // namespace shakedem
