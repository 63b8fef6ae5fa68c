// The time-step loop allocates nothing. This file replaces the global
// operator new / delete with counting versions (malloc / free underneath, so
// the sanitizers still see every block), builds a 20-ball column in a tube,
// initializes it, runs a warm-up and then counts the allocations made by
// sim.run() over many steps: there must be none.
//
// Two runs per integrator: a column resting on a fixed plate, and one on a
// plate driven with A = 5 mm at 10 Hz (Gamma = 2), where the grains move by
// more than the Verlet skin during the counted window, so the pair list is
// rebuilt inside it (checked) and the driven wall's kinematics are evaluated
// every step.
#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <new>
#include <string>
#include <string_view>
#include <vector>

#include <gtest/gtest.h>

#include "shakedem/experiment/bed/bed.hpp"
#include "shakedem/experiment/column/column.hpp"
#include "shakedem/observe/sampler.hpp"

namespace {
std::atomic<bool> g_counting{false};
std::atomic<long> g_allocations{0};

void* counted_alloc(std::size_t size) {
  if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1, std::memory_order_relaxed);
  return std::malloc(size == 0 ? 1 : size);
}
void* counted_aligned_alloc(std::size_t size, std::align_val_t align) {
  if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1, std::memory_order_relaxed);
  const std::size_t a = static_cast<std::size_t>(align);
  const std::size_t rounded = (size + a - 1) / a * a;
  return std::aligned_alloc(a, rounded == 0 ? a : rounded);
}
}  // namespace

// GCC flags free() inside a replacement operator delete as "mismatched" with
// operator new (it cannot know that the replacement new uses malloc).
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
#endif

void* operator new(std::size_t size) {
  if (void* p = counted_alloc(size)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) {
  if (void* p = counted_alloc(size)) return p;
  throw std::bad_alloc();
}
void* operator new(std::size_t size, const std::nothrow_t&) noexcept { return counted_alloc(size); }
void* operator new[](std::size_t size, const std::nothrow_t&) noexcept { return counted_alloc(size); }
void* operator new(std::size_t size, std::align_val_t align) {
  if (void* p = counted_aligned_alloc(size, align)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size, std::align_val_t align) {
  if (void* p = counted_aligned_alloc(size, align)) return p;
  throw std::bad_alloc();
}
void* operator new(std::size_t size, std::align_val_t align, const std::nothrow_t&) noexcept {
  return counted_aligned_alloc(size, align);
}
void* operator new[](std::size_t size, std::align_val_t align, const std::nothrow_t&) noexcept {
  return counted_aligned_alloc(size, align);
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }

namespace {

using shakedem::Simulation;

struct Counted {
  long allocations;
  double max_displacement_m;
  double skin_m;
};

Counted count_allocations(const std::string& integrator, bool driven, const std::string& pair_search = "auto") {
  shakedem::SimulationOptions opt;
  opt.dt_s = 1e-6;
  opt.integrator = integrator;
  opt.pair_search = pair_search;
  Simulation<2> sim(opt);
  shakedem::ColumnSpec spec;
  spec.balls = 20;
  spec.tube = true;
  if (driven) {
    shakedem::DriveSpec d;
    d.kind = "sinusoid";
    d.amplitude_m = 5e-3;
    d.frequency_hz = 10.0;
    spec.plate_drive = shakedem::Drive(d);
  }
  build_column(sim, spec, shakedem::column_equilibrium_overlaps(spec, opt.gravity_m_s2));
  sim.initialize();
  sim.run(2000);  // warm-up

  const std::vector<double> before = sim.state().pos;
  g_allocations = 0;
  g_counting = true;
  sim.run(50'000);  // 0.05 s: half a drive period
  g_counting = false;
  const long n = g_allocations.load();

  double max_disp = 0.0;
  const std::size_t np = sim.size();
  for (std::size_t i = 0; i < np; ++i) {
    const double dx = sim.state().pos[i] - before[i], dy = sim.state().pos[np + i] - before[np + i];
    max_disp = std::max(max_disp, std::sqrt(dx * dx + dy * dy));
  }
  return {n, max_disp, opt.skin_fraction * spec.radius_m};
}

TEST(Allocation, CountingWorks) {
  // The counter sees an allocation (so a zero below means something).
  g_allocations = 0;
  g_counting = true;
  auto* v = new std::vector<double>(100);
  g_counting = false;
  delete v;
  EXPECT_GE(g_allocations.load(), 2);  // the vector object and its buffer
}

TEST(Allocation, TimeStepLoopAllocatesNothing) {
  for (const std::string integrator : {"gear5", "velocity_verlet"}) {
    for (bool driven : {false, true}) {
      const Counted c = count_allocations(integrator, driven);
      std::printf("%s, %s plate: %ld allocations in 50000 steps (max displacement %.3g mm, skin %.3g mm)\n",
                  integrator.c_str(), driven ? "driven" : "fixed", c.allocations, 1e3 * c.max_displacement_m,
                  1e3 * c.skin_m);
      EXPECT_EQ(c.allocations, 0) << integrator << (driven ? ", driven plate" : ", fixed plate");
      // A grain that moved more than the skin since the window began is more
      // than skin/2 from where the pair list was last built: the list was
      // rebuilt inside the counted window.
      if (driven) {
        EXPECT_GT(c.max_displacement_m, c.skin_m) << integrator;
      }
    }
  }
}

// The same with each pair search forced (auto takes all_pairs for 20 balls):
// a cell-list rebuild reuses its buffers.
TEST(Allocation, PairSearchRebuildsAllocateNothing) {
  for (const std::string search : {"all_pairs", "cell_list"}) {
    const Counted c = count_allocations("gear5", true, search);
    std::printf("%s: %ld allocations in 50000 steps (max displacement %.3g mm)\n", search.c_str(), c.allocations,
                1e3 * c.max_displacement_m);
    EXPECT_EQ(c.allocations, 0) << search;
    EXPECT_GT(c.max_displacement_m, c.skin_m) << search;
  }
}

// The bed's per-sample observables (centre of mass, granular temperature,
// top layer airborne) allocate nothing: counted around their calls only,
// inside the time-step loop of a falling 2D fill of 80 discs.
TEST(Allocation, BedObservablesAllocateNothing) {
  shakedem::BedSpec b;
  b.grains = 80;
  const shakedem::SettledBed fill = shakedem::random_fill(b);
  shakedem::SimulationOptions o = shakedem::default_bed_model().sim;
  shakedem::Simulation<2> sim(o, {b.material});
  sim.add_wall(shakedem::horizontal_plate<2>("floor", 0.0));
  for (std::size_t i = 0; i < fill.size(); ++i)
    sim.add_particle(shakedem::Vec<2>{fill.pos[i], fill.pos[fill.size() + i]}, fill.radius[i]);
  sim.initialize();
  const std::vector<std::size_t> top = shakedem::top_layer(fill);
  std::vector<char> in_top(fill.size(), 0);
  for (std::size_t i : top) in_top[i] = 1;
  double sink = 0;
  g_allocations.store(0);
  sim.run(2000, [&](const shakedem::Simulation<2>& s) {
    g_counting.store(true);
    sink += shakedem::centre_of_mass_height(s) + shakedem::granular_temperature(s);
    sink += shakedem::top_layer_airborne(s, top, in_top) ? 1.0 : 0.0;
    g_counting.store(false);
    return true;
  });
  EXPECT_EQ(g_allocations.load(), 0);
  EXPECT_GT(sink, 0.0);
}

// The Sampler's rows (the column's series.csv columns) allocate nothing once
// the output string has room: counted around append_row only, every 10 steps
// of a driven 20-ball column.
TEST(Allocation, SamplerRowsAllocateNothing) {
  shakedem::SimulationOptions opt;
  Simulation<2> sim(opt);
  shakedem::ColumnSpec spec;
  spec.balls = 20;
  shakedem::DriveSpec d;
  d.amplitude_m = 5e-3;
  spec.plate_drive = shakedem::Drive(d);
  build_column(sim, spec, shakedem::column_equilibrium_overlaps(spec, opt.gravity_m_s2));
  sim.initialize();
  const std::array<std::string_view, 8> names = {
      "time_s",           "plate_y_m",          "y{}_m",       "top_overlap_m", "top_force_n",
      "kinetic_energy_j", "potential_energy_j", "com_height_m"};
  const shakedem::Sampler<2> sampler(sim, names, 10);
  std::string line;
  line.reserve(4096);
  long rows = 0;
  g_allocations.store(0);
  sim.run(2000, [&](const Simulation<2>& s) {
    if (!sampler.due(s)) return true;
    line.clear();
    g_counting.store(true);
    sampler.append_row(s, line);
    g_counting.store(false);
    ++rows;
    return true;
  });
  EXPECT_EQ(g_allocations.load(), 0);
  EXPECT_EQ(rows, 200);
  EXPECT_EQ(std::count(line.begin(), line.end(), ','), 26);  // 27 columns
}

}  // namespace
