// What a simulation is built with: its options (SI units), the integrator by
// keyword, the grains' inertia shape, and the report initialize() returns.
#pragma once

#include <string>
#include <variant>

#include "shakedem/base/error.hpp"
#include "shakedem/engine/integrate/gear5.hpp"
#include "shakedem/engine/integrate/velocity_verlet.hpp"
#include "shakedem/model/model.hpp"

namespace shakedem {

using Integrator = std::variant<Gear5, VelocityVerlet>;

// Integrator by keyword: gear5 (c0 = gear_c0), velocity_verlet.
inline Integrator make_integrator(const std::string& keyword, double gear_c0) {
  if (keyword == Gear5::keyword) return Gear5(gear_c0);
  if (keyword == VelocityVerlet::keyword) return VelocityVerlet{};
  keyword_fail("integrator", keyword, "must be one of gear5, velocity_verlet");
}

// Moment of inertia I = k m R^2 of a grain: a solid sphere (k = 2/5, the
// paper's grains) or a disc (k = 1/2). The mass is always the sphere's,
// (4/3) pi R^3 density: the paper's grains are balls even in 2D.
enum class InertiaShape { sphere, disc };
inline double inertia_factor(InertiaShape s) { return s == InertiaShape::sphere ? 0.4 : 0.5; }
inline InertiaShape inertia_shape_from(const std::string& keyword) {
  if (keyword == "sphere") return InertiaShape::sphere;
  if (keyword == "disc") return InertiaShape::disc;
  keyword_fail("particles.inertia", keyword, "must be one of sphere, disc");
}

// The most OpenMP threads a run asks for (--threads, [integrator] threads):
// more than any machine's cores, and far below the thread count whose stacks
// alone exhaust the memory (--threads 1e9 was std::bad_alloc, issue 33).
inline constexpr int kMaxThreads = 1024;

struct SimulationOptions {
  double dt_s = 1e-6;
  double gravity_m_s2 = 9.81;             // magnitude, along -axis D-1
  ContactSpec contact{};
  std::string integrator = "gear5";
  double gear_c0 = kGearC0VelocityDependent;
  double typical_speed_m_s = 1.0;         // for the time-step check and the start-up report
  double max_dt_fraction = 0.1;           // dt must be <= this * contact time at the typical speed
  double max_overlap_fraction = 0.1;      // runaway: overlap > this * smaller radius stops the run
  double skin_fraction = 0.2;             // Verlet skin = this * largest radius
  bool axial_fast_path = true;            // use the exact 1D kernel when the grains are on one vertical line
  bool chain_fast_path = true;            // ... and the chain kernel when they are numbered bottom to top
  bool report_restitution = true;         // initialize() computes the restitution at the typical speed (theory)
  // OpenMP threads of the force loop and the integrator: 1 serial (default),
  // 0 all cores, n > 1 that many. Used only with 2+ threads and from
  // parallel_min_grains grains on; the results never depend on it; at most
  // kMaxThreads.
  int threads = 1;
  // With 2+ threads and from this many grains on, the general contact loop
  // and the integrator run in parallel: the grains are split into one block
  // of consecutive indices per thread, each thread sums its own grains' forces
  // in the serial loop's order, and the few pairs that join two blocks are
  // computed first into slots (engine/simulation.hpp, threaded_contact_loop).
  // Same bits as the serial loop for any thread count: the choice is about
  // speed only (small systems do not pay for a parallel region).
  std::size_t parallel_min_grains = 1000;
  // Every this many steps of a parallel run, the blocks are cut again so that
  // each thread's share of the estimated work follows its measured speed (its
  // block time over the last steps): on a machine whose cores run at
  // different speeds (a shared host), the faster core takes more grains
  // instead of waiting for the slower one. 0: shares fixed at 1 / threads.
  // Speed only: the bits do not depend on where the blocks are cut.
  int rebalance_every = 50;
  // A parallel run of the general loop times itself and falls back to one
  // thread while that is faster (a core slow or taken by another process),
  // probing the threads again now and then (engine/loops/thread_governor.hpp).
  // false: always threads. Speed only: the same bits either way.
  bool adaptive_threads = true;
  // The governor's clock [s]; nullptr: omp_get_wtime (tests give a fake one).
  double (*thread_clock)() = nullptr;
  // Verlet-list builder: auto (all_pairs below kPairSearchCrossover grains,
  // cell_list from it on), all_pairs, cell_list. Same pairs, same order, same
  // results; only the cost of a rebuild differs.
  std::string pair_search = "auto";
  // The instruction set of the pair forces (engine/loops/pair_kernel.hpp):
  // auto (the widest this CPU runs), baseline, avx2, avx512. Same bits.
  std::string kernel_isa = "auto";
  // Background viscous damping c [1/s] from time drag_from_s [s] on: every
  // grain also feels F = -m c v and T = -I c w (0: none, the default and the
  // physics of every run). For preparing packings only (a bed's pour and
  // relaxation, docs/model.md 16.1), as LAMMPS' fix viscous or the "global
  // damping" of DEM codes: it changes no static equilibrium (it vanishes at
  // rest), only how fast one is reached. Requires c dt <= max_dt_fraction.
  double drag_per_s = 0.0;
  double drag_from_s = 0.0;
};

// What initialize() reports (and what a user should read before a long run).
struct StartupReport {
  double contact_time_s = 0;         // shortest elastic contact at the typical speed
  double dt_over_contact_time = 0;   // dt / contact_time_s
  double damping_time_s = 0;         // shortest dashpot time m_eff / c (INFINITY without damping)
  double dt_over_damping_time = 0;   // dt / damping_time_s
  double restitution = 1;            // restitution of that contact at the typical speed (NaN: not computed)
  double typical_speed_m_s = 0;
  std::string normal_law, tangential_law, integrator;
};

}  // namespace shakedem
