// Background damping (SimulationOptions::drag_per_s, used to prepare beds):
// a free grain's velocity and angular velocity decay as exp(-c t) (the closed
// form of m dv/dt = -m c v), nothing happens before drag_from_s, a drag too
// strong for the step is refused, and without drag the bits are the same as
// before the option existed (drag 0 is skipped).
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "shakedem/engine/simulation.hpp"

namespace {

using shakedem::Simulation;
using shakedem::SimulationOptions;

struct Decay {
  double v, w, x;
};

// One sphere, no gravity, no walls: v0 = 1 m/s along x, w0 = 2 rad/s; drag c from t_from on.
Decay free_grain(const std::string& integrator, double c, double t_from, double duration_s, double dt) {
  SimulationOptions o;
  o.dt_s = dt;
  o.gravity_m_s2 = 0.0;
  o.integrator = integrator;
  o.drag_per_s = c;
  o.drag_from_s = t_from;
  o.report_restitution = false;
  Simulation<3> sim(o);
  // R = 1 m: its (never used) self-contact time 6e-3 s passes the start-up check at dt = 1e-5 s.
  sim.add_particle({0.0, 0.0, 0.0}, 1.0, 0, {1.0, 0.0, 0.0}, {0.0, 0.0, 2.0});
  sim.initialize();
  sim.run(sim.steps_for(duration_s));
  return {sim.state().velocity(0)[0], sim.state().angular_velocity(0)[2], sim.state().position(0)[0]};
}

TEST(Drag, AFreeGrainDecaysExponentially) {
  const double c = 10.0, t = 0.1, dt = 1e-5;  // c t = 1, c dt = 1e-4
  for (const char* integ : {"gear5", "velocity_verlet"}) {
    const Decay d = free_grain(integ, c, 0.0, t, dt);
    // Closed form: v = v0 e^(-c t), x = v0 (1 - e^(-c t)) / c. Gear-5 and
    // Verlet are at least second order: the error per unit time is of order
    // (c dt)^2 ~ 1e-8 relative; 1e-6 leaves room and fails for a drag off by 0.01 %.
    EXPECT_NEAR(d.v, std::exp(-c * t), 1e-6 * std::exp(-c * t)) << integ;
    EXPECT_NEAR(d.w, 2.0 * std::exp(-c * t), 2e-6 * std::exp(-c * t)) << integ;
    EXPECT_NEAR(d.x, (1.0 - std::exp(-c * t)) / c, 1e-6 * (1.0 - std::exp(-c * t)) / c) << integ;
  }
}

TEST(Drag, NothingBeforeItsStartTime) {
  // Undamped for 0.05 s, then damped for 0.05 s. The switch is a jump of the
  // force, which Gear-5's higher derivatives smear over a few steps: an error
  // of order c dt = 1e-4 of the velocity (measured 3e-5), not of (c dt)^2.
  const double c = 10.0, dt = 1e-5;
  const Decay d = free_grain("gear5", c, 0.05, 0.1, dt);
  EXPECT_NEAR(d.v, std::exp(-0.5), 2.0 * c * dt);
  // ... and that velocity error carried over the remaining 0.05 s in x.
  EXPECT_NEAR(d.x, 0.05 + (1.0 - std::exp(-0.5)) / c, 2.0 * c * dt * 0.05);
  const Decay none = free_grain("gear5", 0.0, 0.0, 0.1, dt);
  EXPECT_NEAR(none.v, 1.0, 1e-12);
  EXPECT_NEAR(none.w, 2.0, 1e-12);
  EXPECT_NEAR(none.x, 0.1, 1e-12);
}

TEST(Drag, TooStrongForTheStepIsRefused) {
  SimulationOptions o;
  o.dt_s = 1e-3;
  o.drag_per_s = 200.0;  // c dt = 0.2 > max_dt_fraction 0.1
  try {
    Simulation<2> sim(o);
    FAIL() << "no ParameterError";
  } catch (const shakedem::ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find("drag_per_s = 200"), std::string::npos) << e.what();
  }
  o.drag_per_s = -1.0;
  EXPECT_THROW(Simulation<2>{o}, shakedem::ParameterError);
}

}  // namespace
