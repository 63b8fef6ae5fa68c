// How many OpenMP threads an integrator may use for its element-wise loops:
// what the simulation allows (Simulation::parallel_threads), or 1 for a
// simulation type that does not say (the integrators' test doubles).
#pragma once

#include <cstddef>
#include <utility>

#include <omp.h>

namespace shakedem {

template <class Sim>
int integrator_threads(const Sim& sim) {
  if constexpr (requires { sim.parallel_threads(); }) return sim.parallel_threads();
  else return 1;
}

// The grains [a, e) that thread t of integrator_threads(sim) updates: the
// simulation's block of its contact loop (Simulation::thread_block), or for a
// simulation type that does not say, all n grains on thread 0.
template <class Sim>
std::pair<std::size_t, std::size_t> integrator_block(const Sim& sim, int t, std::size_t n) {
  if constexpr (requires { sim.thread_block(t); }) return sim.thread_block(t);
  else return {t == 0 ? 0 : n, n};
}

// body(t, a, e) for the grains [a, e) of every thread's block t: serially on
// all n grains (t = 0) when nt = 1 (no parallel region), else one region of nt
// threads, each taking its own block (integrator_block). Element-wise updates
// give the same bits for any split.
template <class Sim, class Body>
void for_each_block(const Sim& sim, int nt, std::size_t n, Body&& body) {
  if (nt > 1) {
#pragma omp parallel num_threads(nt)
    for (int t = omp_get_thread_num(); t < nt; t += omp_get_num_threads()) {
      const auto [a, e] = integrator_block(sim, t, n);
      body(static_cast<std::size_t>(t), a, e);
    }
  } else {
    body(std::size_t{0}, std::size_t{0}, n);
  }
}

// The forces at time t, then body(t, a, e) on every block as for_each_block:
// through Simulation::compute_forces(t, body), which runs each block's body
// as soon as that block's forces are final (inside the force loop's region in
// a parallel run), or, for a simulation type without it, the forces and then
// for_each_block.
template <class Sim, class Body>
void forces_then_each_block(Sim& sim, double t, int nt, std::size_t n, Body&& body) {
  if constexpr (requires { sim.compute_forces(t, body); }) {
    sim.compute_forces(t, body);
  } else {
    sim.compute_forces(t);
    for_each_block(sim, nt, n, body);
  }
}

// Called by an integrator once it has written the positions the next force
// evaluation will see: for the grains [a, e) of block t, inside the block's
// loop (positions_written; the lines are still in the core's cache), then
// once for all after the loop (positions_complete). Simulation uses them to
// check whether the pair list needs a rebuild without reading every position
// again; a simulation type that does not say gets nothing.
template <class Sim>
void positions_written(Sim& sim, std::size_t t, std::size_t a, std::size_t e) {
  if constexpr (requires { sim.positions_written(t, a, e); }) sim.positions_written(t, a, e);
}
template <class Sim>
void positions_complete(Sim& sim) {
  if constexpr (requires { sim.positions_complete(); }) sim.positions_complete();
}

}  // namespace shakedem
