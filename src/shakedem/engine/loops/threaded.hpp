// The threaded block loop: one block of consecutive grains per thread, the
// pairs that join two blocks computed first into slots, the blocks cut by
// measured speed. Same bits as the reference loop (tests/unit_threads_test.cpp).
// (Part of Simulation<D>: included by engine/simulation.hpp.)
#pragma once

#include <omp.h>

#include "shakedem/engine/simulation.hpp"

namespace shakedem {

// The threaded loop (2+ threads, from SimulationOptions::parallel_min_grains
// grains on). The grains are split into one block of consecutive indices
// per thread (part_, balanced by estimated work at every rebuild); a block
// owns its grains' forces and torques and no other thread writes them.
// 1. the boundary pairs (i and j in different blocks, a small fraction when
//    the numbering follows space) are computed into their slots, in
//    parallel over the pairs;
// 2. every block, in parallel: gravity, the boundary slots of its grains as
//    j (in list order: they come from earlier blocks, before all of the
//    block's own pairs), then its rows as in the serial loop (taking the
//    slots of its boundary pairs as i), then its grains' wall contacts in
//    wall order, then after_block (the integrator's update of the block:
//    no other block reads its grains after step 1).
// Every grain's force is thus the serial loop's sum in the serial loop's
// order: the same bits for any thread count (tests/unit_threads_test.cpp).
// The contact count and the largest overlap are reduced by + on integers
// and max, both exact. One barrier a step inside the region.
template <int D>
template <class NL, class TL, class AfterBlock>
inline void Simulation<D>::threaded_contact_loop(const NL& nl, const TL& tl, AfterBlock& after_block) {
  const std::size_t nb = bnd_.size(), nw = walls_.size();
  const int nt = threads_;
  std::size_t contacts = 0;
  double max_rel = 0.0, finite = 0.0;
#pragma omp parallel num_threads(nt) reduction(+ : contacts, finite) reduction(max : max_rel)
  {
#pragma omp for schedule(static)
    for (std::size_t b = 0; b < nb; ++b) {
      V fi;
      A ti, tj;
      double rel;
      const std::size_t k = bnd_[b];
      const bool hit = pair_contact(k, pairs_[k].i, pairs_[k].j, nl, tl, fi, ti, tj, rel);
      bnd_hit_[b] = hit;
      if (!hit) continue;
      double* o = bnd_out_.data() + b * kPairSlot;
      for (int d = 0; d < D; ++d) o[d] = fi[d];
      for (int d = 0; d < kR; ++d) o[D + d] = ti[d], o[D + kR + d] = tj[d];
      ++contacts;
      max_rel = std::max(max_rel, rel);
    }
    // (the barrier of the omp for: every slot is written)
    for (int t = omp_get_thread_num(); t < nt; t += omp_get_num_threads()) {
      const double t0 = omp_get_wtime();
      const std::size_t a = part_[t], e = part_[t + 1];
      block_forces(nl, tl, static_cast<std::size_t>(t), a, e, part_bnd_[t], contacts, max_rel);
      for (std::size_t w = 0; w < nw; ++w) {
        const std::size_t* wp = wall_part_.data() + w * (static_cast<std::size_t>(nt) + 1);
        block_walls(nl, tl, w, wp[t], wp[t + 1], contacts, max_rel);
      }
      finite += finite_sum(0, a, e);
      after_block(static_cast<std::size_t>(t), a, e);
      block_time_s_[static_cast<std::size_t>(t) * kLineDoubles] += omp_get_wtime() - t0;
    }
  }
  contacts_ = contacts;
  max_rel_overlap_ = max_rel;
  threaded_finite_check_ = finite;
}

// One step of the governor (SimulationOptions::adaptive_threads): at the
// end of its window it may switch the threads off (the serial loop) or on
// again (the blocks cut anew for the current list). Either way needs_rebuild
// measures the displacements itself (the same max: the same rebuilds).
template <int D>
inline void Simulation<D>::govern() {
  if (!governor_.tick([this] { return opt_.thread_clock ? opt_.thread_clock() : omp_get_wtime(); })) return;
  parallel_ = governor_.threaded();
  moved_known_ = false;
  if (parallel_) {
    steps_since_balance_ = 0;
    for (std::size_t t = 0; t < static_cast<std::size_t>(threads_); ++t) block_time_s_[t * kLineDoubles] = 0.0;
    build_parts();
  }
}

// The blocks cut again by measured speed (SimulationOptions::rebalance_every):
// block t did share_[t] of the estimated work in block_time_s_[t] seconds,
// so its thread's speed is share / time; the new shares are the speeds
// normalized, half-way from the old ones (timings are noisy), each at least
// 1 / (4 threads). The blocks are cut again only when a share moved by more
// than 1 % of the work. Only the speed depends on it: every grain's force
// is the serial sum whatever the cut.
template <int D>
inline void Simulation<D>::rebalance() {
  steps_since_balance_ = 0;
  const std::size_t nt = static_cast<std::size_t>(threads_);
  double total = 0.0;
  bool timed = true;
  for (std::size_t t = 0; t < nt; ++t) {
    const double time = block_time_s_[t * kLineDoubles];
    timed = timed && time > 0.0;
    speed_[t] = time > 0.0 ? share_[t] / time : 0.0;
    total += speed_[t];
  }
  for (std::size_t t = 0; t < nt; ++t) block_time_s_[t * kLineDoubles] = 0.0;
  if (!timed || !(total > 0.0)) return;
  const double floor_share = 0.25 / static_cast<double>(nt);
  double sum = 0.0, moved = 0.0;
  for (std::size_t t = 0; t < nt; ++t) {
    speed_[t] = std::max(floor_share, 0.5 * (share_[t] + speed_[t] / total));
    sum += speed_[t];
  }
  for (std::size_t t = 0; t < nt; ++t) {
    speed_[t] /= sum;
    moved = std::max(moved, std::abs(speed_[t] - share_[t]));
  }
  if (moved <= 0.01) return;
  set_block_shares(speed_);
}

// The blocks of the threaded loop, at every rebuild: part_[t] .. part_[t+1]
// are thread t's grains, cut where the running estimate of the work
// (row_cost_, a prefix sum over the grains) passes t / threads of the total; then the boundary pairs, their slots,
// each block's first boundary pair as i (part_bnd_) and its boundary pairs
// as j (incoming_), and each wall's candidates per block (wall_part_).
template <int D>
inline void Simulation<D>::build_parts() {
  const std::size_t n = s_.n, nt = static_cast<std::size_t>(threads_);
  // The cost of a grain's row, in units of one contact: a pair in contact
  // now 1, a listed pair without contact 0.2 (its distance test only), the
  // grain itself 0.5 (gravity, the row). Only the speed depends on it.
  row_cost_[0] = 0.0;
  for (std::size_t g = 0; g < n; ++g) {
    double c = 0.5;
    for (std::size_t k = pair_row_[g]; k < pair_row_[g + 1]; ++k) c += pair_touches(k) ? 1.0 : 0.2;
    row_cost_[g + 1] = row_cost_[g] + c;
  }
  part_[0] = 0;
  double cut = 0.0;  // the shares of the blocks before block t
  for (std::size_t t = 1; t < nt; ++t) {
    cut += share_[t - 1];
    const double target = row_cost_[n] * cut;
    part_[t] =
        static_cast<std::size_t>(std::lower_bound(row_cost_.begin(), row_cost_.end(), target) - row_cost_.begin());
    part_[t] = std::max(part_[t - 1], std::min(part_[t], n));
  }
  part_[nt] = n;
  bnd_.clear();
  for (std::size_t t = 0; t < nt; ++t) {
    part_bnd_[t] = bnd_.size();
    for (std::size_t k = pair_row_[part_[t]]; k < pair_row_[part_[t + 1]]; ++k)
      if (pairs_[k].j >= part_[t + 1]) bnd_.push_back(static_cast<std::uint32_t>(k));
  }
  part_bnd_[nt] = bnd_.size();
  bnd_out_.resize(bnd_.size() * kPairSlot);
  bnd_hit_.resize(bnd_.size());
  // Incoming: grouped by j's block, in list order within each group.
  std::fill(incoming_begin_.begin(), incoming_begin_.end(), 0);
  for (const std::uint32_t k : bnd_) ++incoming_begin_[block_of(pairs_[k].j) + 1];
  for (std::size_t t = 0; t < nt; ++t) incoming_begin_[t + 1] += incoming_begin_[t];
  incoming_fill_.assign(incoming_begin_.begin(), incoming_begin_.end() - 1);
  incoming_.resize(bnd_.size());
  for (std::size_t b = 0; b < bnd_.size(); ++b)
    incoming_[incoming_fill_[block_of(pairs_[bnd_[b]].j)]++] = static_cast<std::uint32_t>(b);
  // Each wall's candidates (ascending grains) cut at the block borders.
  for (std::size_t w = 0; w < walls_.size(); ++w) {
    const auto first = wall_cand_.begin() + static_cast<std::ptrdiff_t>(wall_cand_begin_[w]);
    const auto last = wall_cand_.begin() + static_cast<std::ptrdiff_t>(wall_cand_begin_[w + 1]);
    std::size_t* wp = wall_part_.data() + w * (nt + 1);
    for (std::size_t t = 0; t <= nt; ++t)
      wp[t] = static_cast<std::size_t>(
          std::lower_bound(first, last, static_cast<std::uint32_t>(std::min(part_[t], n))) - wall_cand_.begin());
    wp[nt] = wall_cand_begin_[w + 1];
  }
}

// The block of grain g: the last t with part_[t] <= g (an empty block
// shares its start with the next one, which is the one returned).
template <int D>
inline std::size_t Simulation<D>::block_of(std::size_t g) const {
  return static_cast<std::size_t>(std::upper_bound(part_.begin(), part_.end(), g) - part_.begin()) - 1;
}

template <int D>
inline bool Simulation<D>::pair_touches(std::size_t k) const {
  const std::size_t i = pairs_[k].i, j = pairs_[k].j;
  const V d = s_.position(j) - s_.position(i);
  const double reach = s_.radius[i] + s_.radius[j];
  return dot(d, d) < reach * reach;
}

template <int D>
inline void Simulation<D>::set_block_shares(const std::vector<double>& shares) {
  if (!can_thread_) return;
  if (shares.size() != static_cast<std::size_t>(threads_))
    throw std::invalid_argument("set_block_shares: one share per thread");
  double sum = 0.0;
  for (const double x : shares) {
    if (!(x > 0.0) || !std::isfinite(x)) throw std::invalid_argument("set_block_shares: shares must be > 0");
    sum += x;
  }
  for (std::size_t t = 0; t < shares.size(); ++t) share_[t] = shares[t] / sum;
  if (parallel_) build_parts();  // else when the governor turns the threads on again
}

}  // namespace shakedem
