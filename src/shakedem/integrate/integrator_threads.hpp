// How many OpenMP threads an integrator may use for its element-wise loops:
// what the simulation allows (Simulation::parallel_threads), or 1 for a
// simulation type that does not say (the integrators' test doubles).
#pragma once

#include <cstddef>
#include <utility>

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

}  // namespace shakedem
