// CellList against the reference AllPairs: the same pair vectors, in the same
// (lexicographic) order, for random polydisperse packings, grains exactly on
// cell borders and at exactly the reach, lattices, 0, 1 and 2 grains, a
// sparse huge box (the grid stays O(n)), a layer resting on a wall (a flat
// box) and non-finite positions; a repeated build reuses its buffers. Then
// whole simulations: a 2D box of 300 discs run 20000 steps with each search
// gives bit-identical positions (and the same in 3D), and the keyword option
// (auto, all_pairs, cell_list, and a wrong one).
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <limits>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "shakedem/base/error.hpp"
#include "shakedem/engine/simulation.hpp"
#include "shakedem/engine/neighbor/cell_list.hpp"
#include "shakedem/engine/neighbor/pair_search.hpp"
#include "shakedem/engine/neighbor/pair_search_choice.hpp"

namespace {

using shakedem::AllPairs;
using shakedem::CellList;
using shakedem::Pair;

// n grains, component-major positions [m] (pos[d * n + i]), radii [m].
struct Config {
  std::size_t n = 0;
  std::vector<double> pos, radius;
  double skin_m = 0.0;
};

template <int D>
Config empty_config(std::size_t n, double skin_m) {
  Config c;
  c.n = n;
  c.pos.assign(static_cast<std::size_t>(D) * n, 0.0);
  c.radius.assign(n, 0.0);
  c.skin_m = skin_m;
  return c;
}

template <int D>
std::vector<Pair> all_pairs(const Config& c) {
  std::vector<Pair> out;
  AllPairs<D>{}.build(c.pos.data(), c.radius.data(), c.n, c.skin_m, out);
  return out;
}

template <int D>
std::vector<Pair> cell_pairs(const CellList<D>& cl, const Config& c) {
  std::vector<Pair> out;
  cl.build(c.pos.data(), c.radius.data(), c.n, c.skin_m, out);
  return out;
}

// Same vector, and the first difference if not (a plain EXPECT_EQ would print
// thousands of pairs).
void expect_same(const std::vector<Pair>& ref, const std::vector<Pair>& got, const std::string& what) {
  EXPECT_EQ(ref.size(), got.size()) << what;
  for (std::size_t k = 0; k < std::min(ref.size(), got.size()); ++k) {
    if (!(ref[k] == got[k])) {
      ADD_FAILURE() << what << ": pair " << k << " is (" << got[k].i << ", " << got[k].j << "), all_pairs has ("
                    << ref[k].i << ", " << ref[k].j << ")";
      return;
    }
  }
}

template <int D>
void expect_cell_list_equals_all_pairs(const Config& c, const std::string& what) {
  const CellList<D> cl;
  expect_same(all_pairs<D>(c), cell_pairs<D>(cl, c), what);
  EXPECT_LE(cl.cell_count(), CellList<D>::kMaxCellsPerGrain * c.n + 1) << what;
}

// Random grains with radii uniform in [r_min, r_max] [m], uniform in a cube
// whose side gives the solid fraction `fraction` (overlaps allowed: the
// search does not care).
template <int D>
Config random_config(std::size_t n, double r_min, double r_max, double fraction, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> ur(r_min, r_max);
  Config c = empty_config<D>(n, 0.2 * r_max);
  double volume = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    c.radius[i] = ur(rng);
    volume += D == 2 ? std::numbers::pi * c.radius[i] * c.radius[i]
                     : 4.0 / 3.0 * std::numbers::pi * std::pow(c.radius[i], 3);
  }
  const double side = std::pow(volume / fraction, 1.0 / D);
  std::uniform_real_distribution<double> ux(-0.3 * side, 0.7 * side);  // a box not at the origin
  for (double& x : c.pos) x = ux(rng);
  return c;
}

template <int D>
void random_packings() {
  for (std::uint64_t seed : {1u, 2u, 3u, 42u, 2024u}) {
    for (double fraction : {0.02, 0.2, 0.5, 0.9}) {
      for (std::size_t n : {2u, 17u, 300u, 1500u}) {
        const Config c = random_config<D>(n, 0.5e-3, 2e-3, fraction, seed);
        expect_cell_list_equals_all_pairs<D>(
            c, "D = " + std::to_string(D) + ", seed " + std::to_string(seed) + ", fraction " +
                   std::to_string(fraction) + ", n = " + std::to_string(n));
      }
    }
  }
}
TEST(CellList, RandomPolydisperse2D) { random_packings<2>(); }
TEST(CellList, RandomPolydisperse3D) { random_packings<3>(); }

// A simple cubic lattice of k^D grains of radius r with spacing a [m], corner at x0.
template <int D>
Config lattice(int k, double r, double a, double x0, double skin_m) {
  std::size_t n = 1;
  for (int d = 0; d < D; ++d) n *= static_cast<std::size_t>(k);
  Config c = empty_config<D>(n, skin_m);
  for (std::size_t i = 0; i < n; ++i) {
    std::size_t rest = i;
    for (int d = 0; d < D; ++d) {
      c.pos[static_cast<std::size_t>(d) * n + i] = x0 + a * static_cast<double>(rest % static_cast<std::size_t>(k));
      rest /= static_cast<std::size_t>(k);
    }
    c.radius[i] = r;
  }
  return c;
}

template <int D>
void lattices() {
  const double r = 1e-3, skin = 0.2e-3;
  const int k = D == 2 ? 30 : 10;
  // Touching, inside the skin, exactly at the reach 2r + skin (the strict <
  // excludes it: both searches must agree on every such pair), just beyond.
  for (double a : {2 * r, 2 * r + 0.5 * skin, 2 * r + skin, 2 * r + 1.5 * skin, 3 * r})
    expect_cell_list_equals_all_pairs<D>(lattice<D>(k, r, a, 0.0, skin), "lattice spacing " + std::to_string(a));
  // Far from the origin: the cell index is computed from x - lo.
  expect_cell_list_equals_all_pairs<D>(lattice<D>(k, r, 2 * r + skin, 1234.5, skin), "lattice far away");
  // Jittered by up to 0.3 r.
  Config c = lattice<D>(k, r, 2.1 * r, 0.0, skin);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> jitter(-0.3 * r, 0.3 * r);
  for (double& x : c.pos) x += jitter(rng);
  expect_cell_list_equals_all_pairs<D>(c, "jittered lattice");
}
TEST(CellList, Lattice2D) { lattices<2>(); }
TEST(CellList, Lattice3D) { lattices<3>(); }

// Grains exactly on cell borders. The edge h the grid takes depends on the
// largest radius, the skin and the box, so a lattice built at spacing h
// (corner at 0: every grain at integer multiples of h, on a cell border)
// keeps that edge. Variants: every other grain pulled back by 0.05 r (pairs
// across a border at just under h, some with a smaller radius), and spacing
// h / 2 (pairs across every border).
template <int D>
void cell_borders() {
  const double r = 1e-3, skin = 0.2e-3;
  const int k = D == 2 ? 20 : 8;
  // The edge has a margin proportional to the box size: iterate to the
  // fixed point (two or three rounds).
  const CellList<D> probe;
  double h = 2 * r + skin;
  for (int round = 0; round < 10; ++round) {
    cell_pairs<D>(probe, lattice<D>(k, r, h, 0.0, skin));
    if (probe.cell_edge_m() == h) break;
    h = probe.cell_edge_m();
  }
  EXPECT_GE(h, 2 * r + skin);

  const Config multiples = lattice<D>(k, r, h, 0.0, skin);
  const CellList<D> cl;
  expect_same(all_pairs<D>(multiples), cell_pairs<D>(cl, multiples), "grains at multiples of the edge");
  EXPECT_EQ(cl.cell_edge_m(), h);
  EXPECT_GE(cl.cells_along(0), k - 1);  // about one grain per cell, on a border
  EXPECT_LE(cl.cells_along(0), k);

  Config pulled = multiples;
  for (std::size_t i = 0; i < pulled.n; i += 2) pulled.pos[i] -= 0.05 * r;
  for (std::size_t i = 0; i < pulled.n; i += 3) pulled.radius[i] = 0.8 * r;
  expect_cell_list_equals_all_pairs<D>(pulled, "grains just inside cell borders");
  expect_cell_list_equals_all_pairs<D>(lattice<D>(k, r, 0.5 * h, 0.0, skin), "grains at multiples of h / 2");
}
TEST(CellList, GrainsOnCellBorders2D) { cell_borders<2>(); }
TEST(CellList, GrainsOnCellBorders3D) { cell_borders<3>(); }

template <int D>
void tiny() {
  const CellList<D> cl;
  Config none = empty_config<D>(0, 1e-4);
  EXPECT_TRUE(cell_pairs<D>(cl, none).empty());
  EXPECT_EQ(cl.cell_count(), 1u);
  Config one = empty_config<D>(1, 1e-4);
  one.radius[0] = 1e-3;
  one.pos[0] = 0.5;
  EXPECT_TRUE(cell_pairs<D>(cl, one).empty());
  EXPECT_LE(cl.cell_count(), CellList<D>::kMaxCellsPerGrain + 1);
  // Two touching grains.
  Config two = empty_config<D>(2, 1e-4);
  two.radius = {1e-3, 1e-3};
  two.pos[1] = 1.9e-3;
  EXPECT_EQ(cell_pairs<D>(cl, two), (std::vector<Pair>{{0, 1}}));
}
TEST(CellList, ZeroOneTwoGrains2D) { tiny<2>(); }
TEST(CellList, ZeroOneTwoGrains3D) { tiny<3>(); }

// Two grains 1 mm in radius a kilometre apart (and one at 1e300 m): a grid of
// 1 mm cells would have 1e12 (or 1e18) cells; the cap keeps a handful.
template <int D>
void sparse_box() {
  for (double far : {1e3, 1e12, 1e300, -1e300}) {
    Config c = empty_config<D>(2, 1e-4);
    c.radius = {1e-3, 1e-3};
    for (int d = 0; d < D; ++d) c.pos[static_cast<std::size_t>(d) * 2 + 1] = far;
    const CellList<D> cl;
    EXPECT_TRUE(cell_pairs<D>(cl, c).empty()) << far;
    EXPECT_LE(cl.cell_count(), 2 * CellList<D>::kMaxCellsPerGrain + 1) << far;
  }
  // A dense cluster of 2000 grains and one escaped 10 km away (in every
  // coordinate): the pairs of the cluster all found, the grid O(n).
  Config c = random_config<D>(2000, 0.5e-3, 1e-3, 0.5, 11);
  for (int d = 0; d < D; ++d) c.pos[static_cast<std::size_t>(d) * c.n + 1000] = 1e4;
  expect_cell_list_equals_all_pairs<D>(c, "cluster and one far grain");
  // Opposite corners at +-1e308: the extent overflows to inf.
  Config huge = empty_config<D>(3, 1e-4);
  huge.radius = {1e-3, 1e-3, 1e-3};
  for (int d = 0; d < D; ++d) {
    huge.pos[static_cast<std::size_t>(d) * 3 + 0] = -1e308;
    huge.pos[static_cast<std::size_t>(d) * 3 + 1] = 1e308;
    huge.pos[static_cast<std::size_t>(d) * 3 + 2] = 1e308;
  }
  expect_cell_list_equals_all_pairs<D>(huge, "extent beyond the double range");
}
TEST(CellList, SparseHugeBoxKeepsTheGridSmall2D) { sparse_box<2>(); }
TEST(CellList, SparseHugeBoxKeepsTheGridSmall3D) { sparse_box<3>(); }

// A layer of grains resting on a floor at y = 0 (all at y = R: a box of zero
// height) and a second, jittered layer on it, next to a side wall at x = 0.
// The search sees only grains; this is the geometry wall contacts give.
template <int D>
void near_wall() {
  const double r = 1e-3, skin = 0.2e-3;
  const std::size_t per_layer = D == 2 ? 200 : 400;
  Config flat = empty_config<D>(per_layer, skin);
  for (std::size_t i = 0; i < per_layer; ++i) {
    flat.radius[i] = r;
    if constexpr (D == 2) {
      flat.pos[i] = r + 2.0 * r * static_cast<double>(i);
    } else {
      flat.pos[i] = r + 2.0 * r * static_cast<double>(i % 20);
      flat.pos[per_layer + i] = r + 2.0 * r * static_cast<double>(i / 20);
    }
    flat.pos[static_cast<std::size_t>(D - 1) * per_layer + i] = r;  // on the floor
  }
  expect_cell_list_equals_all_pairs<D>(flat, "one layer on the floor");
  Config two = random_config<D>(2 * per_layer, 0.7 * r, r, 0.5, 5);
  for (std::size_t i = 0; i < two.n; ++i) {
    double& up = two.pos[static_cast<std::size_t>(D - 1) * two.n + i];
    up = two.radius[i] + (i % 2 == 0 ? 0.0 : 1.5 * r);  // two layers, the lower one touching y = 0
    two.pos[i] = std::abs(two.pos[i]);                  // x >= 0: right of the side wall
  }
  expect_cell_list_equals_all_pairs<D>(two, "two layers on the floor");
}
TEST(CellList, GrainsOnAWall2D) { near_wall<2>(); }
TEST(CellList, GrainsOnAWall3D) { near_wall<3>(); }

// A grain with a NaN or infinite coordinate is in no pair of AllPairs; the
// cell list leaves it out too, and the others are found as usual.
template <int D>
void non_finite() {
  Config c = random_config<D>(200, 0.5e-3, 1e-3, 0.5, 3);
  c.pos[10] = std::numeric_limits<double>::quiet_NaN();
  c.pos[static_cast<std::size_t>(D - 1) * c.n + 20] = std::numeric_limits<double>::infinity();
  c.pos[30] = -std::numeric_limits<double>::infinity();
  expect_cell_list_equals_all_pairs<D>(c, "non-finite grains");
}
TEST(CellList, NonFinitePositions2D) { non_finite<2>(); }
TEST(CellList, NonFinitePositions3D) { non_finite<3>(); }

// One object, many builds of different configurations (as the simulation
// does): every build right, whatever the previous one left in the buffers.
TEST(CellList, RepeatedBuildsOnOneObject) {
  const CellList<2> cl;
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    const std::size_t n = seed % 3 == 0 ? 50 : 400;
    const Config c = random_config<2>(n, 0.5e-3, 1e-3, seed % 2 == 0 ? 0.5 : 0.05, seed);
    expect_same(all_pairs<2>(c), cell_pairs<2>(cl, c), "seed " + std::to_string(seed));
  }
}

// The grid: cell edge >= 2 R_max + skin, cells O(n) for a dense packing too.
TEST(CellList, CellEdgeRule) {
  const Config c = random_config<3>(5000, 0.5e-3, 1e-3, 0.5, 9);
  const CellList<3> cl;
  cell_pairs<3>(cl, c);
  double r_max = 0.0;
  for (double r : c.radius) r_max = std::max(r_max, r);
  EXPECT_GE(cl.cell_edge_m(), 2.0 * r_max + c.skin_m);
  EXPECT_LE(cl.cell_count(), CellList<3>::kMaxCellsPerGrain * c.n + 1);
  EXPECT_GT(cl.cells_along(0), 3);
}

// ---------------------------------------------------------------------------
// Whole simulations. A box of four (2D) or six (3D) fixed steel walls, gravity,
// dissipative Hertz-Brilliantov with Haff-Werner friction, grains of radius
// 4.5 .. 5.2 mm on a grid of spacing 10.5 mm with random velocities of up to 0.5 m/s: they collide
// with each other and the walls and the pair list is rebuilt many times.

template <int D>
shakedem::SimulationOptions box_options(const std::string& search) {
  shakedem::SimulationOptions opt;
  opt.dt_s = 1e-6;
  opt.pair_search = search;
  opt.report_restitution = false;
  return opt;
}

template <int D>
void build_box(shakedem::Simulation<D>& sim, int per_side_x, int layers) {
  constexpr double spacing = 10.5e-3;  // m: gaps of 0.1 .. 1.5 mm
  const double side = spacing * (per_side_x + 1);
  for (int d = 0; d < D; ++d) {
    sim.add_wall(shakedem::side_wall<D>("low" + std::to_string(d), d, 0.0, +1.0));
    sim.add_wall(shakedem::side_wall<D>("high" + std::to_string(d), d, side, -1.0));
  }
  std::mt19937_64 rng(20240601);
  std::uniform_real_distribution<double> ur(4.5e-3, 5.2e-3), uv(-0.5, 0.5);
  const int across = D == 2 ? 1 : per_side_x;
  for (int l = 0; l < layers; ++l)
    for (int b = 0; b < across; ++b)
      for (int a = 0; a < per_side_x; ++a) {
        shakedem::Vec<D> x{}, v{};
        x[0] = spacing * (a + 1);
        if constexpr (D == 3) x[1] = spacing * (b + 1);
        x[D - 1] = spacing * (l + 1);
        for (int d = 0; d < D; ++d) v[d] = uv(rng);
        sim.add_particle(x, ur(rng), 0, v, {},
                         D == 2 ? shakedem::InertiaShape::disc : shakedem::InertiaShape::sphere);
      }
}

template <int D>
std::vector<double> run_box(const std::string& search, int per_side_x, int layers, std::int64_t steps,
                            std::string* used = nullptr) {
  shakedem::Simulation<D> sim(box_options<D>(search));
  build_box<D>(sim, per_side_x, layers);
  sim.initialize();
  if (used) *used = std::string(sim.pair_search_name());
  const std::vector<double> start = sim.state().pos;
  std::size_t contact_steps = 0;  // sum over the steps of the contacts (grain-grain and wall)
  sim.run(steps, [&](const shakedem::Simulation<D>& s) {
    contact_steps += s.contact_count();
    return true;
  });
  // The run means something: many collisions (a contact lasts ~20 steps,
  // so contact_steps / 20 estimates their number), and grains that moved by
  // many skins (so the pair list was rebuilt many times).
  const std::size_t n = sim.size();
  double max_disp = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    double d2 = 0.0;
    for (int d = 0; d < D; ++d) d2 += std::pow(sim.state().pos[d * n + i] - start[d * n + i], 2);
    max_disp = std::max(max_disp, std::sqrt(d2));
  }
  const double skin = sim.options().skin_fraction * 5.2e-3;
  std::printf("%s, D = %d: %zu contact-steps, largest displacement %.3g mm = %.1f skins\n", search.c_str(), D,
              contact_steps, 1e3 * max_disp, max_disp / skin);
  EXPECT_GT(contact_steps / 20, n) << search;
  EXPECT_GT(max_disp, 4.0 * skin) << search;
  std::vector<double> out = sim.state().pos;
  out.insert(out.end(), sim.state().vel.begin(), sim.state().vel.end());
  out.insert(out.end(), sim.state().angvel.begin(), sim.state().angvel.end());
  return out;
}

template <int D>
void simulations_agree(int per_side_x, int layers, std::int64_t steps) {
  std::string used_all, used_cells;
  const std::vector<double> a = run_box<D>("all_pairs", per_side_x, layers, steps, &used_all);
  const std::vector<double> b = run_box<D>("cell_list", per_side_x, layers, steps, &used_cells);
  EXPECT_EQ(used_all, "all_pairs");
  EXPECT_EQ(used_cells, "cell_list");
  ASSERT_EQ(a.size(), b.size());
  std::size_t differ = 0;
  for (std::size_t k = 0; k < a.size(); ++k) {
    EXPECT_TRUE(std::isfinite(a[k]));
    if (a[k] != b[k] && differ++ < 5) {
      EXPECT_EQ(a[k], b[k]) << "component " << k;
    }
  }
  EXPECT_EQ(differ, 0u);
}

// 300 discs (20 x 15), 20000 steps (0.02 s).
TEST(CellListSimulation, BoxOfDiscsBitIdentical2D) { simulations_agree<2>(20, 15, 20000); }
// 343 spheres (7 x 7 x 7), 10000 steps (0.01 s).
TEST(CellListSimulation, BoxOfSpheresBitIdentical3D) { simulations_agree<3>(7, 7, 10000); }

// ---------------------------------------------------------------------------
// The option.

TEST(PairSearchOption, KeywordsAndAuto) {
  using shakedem::kPairSearchCrossover;
  EXPECT_EQ(shakedem::SimulationOptions{}.pair_search, "auto");
  const auto name_for = [](const std::string& keyword, std::size_t n) {
    shakedem::SimulationOptions opt;
    opt.pair_search = keyword;
    shakedem::Simulation<2> sim(opt);
    for (std::size_t i = 0; i < n; ++i) sim.add_particle(shakedem::Vec<2>{{0.02 * static_cast<double>(i), 0.0}}, 5e-3);
    return std::string(sim.pair_search_name());
  };
  EXPECT_EQ(name_for("auto", 1), "all_pairs");
  EXPECT_EQ(name_for("auto", kPairSearchCrossover - 1), "all_pairs");
  EXPECT_EQ(name_for("auto", kPairSearchCrossover), "cell_list");
  EXPECT_EQ(name_for("all_pairs", 2 * kPairSearchCrossover), "all_pairs");
  EXPECT_EQ(name_for("cell_list", 2), "cell_list");
  EXPECT_EQ(shakedem::auto_pair_search(kPairSearchCrossover - 1), "all_pairs");
  EXPECT_EQ(shakedem::auto_pair_search(kPairSearchCrossover), "cell_list");

  // After initialize(), too; set_pair_search still replaces the choice.
  shakedem::SimulationOptions opt;
  opt.report_restitution = false;
  shakedem::Simulation<2> sim(opt);
  for (std::size_t i = 0; i < kPairSearchCrossover; ++i)
    sim.add_particle(shakedem::Vec<2>{{0.02 * static_cast<double>(i), 0.0}}, 5e-3);
  sim.set_pair_search(std::make_unique<AllPairs<2>>());
  sim.initialize();
  EXPECT_EQ(sim.pair_search_name(), "all_pairs");
}

TEST(PairSearchOption, UnknownKeywordIsRefused) {
  shakedem::SimulationOptions opt;
  opt.pair_search = "octree";
  try {
    shakedem::Simulation<2> sim(opt);
    ADD_FAILURE() << "pair_search = octree accepted";
  } catch (const shakedem::ParameterError& e) {
    EXPECT_STREQ(e.what(), "pair_search = octree: must be one of auto, all_pairs, cell_list");
  }
}

}  // namespace

// Identical grains keep one set of pair coefficients instead of one per listed
// pair: a pile of identical spheres gives the same bits as the same pile with
// one far-away sphere of another radius added (which makes every pair carry
// its own coefficients).
TEST(PairCoefficients, KeptOnceForIdenticalGrainsGiveTheSameBits) {
  const auto run_pile = [](bool odd_one) {
    shakedem::SimulationOptions opt;
    opt.dt_s = 1e-7;
    opt.gravity_m_s2 = 0.0;
    shakedem::Simulation<3> sim(opt);
    const double r = 1e-3, a = 2.0 * r * (1.0 - 1e-3);
    std::uint32_t seed = 11u;
    const auto uniform = [&seed] {
      seed = seed * 1664525u + 1013904223u;
      return static_cast<double>(seed >> 8) / 16777216.0 - 0.5;
    };
    for (int k = 0; k < 48; ++k) {
      const shakedem::Vec<3> x{{(k % 4) * a, (k / 4 % 4) * a, (k / 16) * a}};
      sim.add_particle(x, r, 0, shakedem::Vec<3>{{0.2 * uniform(), 0.2 * uniform(), 0.2 * uniform()}},
                       shakedem::Vec<3>{{50.0 * uniform(), 50.0 * uniform(), 50.0 * uniform()}});
    }
    if (odd_one) sim.add_particle(shakedem::Vec<3>{{1.0, 1.0, 1.0}}, 1.5 * r, 0);
    sim.initialize();
    sim.run(300);
    const auto& p = sim.state().pos;
    std::vector<double> first;  // the 48 spheres' positions, component by component
    for (int d = 0; d < 3; ++d)
      first.insert(first.end(), p.begin() + d * static_cast<long>(sim.size()),
                   p.begin() + d * static_cast<long>(sim.size()) + 48);
    return std::pair{first, sim.identical_grains()};
  };
  const auto [same, once] = run_pile(false);
  const auto [mixed, per_pair] = run_pile(true);
  EXPECT_TRUE(once);
  EXPECT_FALSE(per_pair);
  ASSERT_EQ(same.size(), mixed.size());
  long differ = 0;
  for (std::size_t k = 0; k < same.size(); ++k) differ += same[k] != mixed[k];
  EXPECT_EQ(differ, 0);
  EXPECT_NE(same[0], 0.0);  // the pile moved
}
