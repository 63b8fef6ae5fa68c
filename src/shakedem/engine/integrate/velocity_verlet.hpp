// Velocity Verlet (Swope et al. 1982), second order, one force evaluation a step:
//   v(t + dt/2) = v(t) + a(t) dt/2
//   x(t + dt)   = x(t) + v(t + dt/2) dt
//   a(t + dt)   from forces at x(t + dt), with the velocity estimate
//               v(t + dt/2) + a(t) dt/2 for the velocity-dependent parts
//   v(t + dt)   = v(t + dt/2) + a(t + dt) dt/2
// Angular velocities alike with torque / inertia (no angle is integrated).
#pragma once

#include <vector>

#include "shakedem/base/checkpoint.hpp"
#include "shakedem/engine/integrate/integrator_threads.hpp"
#include "shakedem/engine/integrate/step_target.hpp"

namespace shakedem {

class VelocityVerlet {
 public:
  static constexpr const char* keyword = "velocity_verlet";

  template <StepTarget Sim>
  void initialize(Sim& sim) {
    old_tr_.assign(sim.state().vel.size(), 0.0);
    old_rot_.assign(sim.state().angvel.size(), 0.0);
  }

  // Nothing outlives a step but the State (old_* is written before it is
  // read): a checkpoint holds no record of its own.
  void save(CheckpointWriter&, std::size_t) const {}
  template <StepTarget Sim>
  void restore(Sim& sim, const CheckpointReader&) {
    initialize(sim);
  }
  // observed: ignored (the State holds the step's result either way).
  template <StepTarget Sim>
  void step(Sim& sim, bool /*observed*/ = true) {
    auto& s = sim.state();
    const double dt = sim.dt();
    const std::size_t c0 = sim.first_moving_component();  // see Gear5::step
    const bool rot = sim.rotation_moves();
    // Element-wise: the same bits for any split. With threads, each thread
    // updates the grains of its block of the contact loop (see Gear5::step).
    const int nt = integrator_threads(sim);
    for_each_block(sim, nt, s.n, [&](std::size_t t, std::size_t a, std::size_t e) {
      drift<true>(s.pos, s.vel, s.force, s.inv_mass, s.n, c0, a, e, dt, old_tr_);
      positions_written(sim, t, a, e);
      if (rot) drift<false>(s.angvel, s.angvel, s.torque, s.inv_inertia, s.n, 0, a, e, dt, old_rot_);
    });
    positions_complete(sim);
    const auto kick_block = [&](std::size_t, std::size_t a, std::size_t e) {
      kick(s.vel, s.force, s.inv_mass, s.n, c0, a, e, dt, old_tr_);
      if (rot) kick(s.angvel, s.torque, s.inv_inertia, s.n, 0, a, e, dt, old_rot_);
    };
    // Each block as soon as its forces are final (see Gear5::step).
    forces_then_each_block(sim, sim.time() + dt, nt, s.n, kick_block);
    sim.advance_time();
  }

 private:
  // Half kick, drift, and the full-step velocity estimate seen by the forces
  // (grains a .. e of every component from c0 on).
  // kPos = false: no position, x unused (the rotation: the two half kicks only).
  template <bool kPos>
  static void drift(std::vector<double>& x, std::vector<double>& v, const std::vector<double>& f,
                    const std::vector<double>& inv_m, std::size_t n, std::size_t c0, std::size_t a, std::size_t e,
                    double dt, std::vector<double>& old) {
    for (std::size_t c = c0; c * n < v.size(); ++c)
      for (std::size_t i = a; i < e; ++i) {
        const std::size_t k = c * n + i;
        const double acc = f[k] * inv_m[i];
        old[k] = acc;
        v[k] += 0.5 * dt * acc;
        if constexpr (kPos) x[k] += v[k] * dt;
        v[k] += 0.5 * dt * acc;
      }
  }
  // Replace the estimate's second half kick by the one with the new acceleration.
  static void kick(std::vector<double>& v, const std::vector<double>& f, const std::vector<double>& inv_m,
                   std::size_t n, std::size_t c0, std::size_t a, std::size_t e, double dt,
                   const std::vector<double>& old) {
    for (std::size_t c = c0; c * n < v.size(); ++c)
      for (std::size_t i = a; i < e; ++i) {
        const std::size_t k = c * n + i;
        v[k] += 0.5 * dt * (f[k] * inv_m[i] - old[k]);
      }
  }

  std::vector<double> old_tr_, old_rot_;
};

}  // namespace shakedem
