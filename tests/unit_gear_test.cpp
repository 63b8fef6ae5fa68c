// Convergence of the integrators (engine/integrate/gear5.hpp, velocity_verlet.hpp) on
// a harmonic oscillator, through a minimal simulation type that has exactly the
// interface the integrators use: state(), dt(), time(), compute_forces(t),
// advance_time().
//
// The measured order of the global error at a fixed time T = 10 / omega from
// three steps h, h/2, h/4 is p = log2(e(h) / e(h/2)) (and again for h/2, h/4).
//
// Start-up. Gear5::initialize() sets r2 = dt^2 a(t0) / 2 and r3 = r4 = 0, which
// is exact only if x''' and x'''' vanish at t0. Otherwise the first step makes
// an O(dt^2) velocity error that stays in the trajectory (measured: order 2 for
// a damped oscillator released from rest). To measure the order of the scheme
// itself, the main tests use a manufactured solution with a flat start:
//   x(t) = sin^6(omega t)   (x, x', ..., x^(5) all vanish at t = 0),
// obtained by adding the known forcing f(t) = x'' + 2 zeta omega x' + omega^2 x
// to the oscillator force -omega^2 x - 2 zeta omega x'. The force is evaluated
// at the state and time the integrator passes, as in the engine.
//
// Theory and measurement (T = 10, omega = 1, h = 10/400 .. 10/1600):
//   undamped, c0 = 19/120: position error order 5, velocity order 4;
//   undamped, c0 = 19/90:  velocity order 4 (position error 10-30x larger than
//                          with 19/120, local order 4.5-4.7 tending to 4);
//   damped (velocity-dependent force): order 4 for both c0;
//   velocity Verlet: order 2.
// A measured order is accepted within +-0.3 of the integer: the next term of
// the error expansion is one power of (omega h) <= 0.025 smaller, so the local
// slopes sit within ~0.1 of the integer (measured), and +-0.3 still tells
// neighbouring orders apart.
#include <cmath>
#include <cstdio>
#include <string>

#include <gtest/gtest.h>

#include "shakedem/base/error.hpp"
#include "shakedem/engine/state.hpp"
#include "shakedem/engine/integrate/gear5.hpp"
#include "shakedem/engine/integrate/velocity_verlet.hpp"
#include "shakedem/engine/simulation.hpp"

namespace {

using shakedem::Gear5;
using shakedem::VelocityVerlet;

// x'' = -w^2 x - 2 zeta w x' + forcing(t), one particle of unit mass and
// inertia, motion along x only (2D state).
struct Oscillator {
  double omega = 1.0, zeta = 0.0;
  bool manufactured = true;  // add the forcing of x = sin^6(w t)
};

double sin6(double w, double t) { return std::pow(std::sin(w * t), 6); }
double sin6_d1(double w, double t) { return 6.0 * w * std::pow(std::sin(w * t), 5) * std::cos(w * t); }
double sin6_d2(double w, double t) {
  const double s = std::sin(w * t);
  return w * w * (30.0 * std::pow(s, 4) - 36.0 * std::pow(s, 6));
}

class TinySim {
 public:
  TinySim(const Oscillator& o, double dt, double x0, double v0) : o_(o), dt_(dt) {
    s_.n = 1;
    s_.pos = {x0, 0.0};
    s_.vel = {v0, 0.0};
    s_.force = {0.0, 0.0};
    s_.angvel = {0.0};
    s_.torque = {0.0};
    s_.radius = {1.0};
    s_.mass = {1.0};
    s_.inertia = {1.0};
    s_.inv_mass = {1.0};
    s_.inv_inertia = {1.0};
    s_.material = {0};
  }
  shakedem::State<2>& state() { return s_; }
  const shakedem::State<2>& state() const { return s_; }
  double dt() const { return dt_; }
  // Every component and the rotation are integrated (no axial mode here).
  std::size_t first_moving_component() const { return 0; }
  bool rotation_moves() const { return true; }
  double time() const { return static_cast<double>(step_) * dt_; }
  void advance_time() { ++step_; }
  void compute_forces(double t) {
    const double w = o_.omega, z = o_.zeta;
    double f = -w * w * s_.pos[0] - 2.0 * z * w * s_.vel[0];
    if (o_.manufactured) f += sin6_d2(w, t) + 2.0 * z * w * sin6_d1(w, t) + w * w * sin6(w, t);
    s_.force[0] = f;
    s_.force[1] = 0.0;
    s_.torque[0] = 0.0;
  }

 private:
  Oscillator o_;
  double dt_;
  long step_ = 0;
  shakedem::State<2> s_;
};

// The test double and what Simulation hands its integrator are both the
// integrators' narrow step interface (engine/integrate/step_target.hpp).
static_assert(shakedem::StepTarget<TinySim>);
static_assert(shakedem::StepTarget<shakedem::StepView<shakedem::Simulation<2>>>);
static_assert(shakedem::StepTarget<shakedem::StepView<shakedem::Simulation<3>>>);

struct Errors {
  double x, v;  // |x - x_exact|, |v - v_exact| / omega at T
  double max() const { return std::max(x, v); }
};

// Exact solution of the unforced oscillator from (x0, v0).
void free_solution(const Oscillator& o, double t, double x0, double v0, double& x, double& v) {
  const double w = o.omega, z = o.zeta, wd = w * std::sqrt(1.0 - z * z);
  const double e = std::exp(-z * w * t), b = (v0 + z * w * x0) / wd;
  x = e * (x0 * std::cos(wd * t) + b * std::sin(wd * t));
  v = -z * w * x + e * (-x0 * wd * std::sin(wd * t) + b * wd * std::cos(wd * t));
}

template <class Integrator>
Errors run(Integrator integ, const Oscillator& o, double T, int steps, double x0 = 0.0, double v0 = 0.0) {
  TinySim sim(o, T / steps, x0, v0);
  sim.compute_forces(0.0);
  integ.initialize(sim);
  for (int k = 0; k < steps; ++k) integ.step(sim);
  double xe, ve;
  if (o.manufactured) {
    xe = sin6(o.omega, T);
    ve = sin6_d1(o.omega, T);
  } else {
    free_solution(o, T, x0, v0, xe, ve);
  }
  return {std::abs(sim.state().pos[0] - xe), std::abs(sim.state().vel[0] - ve) / o.omega};
}

struct Orders {
  double x1, x2, v1, v2, m1, m2;  // pairwise orders (h, h/2) and (h/2, h/4)
};

template <class Make>
Orders measure(const Make& make, const Oscillator& o, int n0, const std::string& label, double x0 = 0.0,
               double v0 = 0.0) {
  const double T = 10.0 / o.omega;
  const Errors e0 = run(make(), o, T, n0, x0, v0);
  const Errors e1 = run(make(), o, T, 2 * n0, x0, v0);
  const Errors e2 = run(make(), o, T, 4 * n0, x0, v0);
  const Orders p{std::log2(e0.x / e1.x), std::log2(e1.x / e2.x), std::log2(e0.v / e1.v),
                 std::log2(e1.v / e2.v), std::log2(e0.max() / e1.max()), std::log2(e1.max() / e2.max())};
  std::printf("%-40s N = %d, %d, %d: |dx| %.3g %.3g %.3g (orders %.2f %.2f), |dv| %.3g %.3g %.3g (orders %.2f %.2f)\n",
              label.c_str(), n0, 2 * n0, 4 * n0, e0.x, e1.x, e2.x, p.x1, p.x2, e0.v, e1.v, e2.v, p.v1, p.v2);
  return p;
}

constexpr double kOrderTol = 0.3;
const double kC0Textbook = 19.0 / 120.0;
const double kC0Gear = 19.0 / 90.0;

TEST(Gear5, UndampedTextbookCoefficientIsFifthOrderInPosition) {
  const Oscillator o{1.0, 0.0, true};
  const Orders p = measure([] { return Gear5(kC0Textbook); }, o, 400, "gear5 c0=19/120 undamped");
  EXPECT_NEAR(p.x1, 5.0, kOrderTol);
  EXPECT_NEAR(p.x2, 5.0, kOrderTol);
  EXPECT_NEAR(p.v1, 4.0, kOrderTol);
  EXPECT_NEAR(p.v2, 4.0, kOrderTol);
}

TEST(Gear5, UndampedGearCoefficientIsFourthOrder) {
  const Oscillator o{1.0, 0.0, true};
  const Orders p = measure([] { return Gear5(kC0Gear); }, o, 400, "gear5 c0=19/90 undamped");
  EXPECT_NEAR(p.m1, 4.0, kOrderTol);
  EXPECT_NEAR(p.m2, 4.0, kOrderTol);
  EXPECT_NEAR(p.v2, 4.0, kOrderTol);
  // 19/90 gives up the cancellation that makes 19/120 fifth order in position
  // for position-only forces: at the same step its position error is larger
  // (measured 24x at N = 800; asserted > 5x).
  const double T = 10.0;
  EXPECT_GT(run(Gear5(kC0Gear), o, T, 800).x, 5.0 * run(Gear5(kC0Textbook), o, T, 800).x);
}

TEST(Gear5, DampedIsFourthOrderForBothCoefficients) {
  const Oscillator o{1.0, 0.1, true};  // velocity-dependent force
  for (double c0 : {kC0Gear, kC0Textbook}) {
    const Orders p = measure([c0] { return Gear5(c0); }, o, 400,
                             c0 == kC0Gear ? "gear5 c0=19/90 damped" : "gear5 c0=19/120 damped");
    EXPECT_NEAR(p.x1, 4.0, kOrderTol) << "c0 = " << c0;
    EXPECT_NEAR(p.x2, 4.0, kOrderTol) << "c0 = " << c0;
    EXPECT_NEAR(p.v1, 4.0, kOrderTol) << "c0 = " << c0;
    EXPECT_NEAR(p.v2, 4.0, kOrderTol) << "c0 = " << c0;
  }
}

TEST(Gear5, PlainOscillatorFromTurningPointIsFourthOrder) {
  // No forcing, released at rest from x = 1: x''' = -w^2 x' = 0 at t = 0, so
  // the engine's start r3 = 0 is exact (r4 = 0 is not, which the corrector
  // absorbs: measured order 4 in the combined error).
  const Oscillator o{1.0, 0.0, false};
  for (double c0 : {kC0Gear, kC0Textbook}) {
    const Orders p = measure([c0] { return Gear5(c0); }, o, 800,
                             c0 == kC0Gear ? "gear5 c0=19/90 free, from x=1" : "gear5 c0=19/120 free, from x=1",
                             1.0, 0.0);
    EXPECT_NEAR(p.m1, 4.0, kOrderTol) << "c0 = " << c0;
    EXPECT_NEAR(p.m2, 4.0, kOrderTol) << "c0 = " << c0;
  }
}

TEST(VelocityVerlet, SecondOrder) {
  for (double zeta : {0.0, 0.1}) {
    for (bool manufactured : {true, false}) {
      const Oscillator o{1.0, zeta, manufactured};
      const Orders p =
          measure([] { return VelocityVerlet{}; }, o, 400,
                  std::string("velocity_verlet zeta=") + (zeta > 0 ? "0.1" : "0") + (manufactured ? " forced" : " free"),
                  manufactured ? 0.0 : 1.0, 0.0);
      EXPECT_NEAR(p.m1, 2.0, kOrderTol) << "zeta = " << zeta;
      EXPECT_NEAR(p.m2, 2.0, kOrderTol) << "zeta = " << zeta;
    }
  }
}

TEST(Gear5, CoefficientIsValidated) {
  EXPECT_NO_THROW(Gear5{kC0Textbook});
  EXPECT_DOUBLE_EQ(Gear5().c0(), 19.0 / 90.0);  // the paper's default, eq. (24)
  for (double bad : {0.0, -0.1, 1.0, std::nan("")}) EXPECT_THROW(Gear5{bad}, shakedem::ParameterError) << bad;
}

// Gear5 does a step's correction and the next step's prediction in one pass,
// keeping the prediction in spare arrays between steps. Observed between steps
// (as every observer does), the State must hold the corrected values of the
// plain scheme: predict, evaluate, correct, written out here step by step with
// the same operations (so the comparison is exact), on the damped, forced
// oscillator.
TEST(Gear5, BetweenStepsTheStateIsThePlainSchemesCorrectedState) {
  const Oscillator o{1.0, 0.3, true};
  const double dt = 0.01, h2 = 0.5 * dt * dt, inv_dt = 1.0 / dt;
  const double c[5] = {19.0 / 90.0, 3.0 / 4.0, 1.0, 1.0 / 2.0, 1.0 / 12.0};
  TinySim sim(o, dt, 0.2, -0.1);
  sim.compute_forces(0.0);
  Gear5 gear;
  gear.initialize(sim);
  // The reference: x, v and r2, r3, r4 of the one translational value.
  double x = 0.2, v = -0.1, r2 = h2 * sim.state().force[0], r3 = 0.0, r4 = 0.0;
  for (int step = 1; step <= 200; ++step) {
    gear.step(sim);
    const double r1 = v * dt;
    x += r1 + r2 + r3 + r4;
    v = (r1 + 2.0 * r2 + 3.0 * r3 + 4.0 * r4) * inv_dt;
    r2 = r2 + 3.0 * r3 + 6.0 * r4;
    r3 = r3 + 4.0 * r4;
    const double t = (step - 1) * dt + dt, w = o.omega, z = o.zeta;  // as Gear5: time() + dt
    double f = -w * w * x - 2.0 * z * w * v;  // as TinySim::compute_forces, term by term
    f += sin6_d2(w, t) + 2.0 * z * w * sin6_d1(w, t) + w * w * sin6(w, t);
    const double delta = h2 * f * 1.0 - r2;
    x += c[0] * delta;
    v += c[1] * delta * inv_dt;
    r2 += c[2] * delta;
    r3 += c[3] * delta;
    r4 += c[4] * delta;
    ASSERT_EQ(sim.state().pos[0], x) << "step " << step;
    ASSERT_EQ(sim.state().vel[0], v) << "step " << step;
  }
  EXPECT_NE(x, 0.2);
}

}  // namespace
