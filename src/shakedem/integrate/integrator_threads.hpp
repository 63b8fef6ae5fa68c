// How many OpenMP threads an integrator may use for its element-wise loops:
// what the simulation allows (Simulation::parallel_threads), or 1 for a
// simulation type that does not say (the integrators' test doubles).
#pragma once

namespace shakedem {

template <class Sim>
int integrator_threads(const Sim& sim) {
  if constexpr (requires { sim.parallel_threads(); }) return sim.parallel_threads();
  else return 1;
}

}  // namespace shakedem
