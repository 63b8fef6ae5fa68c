// spatial_order (engine/neighbor/spatial_order.hpp): cells along the longest axis,
// then the middle one, then the coordinate along the shortest; ties by index.
#include "shakedem/engine/neighbor/spatial_order.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <random>
#include <vector>

namespace {

using shakedem::spatial_order;

struct Lattice {
  int nx, ny, nz;
  std::vector<double> pos;                // component-major, shuffled
  std::vector<std::array<int, 3>> index;  // the lattice site of each (shuffled) grain
};

// A jittered lattice of spacing 1, numbered at random. The jitter is in
// [0, 0.3) and site (0, 0, 0) has none, so the lowest coordinate is 0 on
// every axis and each site stays in its own unit cell counted from there.
Lattice shuffled_lattice(int nx, int ny, int nz, unsigned seed) {
  Lattice l{nx, ny, nz, {}, {}};
  for (int ix = 0; ix < nx; ++ix)
    for (int iy = 0; iy < ny; ++iy)
      for (int iz = 0; iz < nz; ++iz) l.index.push_back({ix, iy, iz});
  std::mt19937 rng(seed);
  std::shuffle(l.index.begin(), l.index.end(), rng);
  const std::size_t n = l.index.size();
  l.pos.assign((nz > 0 ? 3 : 2) * n, 0.0);
  const int dim = nz > 0 ? 3 : 2;
  std::uniform_real_distribution<double> jitter(0.0, 0.3);
  for (std::size_t i = 0; i < n; ++i)
    for (int d = 0; d < dim; ++d) {
      const bool origin = l.index[i] == std::array<int, 3>{0, 0, 0};
      l.pos[static_cast<std::size_t>(d) * n + i] = l.index[i][static_cast<std::size_t>(d)] + (origin ? 0.0 : jitter(rng));
    }
  return l;
}

TEST(SpatialOrder, WideLowBoxRunsAlongTheLongSideWithTheVerticalFastest) {
  // x the longest side (7), then y (5), z the shortest (3): grain k of the
  // new numbering is the lattice site (k / 15, (k / 3) % 5, k % 3).
  const Lattice l = shuffled_lattice(7, 5, 3, 1);
  const auto order = spatial_order(3, l.pos, 1.0);
  ASSERT_EQ(order.size(), l.index.size());
  for (std::size_t k = 0; k < order.size(); ++k) {
    const auto& s = l.index[order[k]];
    EXPECT_EQ(s[0], static_cast<int>(k / 15)) << k;
    EXPECT_EQ(s[1], static_cast<int>((k / 3) % 5)) << k;
    EXPECT_EQ(s[2], static_cast<int>(k % 3)) << k;
  }
}

TEST(SpatialOrder, ABlockBorderIsAPlaneAcrossTheBed) {
  // What the order is for: cut the numbering in two halves (two threads'
  // blocks); the lattice neighbours in different halves are then only those
  // across one plane of ny x nz sites, against about half of all of them when
  // numbered at random.
  const int nx = 24, ny = 24, nz = 9;
  const Lattice l = shuffled_lattice(nx, ny, nz, 2);
  const std::size_t n = l.index.size();
  auto crossing = [&](const std::vector<std::size_t>& block_of) {
    std::vector<std::vector<std::vector<std::size_t>>> at(nx, std::vector<std::vector<std::size_t>>(ny, std::vector<std::size_t>(nz)));
    for (std::size_t i = 0; i < n; ++i) at[l.index[i][0]][l.index[i][1]][l.index[i][2]] = i;
    std::size_t cross = 0, all = 0;
    for (int x = 0; x < nx; ++x)
      for (int y = 0; y < ny; ++y)
        for (int z = 0; z < nz; ++z) {
          const std::size_t i = at[x][y][z];
          const int nb[3][3] = {{x + 1, y, z}, {x, y + 1, z}, {x, y, z + 1}};
          for (const auto& q : nb) {
            if (q[0] >= nx || q[1] >= ny || q[2] >= nz) continue;
            ++all;
            cross += block_of[i] != block_of[at[q[0]][q[1]][q[2]]];
          }
        }
    return static_cast<double>(cross) / static_cast<double>(all);
  };
  std::vector<std::size_t> as_numbered(n), ordered(n);
  for (std::size_t i = 0; i < n; ++i) as_numbered[i] = i < n / 2;
  const auto order = spatial_order(3, l.pos, 1.0);
  for (std::size_t k = 0; k < n; ++k) ordered[order[k]] = k < n / 2;
  const double plane = static_cast<double>(ny * nz) / (3.0 * nx * ny * nz - ny * nz - nx * nz - nx * ny);
  EXPECT_DOUBLE_EQ(crossing(ordered), plane);  // 216 of 14472 neighbour pairs: 1.5 %
  EXPECT_GT(crossing(as_numbered), 0.45);
}

TEST(SpatialOrder, TallColumnRunsUpwardsFirst) {
  // 2D, 3 wide and 10 high: the vertical is the longest axis, so the slowest.
  const Lattice l = shuffled_lattice(3, 10, 0, 3);
  const auto order = spatial_order(2, l.pos, 1.0);
  for (std::size_t k = 0; k < order.size(); ++k) {
    const auto& s = l.index[order[k]];
    EXPECT_EQ(s[1], static_cast<int>(k / 3)) << k;
    EXPECT_EQ(s[0], static_cast<int>(k % 3)) << k;
  }
}

TEST(SpatialOrder, IsAPermutationAndBreaksTiesByIndex) {
  // Five grains at one point and two elsewhere: the five keep their order.
  const std::vector<double> pos = {2, 0, 0, 0, 0, 0, 1,   // x
                                   0, 0, 0, 0, 0, 0, 0};  // y
  const auto order = spatial_order(2, pos, 0.5);
  EXPECT_EQ(order, (std::vector<std::size_t>{1, 2, 3, 4, 5, 6, 0}));
  EXPECT_TRUE(spatial_order(3, std::vector<double>{}, 1.0).empty());
}

TEST(SpatialOrder, RefusesWhatItCannotOrder) {
  const std::vector<double> ok = {0, 1, 0, 1};
  EXPECT_THROW(spatial_order(2, ok, 0.0), std::invalid_argument);
  EXPECT_THROW(spatial_order(4, ok, 1.0), std::invalid_argument);
  EXPECT_THROW(spatial_order(3, ok, 1.0), std::invalid_argument);  // 4 values are not 3 components
  EXPECT_THROW(spatial_order(2, std::vector<double>{0, NAN, 0, 1}, 1.0), std::invalid_argument);
}

}  // namespace
