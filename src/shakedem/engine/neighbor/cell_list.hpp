// Linked-cell pair search: O(N) per build for a dense packing, the same pairs
// in the same order as AllPairs.
//
// At every build:
//  1. the bounding box [lo, hi] of the (finite) positions [m] and the largest
//     radius R_max [m];
//  2. a grid of cubic cells of edge h >= 2 R_max + skin [m] (times 1 + 1e-6,
//     plus 1e-12 |x|max, so that round-off in the cell index cannot separate
//     two grains closer than the reach by two cells). Two grains that can be listed,
//     |x_i - x_j| < R_i + R_j + skin <= h, then lie in the same or adjacent
//     cells. The grid has at most kMaxCellsPerGrain * n cells: when the box is
//     huge and sparse (one grain flown far away), h is enlarged until the cap
//     holds, so memory stays O(n) whatever the box volume;
//  3. a counting sort of the grains by cell (cell_start_, one array for every
//     cell; no per-cell container), grains in index order within a cell;
//  4. for each grain i in index order, every j > i in the 3^D cells around its
//     cell is tested with the same arithmetic as AllPairs (d2 of
//     pos[j] - pos[i] summed over d in order, against (R_i + R_j + skin)^2);
//     the few j found are sorted and appended. The output is therefore exactly
//     AllPairs' lexicographic (i, j) list, and a simulation gives bit-identical
//     numbers with either search.
//
// Grains with a non-finite coordinate are left out (AllPairs never lists them
// either: every comparison with NaN or inf is false); the simulation's sanity
// check reports them.
//
// The work buffers are `mutable` members reused across builds: once they have
// grown to the grain count, a rebuild allocates nothing (the time-step loop
// stays allocation-free). build() is therefore not safe to call concurrently
// on one object; every Simulation owns its own search.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string_view>
#include <vector>

#include "shakedem/engine/neighbor/pair_search.hpp"

namespace shakedem {

template <int D>
class CellList final : public PairSearch<D> {
  static_assert(D == 2 || D == 3, "CellList: D = 2 or 3");

 public:
  // Upper bound of the cell count per grain (plus one cell). A packing at
  // solid fraction 0.5 needs ~0.8 (2D) or ~1.3 (3D) cells per grain with
  // h = 2.2 R, so the cap only bites for loose or spread-out configurations.
  static constexpr std::size_t kMaxCellsPerGrain = 4;

  std::string_view name() const override { return "cell_list"; }

  void build(const double* pos, const double* radius, std::size_t n, double skin_m,
             std::vector<Pair>& out) const override {
    prepare(pos, radius, n, skin_m);
    if (n < 2) return;

    // Counting sort by cell: cell_start_[c] .. cell_start_[c + 1] index sorted_.
    std::fill(cell_start_.begin(), cell_start_.end(), std::uint32_t{0});
    for (std::size_t i = 0; i < n; ++i)
      if (cell_of_[i] != kOutside) ++cell_start_[cell_of_[i] + 1];
    for (std::size_t c = 1; c < cell_start_.size(); ++c) cell_start_[c] += cell_start_[c - 1];
    fill_.assign(cell_start_.begin(), cell_start_.end() - 1);
    for (std::size_t i = 0; i < n; ++i) {
      const std::uint32_t c = cell_of_[i];
      if (c == kOutside) continue;
      Slot& slot = sorted_[fill_[c]++];
      for (int d = 0; d < D; ++d) slot.x[d] = pos[d * n + i];
      slot.radius_m = radius[i];
      slot.index = static_cast<std::uint32_t>(i);
    }

    for (std::size_t i = 0; i < n; ++i) {
      if (cell_of_[i] == kOutside) continue;
      std::array<std::int64_t, D> ci{};
      for (int d = 0; d < D; ++d) ci[d] = cell_xyz_[i][d];
      double xi[D];
      for (int d = 0; d < D; ++d) xi[d] = pos[d * n + i];
      const double ri = radius[i];
      std::size_t count = 0;  // partners found so far: found_[0 .. count)
      // Along axis 0 the three neighbour cells are consecutive, so their grains
      // are one contiguous range of sorted_: scan 3^(D-1) ranges.
      const std::int64_t x0 = std::max<std::int64_t>(ci[0] - 1, 0);
      const std::int64_t x1 = std::min<std::int64_t>(ci[0] + 1, nc_[0] - 1);
      const auto scan_row = [&](std::int64_t row_base) {
        const std::uint32_t b = cell_start_[static_cast<std::size_t>(row_base + x0)];
        const std::uint32_t e = cell_start_[static_cast<std::size_t>(row_base + x1 + 1)];
        if (found_.size() < count + (e - b)) found_.resize(count + (e - b) + 32);  // grows in the first builds only
        // Branch-free: with the grains in random index order the test j > i
        // is a coin toss that a branch would mispredict half the time.
        for (std::uint32_t k = b; k < e; ++k) {
          const Slot& s = sorted_[k];
          double d2 = 0.0;
          for (int d = 0; d < D; ++d) {
            const double dx = s.x[d] - xi[d];
            d2 += dx * dx;
          }
          const double reach = ri + s.radius_m + skin_m;
          found_[count] = s.index;
          count += static_cast<std::size_t>((s.index > i) & (d2 < reach * reach));
        }
      };
      const std::int64_t y0 = std::max<std::int64_t>(ci[1] - 1, 0);
      const std::int64_t y1 = std::min<std::int64_t>(ci[1] + 1, nc_[1] - 1);
      if constexpr (D == 2) {
        for (std::int64_t y = y0; y <= y1; ++y) scan_row(y * nc_[0]);
      } else {
        const std::int64_t z0 = std::max<std::int64_t>(ci[2] - 1, 0);
        const std::int64_t z1 = std::min<std::int64_t>(ci[2] + 1, nc_[2] - 1);
        for (std::int64_t z = z0; z <= z1; ++z)
          for (std::int64_t y = y0; y <= y1; ++y) scan_row((z * nc_[1] + y) * nc_[0]);
      }
      // A handful of candidates: insertion sort.
      for (std::size_t a = 1; a < count; ++a) {
        const std::uint32_t v = found_[a];
        std::size_t b = a;
        for (; b > 0 && found_[b - 1] > v; --b) found_[b] = found_[b - 1];
        found_[b] = v;
      }
      for (std::size_t a = 0; a < count; ++a) out.push_back({static_cast<std::uint32_t>(i), found_[a]});
    }
  }

  // --- observation (tests, benchmarks): the grid of the last build ---------
  std::size_t cell_count() const {
    std::size_t c = 1;
    for (int d = 0; d < D; ++d) c *= static_cast<std::size_t>(nc_[d]);
    return c;
  }
  std::int64_t cells_along(int d) const { return nc_[d]; }
  double cell_edge_m() const { return edge_m_; }

 private:
  static constexpr std::uint32_t kOutside = std::numeric_limits<std::uint32_t>::max();

  // A grain in the cell-ordered copy: everything the scan reads in one or two
  // cache lines (the grains come in random index order, so separate arrays
  // would cost a cache miss each).
  struct Slot {
    double x[D];        // position [m]
    double radius_m;    // [m]
    std::uint32_t index;
  };

  // Bounding box, cell edge and grid size, and the cell of every grain
  // (cell_of_[i], kOutside for a non-finite grain). Sizes the buffers.
  void prepare(const double* pos, const double* radius, std::size_t n, double skin_m) const {
    cell_of_.resize(n);
    cell_xyz_.resize(n);
    sorted_.resize(n);
    const std::size_t cap = kMaxCellsPerGrain * n + 1;
    if (cell_start_.capacity() < cap + 1) {
      cell_start_.reserve(cap + 1);
      fill_.reserve(cap);
    }

    std::array<double, D> lo, hi;
    lo.fill(std::numeric_limits<double>::infinity());
    hi.fill(-std::numeric_limits<double>::infinity());
    double r_max = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      bool finite = true;
      for (int d = 0; d < D; ++d) finite = finite && std::isfinite(pos[d * n + i]);
      cell_of_[i] = finite ? 0 : kOutside;
      if (!finite) continue;
      for (int d = 0; d < D; ++d) {
        lo[d] = std::min(lo[d], pos[d * n + i]);
        hi[d] = std::max(hi[d], pos[d * n + i]);
      }
      r_max = std::max(r_max, radius[i]);
    }

    // Extent of the box along each axis [m]; 0 without any finite grain. An
    // extent that overflows (coordinates near +-1e308) gets a single cell.
    std::array<double, D> extent{};
    std::array<bool, D> single{};
    for (int d = 0; d < D; ++d) {
      extent[d] = hi[d] >= lo[d] ? hi[d] - lo[d] : 0.0;
      single[d] = !std::isfinite(extent[d]);
      if (single[d]) extent[d] = 0.0;
    }
    // The margin covers the round-off of the cell index: relative (the
    // product by 1/h, indices up to ~4n) and absolute (x - lo, of the order of
    // eps |x|, for a box far from the origin).
    double max_abs = 0.0;
    for (int d = 0; d < D; ++d)
      if (!single[d] && hi[d] >= lo[d]) max_abs = std::max({max_abs, std::abs(lo[d]), std::abs(hi[d])});
    double h = (2.0 * r_max + skin_m) * (1.0 + 1e-6) + 1e-12 * max_abs;
    if (!(h > 0.0) || !std::isfinite(h)) h = 1.0;
    // Cells along d: floor(extent / h) + 1 (the top grain lands in the last).
    // When their product exceeds the cap, h grows by the D-th root of the
    // excess (at least 0.1 %) until it fits: a few passes.
    const double max_cells = static_cast<double>(cap);
    for (;;) {
      double total = 1.0;
      for (int d = 0; d < D; ++d) {
        const double k = std::floor(extent[d] / h) + 1.0;
        total *= std::min(k, 2.0 * max_cells);  // no overflow in the product
      }
      if (total <= max_cells) break;
      h *= std::max(1.001, std::pow(total / max_cells, 1.0 / D));
    }
    for (int d = 0; d < D; ++d) nc_[d] = static_cast<std::int64_t>(std::floor(extent[d] / h)) + 1;
    edge_m_ = h;
    cell_start_.resize(cell_count() + 1);

    const double inv_h = 1.0 / h;
    for (std::size_t i = 0; i < n; ++i) {
      if (cell_of_[i] == kOutside) continue;
      std::int64_t c = 0;
      for (int d = D - 1; d >= 0; --d) {
        std::int64_t k = 0;
        if (!single[d]) {
          k = static_cast<std::int64_t>((pos[d * n + i] - lo[d]) * inv_h);
          k = std::clamp<std::int64_t>(k, 0, nc_[d] - 1);
        }
        c = c * nc_[d] + k;
        cell_xyz_[i][d] = static_cast<std::uint32_t>(k);
      }
      cell_of_[i] = static_cast<std::uint32_t>(c);
    }
  }

  mutable std::array<std::int64_t, D> nc_{};   // cells along each axis
  mutable double edge_m_ = 0.0;                // cell edge h [m]
  mutable std::vector<std::uint32_t> cell_of_;        // [n]: linear cell index of grain i (x fastest)
  mutable std::vector<std::array<std::uint32_t, D>> cell_xyz_;  // [n]: its cell along each axis
  mutable std::vector<std::uint32_t> cell_start_;     // [cells + 1]: first slot of each cell in sorted_
  mutable std::vector<std::uint32_t> fill_;           // [cells]: next free slot while sorting
  mutable std::vector<Slot> sorted_;                  // [n]: the grains ordered by cell
  mutable std::vector<std::uint32_t> found_;          // partners j > i of the current grain (scratch)
};

}  // namespace shakedem
