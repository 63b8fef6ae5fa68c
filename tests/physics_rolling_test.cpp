// A disc launched sliding (v0, omega = 0) along a floor under gravity with
// Haff-Werner friction (gamma_t = 0.3 kg/s, mu = 0.5, the paper's Table 1)
// ends rolling at v0 / (1 + I / (m R^2)): 2/3 v0 with a solid disc's inertia
// (I = m R^2 / 2), 5/7 v0 with a sphere's (I = 2 m R^2 / 5).
//
// Why: friction F_t is the only horizontal force and acts at lever R (the
// engine's contact point is R n from the centre), so m v + (I / R) |omega| is
// conserved (any linear integrator keeps this linear invariant exactly); the
// slip s = v - |omega| R decays until s = 0 (rolling). Then
//   v = (v0 + k s) / (1 + k),  k = I / (m R^2).
// Slip dynamics: ds/dt = -(1 + 1/k) min(gamma_t s, mu F_n) / m with F_n = m g.
// Above s_c = mu m g / gamma_t (Coulomb branch) it falls linearly, reaching
// s_c within t_1 = (v0 - s_c) / (lambda s_c), lambda = gamma_t (1 + 1/k) / m;
// after that it decays as exp(-lambda (t - t_1)). The residual slip at the end
// follows from that, and the test checks that it is far below its tolerance
// before relying on it; the residual itself is checked against the prediction.
#include <cmath>
#include <cstdio>
#include <numbers>

#include <gtest/gtest.h>

#include "shakedem/engine/simulation.hpp"

namespace {

using shakedem::InertiaShape;
using shakedem::Simulation;
using shakedem::Vec;

constexpr double kRadius = 12.5e-3;
constexpr double kG = 9.81;
constexpr double kGammaT = 0.3, kMu = 0.5;

struct Outcome {
  double v, omega, v_coulomb_phase, t_coulomb_phase, slip_predicted, k;
};

Outcome launch(InertiaShape shape, double v0, double duration_s) {
  shakedem::SimulationOptions opt;
  opt.dt_s = 1e-6;
  opt.gravity_m_s2 = kG;
  opt.contact.tangential = "haff_werner";
  opt.contact.tangential_damping_kg_s = kGammaT;
  opt.contact.friction = kMu;
  opt.typical_speed_m_s = v0;
  Simulation<2> sim(opt);
  sim.add_wall(shakedem::horizontal_plate<2>("floor", 0.0));
  // Resting on the floor at its static overlap (m g / rho_wall)^(2/3), so the
  // normal force is m g from the start.
  const double m = 4.0 / 3.0 * std::numbers::pi * kRadius * kRadius * kRadius * 7700.0;
  const double estar = 210e9 / (2.0 * (1.0 - 0.29 * 0.29));
  const double xi = std::pow(m * kG / (4.0 / 3.0 * estar * std::sqrt(kRadius)), 2.0 / 3.0);
  sim.add_particle(Vec<2>{{0.0, kRadius - xi}}, kRadius, 0, Vec<2>{{v0, 0.0}}, {}, shape);
  sim.initialize();

  Outcome out{};
  out.k = shakedem::inertia_factor(shape);
  const double s_c = kMu * m * kG / kGammaT;
  const double lambda = kGammaT * (1.0 + 1.0 / out.k) / m;
  const double t1 = std::max(0.0, (v0 - s_c) / (lambda * s_c));
  out.slip_predicted = std::min(v0, s_c) * std::exp(-lambda * (duration_s - t1));
  // Halfway through the Coulomb phase, record v to check the deceleration mu g.
  sim.run(static_cast<std::int64_t>(std::llround(0.5 * t1 / opt.dt_s)));
  out.t_coulomb_phase = sim.time();
  out.v_coulomb_phase = sim.state().vel[0];
  sim.run(static_cast<std::int64_t>(std::llround(duration_s / opt.dt_s)) - sim.step_count());
  out.v = sim.state().vel[0];
  out.omega = sim.state().angvel[0];
  EXPECT_NEAR(sim.state().vel[1], 0.0, 1e-9);  // still resting on the floor
  return out;
}

void check(InertiaShape shape, double expected_ratio, const char* name) {
  const double v0 = 2.0, duration = 1.2;
  const Outcome o = launch(shape, v0, duration);
  EXPECT_DOUBLE_EQ(1.0 / (1.0 + o.k), expected_ratio);
  // Tolerance 1e-5 (relative to v0): the predicted residual slip (slip_predicted,
  // ~3e-9 of v0 for the sphere, ~5e-8 for the disc) must be 10x below it,
  // leaving the rest for the integrator, whose invariant error is ~1e-11.
  const double tol = 1e-5;
  ASSERT_LT(o.slip_predicted / v0, 0.1 * tol);
  // In the engine's sign convention the contact point moves at v + omega R
  // (omega counter-clockwise), so rolling to +x means omega = -v / R.
  const double slip = o.v + o.omega * kRadius;
  std::printf("%s: v/v0 = %.9f (expected %.9f, error %.2e), slip/v0 = %.4e (predicted %.4e), Coulomb phase: "
              "v = %.12f m/s at t = %.4f s (expected %.12f)\n",
              name, o.v / v0, expected_ratio, o.v / v0 - expected_ratio, slip / v0, o.slip_predicted / v0,
              o.v_coulomb_phase, o.t_coulomb_phase, v0 - kMu * kG * o.t_coulomb_phase);
  EXPECT_NEAR(o.v / v0, expected_ratio, tol) << name;
  EXPECT_NEAR(slip / v0, 0.0, tol) << name << ": rolling condition v = |omega| R";
  EXPECT_LT(o.omega, 0.0) << name;
  // The two-phase slip solution is exact for this model, so the residual slip
  // must match it; the branch switch falls inside one step (relative timing
  // error lambda dt ~ 2e-5) and Gear-5's error on exp(-lambda t) is far
  // smaller: tolerance 1e-3 relative.
  EXPECT_NEAR(slip, o.slip_predicted, 1e-3 * o.slip_predicted) << name;
  // The linear invariant m v + (I/R) |omega| = m v0, to rounding.
  EXPECT_NEAR((o.v - o.k * o.omega * kRadius) / v0, 1.0, 1e-9) << name;
  // While sliding, Coulomb friction mu m g decelerates the centre at mu g: a
  // constant force, integrated exactly; the normal force is m g to the ~1e-9
  // relative accuracy of the static overlap's rounding.
  EXPECT_NEAR(o.v_coulomb_phase, v0 - kMu * kG * o.t_coulomb_phase, 1e-8 * v0) << name;
}

TEST(Rolling, SlidingDiscEndsRollingAtTwoThirds) { check(InertiaShape::disc, 2.0 / 3.0, "disc inertia"); }
TEST(Rolling, SlidingSphereEndsRollingAtFiveSevenths) { check(InertiaShape::sphere, 5.0 / 7.0, "sphere inertia"); }

}  // namespace
