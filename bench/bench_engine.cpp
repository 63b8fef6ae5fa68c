// Engine micro-benchmarks: the normal-force kernel, full time steps of the
// paper's column (Gear-5, Hertz-Brilliantov + Haff-Werner, tube walls, a
// sinusoidal plate) for N = 2, 20, 200; of a 3D box of spheres (5000 and
// 20000) at 1 and 2 OpenMP threads; and one pair-list build by AllPairs
// and CellList in 2D and 3D for N = 50 .. 20000 (the crossover that
// SimulationOptions::pair_search = "auto" uses, kPairSearchCrossover). Time
// per step (per build) is the number to compare; "items" are particle-steps
// (grains per build).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>
#include <vector>

#include <benchmark/benchmark.h>

#include "shakedem/model/normal_force.hpp"
#include "shakedem/experiment/column/column.hpp"
#include "shakedem/engine/neighbor/cell_list.hpp"
#include "shakedem/experiment/bed/bed.hpp"
#include "shakedem/engine/neighbor/pair_search.hpp"

#include <memory>

namespace {

using namespace shakedem;

void BM_HertzBrilliantovForce(benchmark::State& state) {
  const PairCoefficients pc{1.2e10, 0.0315};
  const HertzBrilliantov law{3e-6, true};
  double xi = 1e-7, rate = 1e-3, sum = 0.0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(xi);
    sum += law.force(pc, xi, rate);
    xi += 1e-12;
  }
  benchmark::DoNotOptimize(sum);
}
BENCHMARK(BM_HertzBrilliantovForce);

Simulation<2> make_column(int balls, const std::string& integrator) {
  SimulationOptions opt;
  opt.integrator = integrator;
  ColumnSpec spec;
  spec.balls = balls;
  DriveSpec d;
  d.kind = "sinusoid";
  d.amplitude_m = 1e-4;  // gentle: the column stays closed, every contact active
  d.frequency_hz = 10.0;
  spec.plate_drive = Drive(d);
  Simulation<2> sim(opt, {spec.material});
  build_column(sim, spec, column_equilibrium_overlaps(spec, opt.gravity_m_s2));
  sim.initialize();
  return sim;
}

void column_steps(benchmark::State& state, const std::string& integrator) {
  const int balls = static_cast<int>(state.range(0));
  Simulation<2> sim = make_column(balls, integrator);
  for (auto _ : state) sim.run(1000);
  state.SetItemsProcessed(state.iterations() * 1000 * balls);
  state.SetLabel("1000 steps an iteration: time in us = ns per step");
}

void BM_ColumnStepGear5(benchmark::State& state) { column_steps(state, "gear5"); }
void BM_ColumnStepVerlet(benchmark::State& state) { column_steps(state, "velocity_verlet"); }
BENCHMARK(BM_ColumnStepGear5)->Arg(2)->Arg(20)->Arg(200)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_ColumnStepVerlet)->Arg(20)->Unit(benchmark::kMicrosecond);

// A 3D box of spheres (steel, R = 12.5 mm) on a cubic lattice of spacing
// 2R (1 - 1e-5): every neighbour pair in contact (6 per sphere inside), under
// gravity, with random velocities up to 0.1 m/s and spins up to 10 rad/s,
// six walls, Hertz-Brilliantov + Haff-Werner, Gear-5. The pair list comes
// from whatever PairSearch the simulation uses by default (all pairs now; its
// build runs at initialize(), outside the timing, and rarely inside it: the
// grains move ~1e-4 m per 1000 steps, the skin is 2.5 mm).
std::unique_ptr<Simulation<3>> make_box(int spheres, int threads) {
  SimulationOptions opt;
  opt.threads = threads;
  opt.typical_speed_m_s = 1.0;
  auto sim = std::make_unique<Simulation<3>>(opt);
  const int side = static_cast<int>(std::ceil(std::cbrt(static_cast<double>(spheres))));
  const double r = 12.5e-3, a = 2.0 * r * (1.0 - 1e-5);
  const int layers = (spheres + side * side - 1) / (side * side);
  const double extent[3] = {side * a, side * a, layers * a};
  for (int axis = 0; axis < 3; ++axis) {
    sim->add_wall(side_wall<3>("low", axis, 0.0, +1.0));
    sim->add_wall(side_wall<3>("high", axis, extent[axis], -1.0));
  }
  std::uint32_t seed = 11u;
  const auto uniform = [&seed] {
    seed = seed * 1664525u + 1013904223u;
    return static_cast<double>(seed >> 8) / 16777216.0 - 0.5;
  };
  for (int p = 0; p < spheres; ++p) {
    const int i = p % side, j = p / side % side, k = p / (side * side);
    sim->add_particle(Vec<3>{{(i + 0.5) * a, (j + 0.5) * a, (k + 0.5) * a}}, r, 0,
                      Vec<3>{{0.2 * uniform(), 0.2 * uniform(), 0.2 * uniform()}},
                      Vec<3>{{20.0 * uniform(), 20.0 * uniform(), 20.0 * uniform()}});
  }
  sim->initialize();
  return sim;
}

// Arguments: spheres, threads.
void BM_Box3DStep(benchmark::State& state) {
  const int spheres = static_cast<int>(state.range(0));
  auto sim = make_box(spheres, static_cast<int>(state.range(1)));
  constexpr int kSteps = 10;
  for (auto _ : state) sim->run(kSteps);
  state.SetItemsProcessed(state.iterations() * kSteps * spheres);
  state.counters["ns_per_particle_step"] = benchmark::Counter(
      static_cast<double>(state.iterations()) * kSteps * spheres, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["contacts"] = static_cast<double>(sim->contact_count());
  state.SetLabel("10 steps an iteration");
}
BENCHMARK(BM_Box3DStep)
    ->Args({5000, 1})
    ->Args({5000, 2})
    ->Args({20000, 1})
    ->Args({20000, 2})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
// A random, non-overlapping packing of n grains of radius 1 mm at solid
// fraction 0.5: a simple (square / cubic) lattice of spacing a with
// (pi R^2 or 4/3 pi R^3) / a^D = 0.5 (a = 2.51 R in 2D, 2.03 R in 3D), every
// grain displaced at random by up to 0.45 of the gap along each axis, the
// grains numbered in random order (as after some mixing). Component-major
// positions [m].
struct Packing {
  std::size_t n;
  std::vector<double> pos, radius;
  double skin_m;
};

template <int D>
Packing random_packing(std::size_t n) {
  constexpr double r = 1e-3;  // m
  const double grain_volume = D == 2 ? std::numbers::pi * r * r : 4.0 / 3.0 * std::numbers::pi * r * r * r;
  const double a = std::pow(grain_volume / 0.5, 1.0 / D);
  const std::size_t side = static_cast<std::size_t>(std::ceil(std::pow(static_cast<double>(n), 1.0 / D)));
  std::mt19937_64 rng(12345);
  std::uniform_real_distribution<double> jitter(-0.45 * (a - 2 * r), 0.45 * (a - 2 * r));
  std::vector<std::size_t> site(n);
  for (std::size_t i = 0; i < n; ++i) site[i] = i;
  std::shuffle(site.begin(), site.end(), rng);
  Packing p{n, std::vector<double>(static_cast<std::size_t>(D) * n), std::vector<double>(n, r), 0.2 * r};
  for (std::size_t i = 0; i < n; ++i) {
    std::size_t rest = site[i];
    for (int d = 0; d < D; ++d) {
      p.pos[static_cast<std::size_t>(d) * n + i] = a * static_cast<double>(rest % side) + jitter(rng);
      rest /= side;
    }
  }
  return p;
}

template <class Search, int D>
void BM_PairSearch(benchmark::State& state) {
  const Packing p = random_packing<D>(static_cast<std::size_t>(state.range(0)));
  const Search search;
  std::vector<Pair> out;
  out.reserve(4 * p.n);
  for (auto _ : state) {
    out.clear();
    search.build(p.pos.data(), p.radius.data(), p.n, p.skin_m, out);
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
  state.counters["pairs"] = static_cast<double>(out.size());
}
#define SHAKEDEM_PAIR_SEARCH_SIZES \
  ->Arg(20)->Arg(30)->Arg(50)->Arg(75)->Arg(100)->Arg(150)->Arg(200)->Arg(500)->Arg(1000)->Arg(5000)->Arg(20000) \
      ->Unit(benchmark::kMicrosecond)
BENCHMARK(BM_PairSearch<AllPairs<2>, 2>) SHAKEDEM_PAIR_SEARCH_SIZES;
BENCHMARK(BM_PairSearch<CellList<2>, 2>) SHAKEDEM_PAIR_SEARCH_SIZES;
BENCHMARK(BM_PairSearch<AllPairs<3>, 3>) SHAKEDEM_PAIR_SEARCH_SIZES;
BENCHMARK(BM_PairSearch<CellList<3>, 3>) SHAKEDEM_PAIR_SEARCH_SIZES;
#undef SHAKEDEM_PAIR_SEARCH_SIZES

// The bed's random fill (experiment/bed/settle.cpp) of Bizon et al.'s box
// (examples/bizon1998.toml: spheres of R 1-1.01 mm, W = 0.201 m, fill
// fraction 0.3), N grains: O(N) with the placement's cell lookup.
void BM_RandomFillBizon(benchmark::State& state) {
  shakedem::BedSpec b;
  b.dimension = 3;
  b.grains = static_cast<int>(state.range(0));
  b.radius_m = 1e-3;
  b.radius_max_m = 1.01e-3;
  b.width_m = 0.201 * std::sqrt(static_cast<double>(b.grains) / 60000.0);
  for (auto _ : state) benchmark::DoNotOptimize(shakedem::random_fill(b).pos.data());
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_RandomFillBizon)->Arg(6000)->Arg(60000)->Arg(200000)->Unit(benchmark::kMillisecond);

}  // namespace
