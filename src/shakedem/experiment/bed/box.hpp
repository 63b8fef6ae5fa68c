// The container of a bed in a Simulation: the floor (wall 0, moved by the
// drive) and the side walls (BedSpec::container: the box's planes at 0 and
// W, or the cylinder of diameter W), and the grains of a settled bed at rest.
#pragma once

#include "shakedem/engine/simulation.hpp"
#include "shakedem/experiment/bed/bed.hpp"
#include "shakedem/geometry/wall.hpp"

namespace shakedem {

template <int D>
inline void add_container(Simulation<D>& sim, const BedSpec& b, const Drive& floor_drive) {
  sim.add_wall(horizontal_plate<D>("floor", 0.0, floor_drive));
  const double width_m = b.width_m;
  if (b.container == "cylinder") {
    sim.add_wall(vertical_cylinder<D>("side", 0.5 * width_m, 0.5 * width_m, 0.5 * width_m));
    return;
  }
  sim.add_wall(side_wall<D>("left", 0, 0.0, +1.0));
  sim.add_wall(side_wall<D>("right", 0, width_m, -1.0));
  if constexpr (D == 3) {
    sim.add_wall(side_wall<D>("front", 1, 0.0, +1.0));
    sim.add_wall(side_wall<D>("back", 1, width_m, -1.0));
  }
}

template <int D>
inline void add_grains(Simulation<D>& sim, const SettledBed& s) {
  const std::size_t n = s.size();
  for (std::size_t i = 0; i < n; ++i) {
    Vec<D> p{};
    for (int d = 0; d < D; ++d) p[d] = s.pos[static_cast<std::size_t>(d) * n + i];
    sim.add_particle(p, s.radius[i]);
  }
}

}  // namespace shakedem
