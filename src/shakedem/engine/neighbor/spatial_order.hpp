// A numbering of the grains that follows space.
//
// Why: the threaded contact loop gives each thread a block of consecutive
// grain indices (engine/simulation.hpp, threaded_contact_loop). A pair whose
// two grains lie in different blocks goes through a slot, and a thread then
// reads lines another core wrote. With grains numbered at random (as a random
// fill places them) about half of all pairs cross a block border; numbered in
// this order, a border is a plane across the bed and only the pairs that
// straddle it cross. Neighbours in space are also near each other in memory.
// The numbering never changes the physics, only the order of the sums, and
// the thread count never changes the bits for a given numbering.
//
// The order: cells of side `cell_m` along the axis of largest extent (the
// slowest), then cells along the middle axis (3D), then the coordinate along
// the axis of smallest extent (the fastest); ties by the old index. For a
// bed wider than it is high, the vertical is the fastest axis, so a block
// border is a vertical plane of area (width x height), not a horizontal one
// of area width^2, and the grains of one column are consecutive.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <numeric>
#include <span>
#include <stdexcept>
#include <vector>

namespace shakedem {

// order[k] = the old index of the grain numbered k. `pos` is component-major,
// pos[d * n + i] [m], dim 1..3 components; cell_m > 0 [m] (e.g. the largest
// grain diameter).
inline std::vector<std::size_t> spatial_order(int dim, std::span<const double> pos, double cell_m) {
  if (dim < 1 || dim > 3 || pos.size() % static_cast<std::size_t>(dim) != 0 || !(cell_m > 0.0))
    throw std::invalid_argument("spatial_order: dim must be 1..3, pos a multiple of dim, cell_m > 0");
  const std::size_t n = pos.size() / static_cast<std::size_t>(dim);
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t{0});
  if (n < 2) return order;
  std::array<double, 3> lo{}, extent{};
  for (int d = 0; d < dim; ++d) {
    const auto c = pos.subspan(static_cast<std::size_t>(d) * n, n);
    if (!std::all_of(c.begin(), c.end(), [](double x) { return std::isfinite(x); }))
      throw std::invalid_argument("spatial_order: a position is not finite");
    const auto [mn, mx] = std::minmax_element(c.begin(), c.end());
    lo[static_cast<std::size_t>(d)] = *mn;
    extent[static_cast<std::size_t>(d)] = *mx - *mn;
  }
  // Axes by decreasing extent; equal extents keep the lower axis first.
  std::array<int, 3> axis{0, 1, 2};
  std::stable_sort(axis.begin(), axis.begin() + dim, [&](int a, int b) {
    return extent[static_cast<std::size_t>(a)] > extent[static_cast<std::size_t>(b)];
  });
  const auto coord = [&](int d, std::size_t i) { return pos[static_cast<std::size_t>(d) * n + i]; };
  const auto cell = [&](int d, std::size_t i) {
    return static_cast<std::int64_t>(std::floor((coord(d, i) - lo[static_cast<std::size_t>(d)]) / cell_m));
  };
  struct Key {
    std::int64_t c0, c1;
    double fast;
    std::size_t i;
  };
  std::vector<Key> keys(n);
  const int fast = axis[static_cast<std::size_t>(dim - 1)];
  for (std::size_t i = 0; i < n; ++i) {
    keys[i].c0 = dim >= 2 ? cell(axis[0], i) : 0;
    keys[i].c1 = dim == 3 ? cell(axis[1], i) : 0;
    keys[i].fast = coord(fast, i);
    keys[i].i = i;
  }
  std::sort(keys.begin(), keys.end(), [](const Key& a, const Key& b) {
    if (a.c0 != b.c0) return a.c0 < b.c0;
    if (a.c1 != b.c1) return a.c1 < b.c1;
    if (a.fast != b.fast) return a.fast < b.fast;
    return a.i < b.i;
  });
  for (std::size_t k = 0; k < n; ++k) order[k] = keys[k].i;
  return order;
}

}  // namespace shakedem
