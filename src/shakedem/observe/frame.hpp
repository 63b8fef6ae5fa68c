// A picture of the simulation at one time step: what snapshots (frames.csv,
// the column figures) and ParaView (.vtp) show. Plain data, SI units, vectors
// always with three components (2D: z = 0; the 2D rotation is about z).
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "shakedem/engine/simulation.hpp"
#include "shakedem/geometry/wall.hpp"

namespace shakedem {

using Vec3 = std::array<double, 3>;

struct FrameWall {
  std::string name;
  WallShape<3> shape{};       // the wall's shape in 3D space (2D: in the x-y plane)
  double displacement_m = 0;  // its drive's displacement now [m]
  double level_m = 0;         // a plane's n . x now, another shape's displacement [m]
};

struct Frame {
  int dimension = 2;
  double time_s = 0;
  std::int64_t step = 0;
  std::vector<Vec3> position, velocity, angular_velocity;  // [m], [m/s], [rad/s]
  std::vector<Vec3> contact_force;                         // sum of contact forces on the grain (gravity excluded) [N]
  std::vector<double> radius;                              // [m]
  std::vector<int> contacts;                               // grains and walls the grain overlaps now
  std::vector<FrameWall> walls;

  std::size_t size() const { return radius.size(); }
  // Level of the wall called `name` [m]; NaN if there is none.
  double wall_level(const std::string& name) const {
    for (const FrameWall& w : walls)
      if (w.name == name) return w.level_m;
    return std::numeric_limits<double>::quiet_NaN();
  }
};

template <int D>
Frame capture_frame(const Simulation<D>& sim) {
  constexpr int kR = kRot<D>;
  const State<D>& s = sim.state();
  const std::size_t n = sim.size();
  Frame f;
  f.dimension = D;
  f.time_s = sim.time();
  f.step = sim.step_count();
  f.position.resize(n), f.velocity.resize(n), f.angular_velocity.resize(n), f.contact_force.resize(n);
  f.radius.resize(n), f.contacts.assign(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    for (int d = 0; d < D; ++d) {
      const std::size_t k = static_cast<std::size_t>(d) * n + i;
      f.position[i][d] = s.pos[k];
      f.velocity[i][d] = s.vel[k];
      // The stored force includes gravity (compute_forces adds m g first).
      f.contact_force[i][d] = s.force[k] - s.mass[i] * sim.gravity()[d];
    }
    for (int r = 0; r < kR; ++r) f.angular_velocity[i][kR == 1 ? 2 : r] = s.angvel[static_cast<std::size_t>(r) * n + i];
    f.radius[i] = s.radius[i];
  }
  // Contacts by geometry, over the pairs that can touch.
  sim.for_each_pair_in_reach([&](std::size_t i, std::size_t j) {
    if (sim.overlap(i, j) > 0.0) ++f.contacts[i], ++f.contacts[j];
  });
  for (std::size_t w = 0; w < sim.walls().size(); ++w) {
    const Wall<D>& wall = sim.walls()[w];
    FrameWall fw;
    fw.name = wall.name;
    fw.shape = std::visit([](const auto& sh) -> WallShape<3> { return sh.to3(); }, wall.shape);
    fw.displacement_m = sim.wall_displacement(w, sim.time());
    fw.level_m = sim.wall_level(w, sim.time());
    f.walls.push_back(fw);
    for (std::size_t i = 0; i < n; ++i)
      if (sim.wall_overlap(i, w) > 0.0) ++f.contacts[i];
  }
  return f;
}

}  // namespace shakedem
