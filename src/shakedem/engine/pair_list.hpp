// The Verlet pair list: when to rebuild it, the rebuild, and the tangential
// springs carried over from the old list to the new one.
// (Part of Simulation<D>: included by engine/simulation.hpp.)
#pragma once

#include "shakedem/engine/simulation.hpp"

namespace shakedem {

// Rebuild when any grain, or any wall, moved more than skin/2 since the last
// build: two grains (or a grain and a wall) then cannot have closed a gap
// of skin unseen.
template <int D>
inline bool Simulation<D>::needs_rebuild() {
  for (std::size_t w = 0; w < walls_.size(); ++w)
    if (std::abs(wall_kin_[w].position_m - wall_level_at_build_[w]) > 0.5 * skin_) return true;
  const double limit2 = 0.25 * skin_ * skin_;
  double worst = 0.0;  // the largest squared displacement: max is exact in any order
  if (moved_known_) {
    // Noted by the integrator's threads as they wrote these positions.
    moved_known_ = false;
    for (std::size_t t = 0; t < moved2_.size(); t += kLineDoubles) worst = std::max(worst, moved2_[t]);
  } else if (parallel_) {
    // Each thread reads its own block, whose lines it wrote in the
    // predictor: one core reading all of them would pull them across.
    const int nt = threads_;
#pragma omp parallel num_threads(nt) reduction(max : worst)
    for (int t = omp_get_thread_num(); t < nt; t += omp_get_num_threads())
      worst = std::max(worst, max_displacement2(part_[t], part_[t + 1]));
  } else {
    worst = max_displacement2(0, s_.n);
  }
  return worst > limit2;
}

// The largest squared displacement since the last build of grains [a, e) [m^2].
// One loop over the grains, vectorized as a max reduction (max is exact in
// any order: the same result as one running max). The components are summed
// in the order x, y, z as before. Axial mode: the vertical component alone
// (the others never move). The previous form, eight running maxima through a
// lambda with a run-time first component, took 6.7 us per step of the 5184
// bench bed inside the threaded loop's region (this one 3.5 us).
template <int D>
inline double Simulation<D>::max_displacement2(std::size_t a, std::size_t e) const {
  const std::size_t n = s_.n;
  const double* __restrict p = s_.pos.data();
  const double* __restrict p0 = pos_at_build_.data();
  double w = 0.0;
  if (axial_) {
    const std::size_t up = (D - 1) * n;
#pragma omp simd reduction(max : w)
    for (std::size_t i = a; i < e; ++i) {
      const double dz = p[up + i] - p0[up + i];
      w = std::max(w, dz * dz);
    }
    return w;
  }
#pragma omp simd reduction(max : w)
  for (std::size_t i = a; i < e; ++i) {
    double d2 = 0.0;
    for (std::size_t d = 0; d < static_cast<std::size_t>(D); ++d) {
      const double dx = p[d * n + i] - p0[d * n + i];
      d2 += dx * dx;
    }
    w = std::max(w, d2);
  }
  return w;
}

template <int D>
inline void Simulation<D>::rebuild_pairs() {
  // A law with history: the old list and its displacements, carried over
  // to the pairs that are in both lists (carry_history).
  if (history_) {
    old_pairs_.swap(pairs_);
    old_pair_hist_.swap(pair_hist_);
    old_wall_cand_.swap(wall_cand_);
    old_wall_hist_.swap(wall_hist_);
    old_wall_cand_begin_ = wall_cand_begin_;  // same size: copies without allocating
  }
  ++rebuilds_;
  pairs_.clear();
  search_->build(s_.pos.data(), s_.radius.data(), s_.n, skin_, pairs_);
  // The pair coefficients (a sqrt and two divisions each) once per build, not per step.
  // Identical grains: one entry, the same function of the same inputs (so the same bits).
  if (pairs_.size() >= kSlotFlag) throw std::length_error("rebuild_pairs: 2^31 listed pairs or more");
  touching_.resize(pairs_.size());
  own_.resize(pairs_.size());
  // The law's rows (not history_: a restored checkpoint rebuilds with it off).
  const bool law_history = std::visit([](const auto& tl) { return std::decay_t<decltype(tl)>::kHistory; }, tangential_);
  pair_geo_.resize(pairs_.size() * pair_geo_rows<D>(law_history));
  pair_out_.resize(pairs_.size() * kPairOut<D>);
  pair_coef_.resize(uniform_pairs_ ? 1 : pairs_.size());
  if (uniform_pairs_) pair_coef_[0] = pair_coefficients(0, 0);
  pair_inv_rmin_.resize(axial_ ? pairs_.size() : 0);  // the axial loop's; the others use inv_radius_
  for (std::size_t k = 0; k < pairs_.size(); ++k) {
    if (!uniform_pairs_) pair_coef_[k] = pair_coefficients(pairs_[k].i, pairs_[k].j);
    if (axial_) pair_inv_rmin_[k] = 1.0 / std::min(s_.radius[pairs_[k].i], s_.radius[pairs_[k].j]);
  }
  // Rows of the list by first grain (both searches list the pairs sorted by
  // (i, j)): grain i's pairs (i, j > i) are pair_row_[i] .. pair_row_[i + 1].
  {
    std::fill(pair_row_.begin(), pair_row_.end(), 0);
    std::uint32_t prev = 0;
    for (const Pair& p : pairs_) {
      if (p.i < prev || p.j <= p.i)
        throw std::logic_error("rebuild_pairs: the pair search must list pairs (i < j) sorted by i");
      prev = p.i;
      ++pair_row_[p.i + 1];
    }
    for (std::size_t i = 0; i < s_.n; ++i) pair_row_[i + 1] += pair_row_[i];
  }
  pos_at_build_ = s_.pos;  // same size: copies without allocating
  // Per wall, the grains within R + skin of it.
  wall_cand_.clear();
  const std::size_t n = s_.n;
  for (std::size_t w = 0; w < walls_.size(); ++w) {
    wall_cand_begin_[w] = wall_cand_.size();
    wall_level_at_build_[w] = wall_kin_[w].position_m;
    std::visit(
        [&](const auto& sh) {
          const auto placed = sh.placed(wall_kin_[w].position_m);
          for (std::size_t i = 0; i < n; ++i)
            if (placed.distance(s_.position(i)) < s_.radius[i] + skin_)
              wall_cand_.push_back(static_cast<std::uint32_t>(i));
        },
        walls_[w].shape);
  }
  wall_cand_begin_[walls_.size()] = wall_cand_.size();
  if (history_) carry_history();
  if (parallel_) build_parts();
}

// The tangential displacements of the new lists from the old ones: a pair
// (i, j), or a grain near wall w, in both lists keeps its value, a new one
// starts at 0. Both lists are sorted ((i, j); grains per wall), so one merge
// each. A pair that left the list was more than the skin apart: not in
// contact, its displacement was 0 already.
template <int D>
inline void Simulation<D>::carry_history() {
  pair_hist_.assign(pairs_.size(), V{});
  const auto before = [](const Pair& a, const Pair& b) { return a.i != b.i ? a.i < b.i : a.j < b.j; };
  for (std::size_t k = 0, o = 0; k < pairs_.size() && o < old_pairs_.size(); ++k) {
    while (o < old_pairs_.size() && before(old_pairs_[o], pairs_[k])) ++o;
    if (o < old_pairs_.size() && old_pairs_[o] == pairs_[k]) pair_hist_[k] = old_pair_hist_[o];
  }
  wall_hist_.assign(wall_cand_.size(), V{});
  for (std::size_t w = 0; w < walls_.size(); ++w) {
    std::size_t o = old_wall_cand_begin_[w];
    const std::size_t o1 = old_wall_cand_begin_[w + 1];
    for (std::size_t c = wall_cand_begin_[w]; c < wall_cand_begin_[w + 1]; ++c) {
      while (o < o1 && old_wall_cand_[o] < wall_cand_[c]) ++o;
      if (o < o1 && old_wall_cand_[o] == wall_cand_[c]) wall_hist_[c] = old_wall_hist_[o];
    }
  }
}

}  // namespace shakedem
