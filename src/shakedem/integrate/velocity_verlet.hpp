// Velocity Verlet (Swope et al. 1982), second order, one force evaluation a step:
//   v(t + dt/2) = v(t) + a(t) dt/2
//   x(t + dt)   = x(t) + v(t + dt/2) dt
//   a(t + dt)   from forces at x(t + dt), with the velocity estimate
//               v(t + dt/2) + a(t) dt/2 for the velocity-dependent parts
//   v(t + dt)   = v(t + dt/2) + a(t + dt) dt/2
// Rotation angles alike with torque / inertia.
#pragma once

#include <vector>

#include "shakedem/integrate/integrator_threads.hpp"

namespace shakedem {

class VelocityVerlet {
 public:
  static constexpr const char* keyword = "velocity_verlet";

  template <class Sim>
  void initialize(Sim& sim) {
    old_tr_.assign(sim.state().vel.size(), 0.0);
    old_rot_.assign(sim.state().angvel.size(), 0.0);
  }

  template <class Sim>
  void step(Sim& sim) {
    auto& s = sim.state();
    const double dt = sim.dt();
    const std::size_t c0 = sim.first_moving_component();  // see Gear5::step
    const bool rot = sim.rotation_moves();
    const int nt = integrator_threads(sim);  // element-wise: the same bits for any count
    drift(s.pos, s.vel, s.force, s.inv_mass, s.n, c0, dt, old_tr_, nt);
    if (rot) drift(s.angle, s.angvel, s.torque, s.inv_inertia, s.n, 0, dt, old_rot_, nt);
    sim.compute_forces(sim.time() + dt);
    kick(s.vel, s.force, s.inv_mass, s.n, c0, dt, old_tr_, nt);
    if (rot) kick(s.angvel, s.torque, s.inv_inertia, s.n, 0, dt, old_rot_, nt);
    sim.advance_time();
  }

 private:
  // Half kick, drift, and the full-step velocity estimate seen by the forces.
  static void drift(std::vector<double>& x, std::vector<double>& v, const std::vector<double>& f,
                    const std::vector<double>& inv_m, std::size_t n, std::size_t c0, double dt,
                    std::vector<double>& old, int nt) {
    for (std::size_t c = c0; c * n < x.size(); ++c) {
#pragma omp parallel for num_threads(nt) if (nt > 1) schedule(static)
      for (std::size_t i = 0; i < n; ++i) {
        const std::size_t k = c * n + i;
        const double a = f[k] * inv_m[i];
        old[k] = a;
        v[k] += 0.5 * dt * a;
        x[k] += v[k] * dt;
        v[k] += 0.5 * dt * a;
      }
    }
  }
  // Replace the estimate's second half kick by the one with the new acceleration.
  static void kick(std::vector<double>& v, const std::vector<double>& f, const std::vector<double>& inv_m,
                   std::size_t n, std::size_t c0, double dt, const std::vector<double>& old, int nt) {
    for (std::size_t c = c0; c * n < v.size(); ++c)
#pragma omp parallel for num_threads(nt) if (nt > 1) schedule(static)
      for (std::size_t i = 0; i < n; ++i) {
        const std::size_t k = c * n + i;
        v[k] += 0.5 * dt * (f[k] * inv_m[i] - old[k]);
      }
  }

  std::vector<double> old_tr_, old_rot_;
};

}  // namespace shakedem
