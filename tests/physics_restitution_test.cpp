// Restitution, contact time and maximum overlap of a head-on collision of two
// steel balls (R = 12.5 mm, Y = 210 GPa, nu = 0.29, 7700 kg/m^3), simulated by
// the engine (experiment/collision/collision.hpp, simulate_collision) and compared with
// an independent calculation written here.
//
// Theory (Schwager & Poschel, PRE 57, 650 (1998)). With xi the overlap,
//   m_eff xi'' = -rho (xi^(3/2) + A_d sqrt(xi) xi'),  xi(0) = 0, xi'(0) = v,
// the scaling xi = x0 x, t = t0 tau, x0 = (m_eff v^2 / rho)^(2/5), t0 = x0 / v
// leaves x'' = -sqrt(x) (x + a x'), x(0) = 0, x'(0) = 1, with the single
// parameter a = A_d (rho / m_eff)^(2/5) v^(1/5): the restitution depends on a
// alone. Clamped law: the force is max(F, 0), the contact ends when it reaches
// zero; unclamped: when the overlap returns to zero.
//
// The independent calculation (IndependentCollision below) does not integrate
// in time at all, so it shares neither method nor formulation with
// model/restitution_theory.cpp (RK4 in time on (x, x'), linear interpolation
// of the end event). It works in the phase plane with p = x':
//   A  compression, independent variable s = sqrt(x) (removes the sqrt(x)
//      singularity at the start): dp/ds = -2 s^2 (s^2 + a p) / p, dt/ds = 2 s / p,
//      from s = 0, p = 1 until p = 1/2;
//   B  around the turning point, independent variable p (x(p) is smooth there,
//      s(p) is not): dx/dp = -p / (sqrt(x) (x + a p)), dt/dp = -1 / (sqrt(x)(x + a p)),
//      from p = 1/2 through p = 0 (maximum overlap) to p = -1/5 (the force is
//      still repulsive there for a <= 1: epsilon(1) = 0.39 > 1/5);
//   C  restitution, s decreasing to 0 (unclamped) or to the root of
//      s^2 + a p = 0 (clamped; located by bisection on the length of the last
//      RK4 step, not by interpolation).
// Every right-hand side is smooth on its interval, so classical RK4 converges
// at 4th order; the test checks the calculation against itself at two
// resolutions (difference < 1e-10).
#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

#include "shakedem/model/restitution_theory.hpp"
#include "shakedem/experiment/collision/collision.hpp"

namespace {

using shakedem::CollisionResult;
using shakedem::CollisionSpec;

// ---------------------------------------------------------------------------
// Steel pair constants, computed here from the paper's eq. (17) rather than
// through the library's effective_modulus()/hertz_prefactor().
constexpr double kRadius = 12.5e-3;
constexpr double kYoung = 210e9;
constexpr double kPoisson = 0.29;
constexpr double kDensity = 7700.0;

double ball_mass() { return 4.0 / 3.0 * std::numbers::pi * kRadius * kRadius * kRadius * kDensity; }
double pair_m_eff() { return 0.5 * ball_mass(); }
// rho = 2 Y sqrt(R_eff) / (3 (1 - nu^2)), R_eff = R/2 for two equal balls.
double pair_rho() { return 2.0 * kYoung * std::sqrt(0.5 * kRadius) / (3.0 * (1.0 - kPoisson * kPoisson)); }
double length_scale(double v) { return std::pow(pair_m_eff() * v * v / pair_rho(), 0.4); }
double time_scale(double v) { return length_scale(v) / v; }
// A_d [s] that gives the scaled damping a at impact speed v.
double dissipation_for(double a, double v) { return a / (std::pow(pair_rho() / pair_m_eff(), 0.4) * std::pow(v, 0.2)); }

// Literature constants (Schwager & Poschel 1998): epsilon = 1 - C1 a + C2 a^2 - ...
constexpr double kC1 = 1.15344;
constexpr double kC2 = 0.79826;

// ---------------------------------------------------------------------------
// The independent calculation (see the header comment).
struct Scaled {
  double restitution;
  double contact_time;  // in units of t0
  double max_overlap;   // in units of x0
};

struct Y2 {
  double u, t;  // (p or x, time)
};

template <class F>
Y2 rk4(const F& f, double s, Y2 y, double h) {
  const Y2 k1 = f(s, y);
  const Y2 k2 = f(s + 0.5 * h, {y.u + 0.5 * h * k1.u, y.t + 0.5 * h * k1.t});
  const Y2 k3 = f(s + 0.5 * h, {y.u + 0.5 * h * k2.u, y.t + 0.5 * h * k2.t});
  const Y2 k4 = f(s + h, {y.u + h * k3.u, y.t + h * k3.t});
  return {y.u + h / 6.0 * (k1.u + 2.0 * k2.u + 2.0 * k3.u + k4.u),
          y.t + h / 6.0 * (k1.t + 2.0 * k2.t + 2.0 * k3.t + k4.t)};
}

// Largest step length in [0, h] (h may be negative) for which cond(rk4 result) holds, by bisection.
template <class F, class Cond>
double bisect_step(const F& f, double s, Y2 y, double h, const Cond& cond) {
  double ok = 0.0, bad = h;
  for (int it = 0; it < 200 && ok != bad; ++it) {
    const double mid = 0.5 * (ok + bad);
    if (mid == ok || mid == bad) break;
    (cond(s + mid, rk4(f, s, y, mid)) ? ok : bad) = mid;
  }
  return ok;
}

Scaled independent_collision(double a, bool clamp, int n) {
  // Phase A: s = sqrt(x) independent, (p, t) dependent.
  const auto fs = [a](double s, Y2 y) {
    const double p = y.u;
    return Y2{-2.0 * s * s * (s * s + a * p) / p, 2.0 * s / p};
  };
  // Phase B: p independent, (x, t) dependent.
  const auto fp = [a](double p, Y2 y) {
    const double d = std::sqrt(y.u) * (y.u + a * p);
    return Y2{-p / d, -1.0 / d};
  };
  const double p_switch = 0.5, p_end = -0.2;
  double s = 0.0;
  Y2 y{1.0, 0.0};
  const double hs = 2.0 / n;  // x_max <= 1.0934 for a >= 0, so s <= 1.046: at most ~n/2 steps
  const auto above_switch = [&](double, Y2 z) { return z.u > p_switch; };
  for (;;) {
    const Y2 next = rk4(fs, s, y, hs);
    if (!(next.u > p_switch)) break;
    y = next;
    s += hs;
  }
  const double last = bisect_step(fs, s, y, hs, above_switch);
  y = rk4(fs, s, y, last);
  s += last;

  Y2 z{s * s, y.t};
  double p = p_switch;
  for (int i = 0; i < n; ++i) {  // p from 1/2 down to 0
    z = rk4(fp, p, z, -p_switch / n);
    p = p_switch * (1.0 - static_cast<double>(i + 1) / n);
  }
  const double x_max = z.u;
  p = 0.0;
  for (int i = 0; i < n; ++i) {  // p from 0 down to -1/5
    z = rk4(fp, p, z, p_end / n);
    p = p_end * static_cast<double>(i + 1) / n;
  }

  // Phase C: s decreasing.
  s = std::sqrt(z.u);
  y = {p, z.t};
  const double hc = -s / n;
  const auto repulsive = [a](double ss, Y2 w) { return ss * ss + a * w.u > 0.0; };
  for (int i = 0; i < n; ++i) {
    const Y2 next = rk4(fs, s, y, hc);
    if (clamp && !repulsive(s + hc, next)) {
      const double h_end = bisect_step(fs, s, y, hc, repulsive);
      y = rk4(fs, s, y, h_end);
      return {-y.u, y.t, x_max};
    }
    y = next;
    s = (i == n - 1) ? 0.0 : s + hc;
  }
  return {-y.u, y.t, x_max};
}

// 4000 steps per phase; the self-check test shows it converged to < 1e-10.
Scaled independent(double a, bool clamp) { return independent_collision(a, clamp, 4000); }

CollisionResult simulate(double a, double v, bool clamp, const char* integrator = "gear5") {
  CollisionSpec spec;
  spec.speed_m_s = v;
  spec.radius_m = kRadius;
  spec.material.young_pa = kYoung;
  spec.material.poisson = kPoisson;
  spec.material.density_kg_m3 = kDensity;
  spec.contact.normal = "hertz_brilliantov";
  spec.contact.dissipation_s = dissipation_for(a, v);
  spec.contact.clamp_attractive = clamp;
  spec.integrator = integrator;
  return simulate_collision(spec);  // default step: elastic contact time / 2000
}

// Integration error of the engine's collision, from the smoothness of the law:
// near the start and the end of a contact the force behaves as a sqrt(xi) xi'
// (damping) and xi^(3/2) (elastic), which a polynomial integrator follows with
// a velocity error per contact edge of order a (dt/t0)^(3/2) and (dt/t0)^(5/2)
// (scaled units, coefficient 1: the measured coefficients are 0.07 - 0.2).
double edge_error_bound(double a, double dt_over_t0) {
  return a * std::pow(dt_over_t0, 1.5) + std::pow(dt_over_t0, 2.5);
}

const std::vector<double> kDampings = {0.01, 0.03, 0.1, 0.3, 1.0};

// ---------------------------------------------------------------------------

TEST(IndependentCalculation, ConvergedAndMatchesClosedForms) {
  for (double a : {0.0, 0.01, 0.1, 1.0}) {
    for (bool clamp : {true, false}) {
      const Scaled coarse = independent_collision(a, clamp, 2000);
      const Scaled fine = independent(a, clamp);
      // RK4 on smooth right-hand sides: halving the step reduces the error
      // 16-fold; measured differences are ~1e-10 at n = 2000, so 1e-9 here
      // certifies the n = 4000 values to ~1e-10 (far inside every tolerance below).
      EXPECT_NEAR(coarse.restitution, fine.restitution, 1e-9) << "a = " << a;
      EXPECT_NEAR(coarse.contact_time, fine.contact_time, 1e-9) << "a = " << a;
    }
  }
  // Elastic limit: closed forms t_c = 2 (2/5) (5/4)^(2/5) B(2/5, 1/2) = 3.2180655
  // and x_max = (5/4)^(2/5) = 1.0933621 (energy conservation).
  const Scaled el = independent(0.0, true);
  EXPECT_NEAR(el.restitution, 1.0, 1e-10);
  EXPECT_NEAR(el.contact_time, 3.2180655, 1e-7);  // 8 digits quoted
  EXPECT_NEAR(el.max_overlap, std::pow(1.25, 0.4), 1e-10);
  // The library's closed forms (Beta functions) agree with this quadrature-free
  // calculation to its accuracy, and C1 with the literature value 1.15344
  // (quoted truncated to 6 digits: within 1e-5).
  EXPECT_NEAR(shakedem::elastic_contact_time_scaled(), el.contact_time, 1e-9);
  EXPECT_NEAR(shakedem::elastic_max_overlap_scaled(), el.max_overlap, 1e-9);
  EXPECT_NEAR(shakedem::restitution_first_order_coefficient(), kC1, 1e-5);
  // C1 from the calculation itself: (1 - epsilon(a)) / a = C1 - C2 a + ... at a = 1e-4.
  EXPECT_NEAR((1.0 - independent(1e-4, false).restitution) / 1e-4, kC1, kC2 * 1e-4 + 1e-5);
}

TEST(IndependentCalculation, SmallDampingSeries) {
  // epsilon = 1 - C1 a + C2 a^2 + O(a^(5/2)): the clamp changes the result only
  // at order a^(5/2) (it acts where x < a |p|, storing energy ~ a^(5/2)), and the
  // next analytic term is O(a^3). So the remainder is bounded by a^(5/2)
  // (measured: 0.25 a^(5/2) clamped, less unclamped).
  for (double a : {1e-3, 3e-3, 1e-2}) {
    for (bool clamp : {true, false}) {
      const double series = 1.0 - kC1 * a + kC2 * a * a;
      // C1 and C2 are quoted to 6 digits (C1 truncated): add 1e-5 (a + a^2).
      EXPECT_NEAR(independent(a, clamp).restitution, series, std::pow(a, 2.5) + 1e-5 * (a + a * a))
          << "a = " << a << (clamp ? " clamped" : " unclamped");
    }
    // The first-order law alone is right to the second-order term, < a^2.
    EXPECT_NEAR(independent(a, true).restitution, 1.0 - kC1 * a, a * a) << "a = " << a;
  }
}

TEST(Restitution, LibraryTheoryMatchesIndependentCalculation) {
  // viscoelastic_collision() documents its error as far below 1e-6 in epsilon;
  // the independent values are good to ~1e-10. Measured difference: <= 1.2e-9.
  for (double a : kDampings) {
    for (bool clamp : {true, false}) {
      const Scaled ind = independent(a, clamp);
      const shakedem::CollisionOutcome lib = shakedem::viscoelastic_collision(a, clamp);
      EXPECT_NEAR(lib.restitution, ind.restitution, 1e-6) << "a = " << a << " clamp " << clamp;
      EXPECT_NEAR(lib.contact_time, ind.contact_time, 1e-6 * ind.contact_time) << "a = " << a;
      EXPECT_NEAR(lib.max_overlap, ind.max_overlap, 1e-6 * ind.max_overlap) << "a = " << a;
    }
  }
}

TEST(Restitution, SimulatedClampedCollisionMatchesTheory) {
  const double v = 0.1;
  for (double a : kDampings) {
    const Scaled th = independent(a, true);
    const CollisionResult sim = simulate(a, v, true);
    const double dt_t0 = sim.dt_s / time_scale(v);
    std::printf("clamped   a = %-4g: epsilon %.8f (theory %.8f, error %+.2e, bound %.2e), t_c error %+.2e, "
                "x_max error %+.2e (relative), dt/t0 = %.3g\n",
                a, sim.restitution, th.restitution, sim.restitution - th.restitution, edge_error_bound(a, dt_t0),
                sim.contact_time_s / (th.contact_time * time_scale(v)) - 1.0,
                sim.max_overlap_m / (th.max_overlap * length_scale(v)) - 1.0, dt_t0);
    // The tolerance, 2e-3 ...
    EXPECT_NEAR(sim.restitution, th.restitution, 2e-3) << "a = " << a;
    // ... and the integration error expected at this step (much smaller).
    EXPECT_NEAR(sim.restitution, th.restitution, edge_error_bound(a, dt_t0)) << "a = " << a;
    // Contact time and maximum overlap: the same edge errors, relative; the
    // sampled maximum of a smooth curve adds (dt/t0)^2.
    EXPECT_NEAR(sim.contact_time_s, th.contact_time * time_scale(v),
                edge_error_bound(1.0, dt_t0) * th.contact_time * time_scale(v))
        << "a = " << a;
    EXPECT_NEAR(sim.max_overlap_m, th.max_overlap * length_scale(v),
                (edge_error_bound(a, dt_t0) + dt_t0 * dt_t0) * th.max_overlap * length_scale(v))
        << "a = " << a;
  }
}

TEST(Restitution, SimulatedUnclampedCollisionMatchesTheory) {
  const double v = 0.1;
  for (double a : kDampings) {
    const Scaled th = independent(a, false);
    const CollisionResult sim = simulate(a, v, false);
    const double dt_t0 = sim.dt_s / time_scale(v);
    std::printf("unclamped a = %-4g: epsilon %.8f (theory %.8f, error %+.2e, bound %.2e), t_c error %+.2e\n", a,
                sim.restitution, th.restitution, sim.restitution - th.restitution, edge_error_bound(a, dt_t0),
                sim.contact_time_s / (th.contact_time * time_scale(v)) - 1.0);
    EXPECT_NEAR(sim.restitution, th.restitution, 2e-3) << "a = " << a;
    EXPECT_NEAR(sim.restitution, th.restitution, edge_error_bound(a, dt_t0)) << "a = " << a;
    EXPECT_NEAR(sim.contact_time_s, th.contact_time * time_scale(v),
                edge_error_bound(1.0, dt_t0) * th.contact_time * time_scale(v))
        << "a = " << a;
  }
}

TEST(Restitution, DependsOnlyOnScaledDamping) {
  // The same a at impact speeds 50x apart (A_d scaled by v^(-1/5)) gives the same epsilon.
  for (double a : {0.1, 1.0}) {
    const Scaled th = independent(a, true);
    for (double v : {0.02, 1.0}) {
      const CollisionResult sim = simulate(a, v, true);
      EXPECT_NEAR(sim.restitution, th.restitution, edge_error_bound(a, sim.dt_s / time_scale(v)))
          << "a = " << a << ", v = " << v;
    }
  }
}

TEST(Restitution, VelocityVerletAlsoMatches) {
  for (double a : {0.03, 1.0}) {
    const Scaled th = independent(a, true);
    const CollisionResult sim = simulate(a, 0.1, true, "velocity_verlet");
    EXPECT_NEAR(sim.restitution, th.restitution, edge_error_bound(a, sim.dt_s / time_scale(0.1))) << "a = " << a;
  }
}

TEST(Restitution, ClampMattersAtStrongDamping) {
  // At a = 1 the unclamped force pulls the grains back at the end of the
  // contact: epsilon 0.331 instead of 0.394. The difference (0.063) is 30x the
  // 2e-3 tolerance of the clamped comparison above, so that comparison fails
  // if the clamp is removed from the engine.
  const Scaled clamped = independent(1.0, true);
  const Scaled unclamped = independent(1.0, false);
  EXPECT_GT(clamped.restitution - unclamped.restitution, 0.05);
  const CollisionResult sim_clamped = simulate(1.0, 0.1, true);
  const CollisionResult sim_unclamped = simulate(1.0, 0.1, false);
  std::printf("a = 1: clamped %.6f, unclamped %.6f (theory %.6f, %.6f)\n", sim_clamped.restitution,
              sim_unclamped.restitution, clamped.restitution, unclamped.restitution);
  EXPECT_GT(sim_clamped.restitution - sim_unclamped.restitution, 0.05);
  EXPECT_GT(std::abs(sim_unclamped.restitution - clamped.restitution), 25 * 2e-3);
}

TEST(Elastic, RestitutionIsOne) {
  for (double v : {0.01, 0.1, 1.0}) {
    const CollisionResult sim = simulate(0.0, v, true);
    std::printf("elastic v = %g m/s: epsilon - 1 = %+.2e, contact time %.6e s\n", v, sim.restitution - 1.0,
                sim.contact_time_s);
    // The issue asks for 1e-6; the edge error at this step is (dt/t0)^(5/2) ~ 1e-7
    // (measured 5e-9).
    EXPECT_NEAR(sim.restitution, 1.0, 1e-6) << "v = " << v;
    EXPECT_NEAR(sim.restitution, 1.0, edge_error_bound(0.0, sim.dt_s / time_scale(v))) << "v = " << v;
  }
}

TEST(Elastic, ContactTimeClosedFormAndScaling) {
  // t_c = 3.2180655 t0 with t0 = (m_eff / rho)^(2/5) v^(-1/5): scales as v^(-1/5).
  // The end of an elastic contact is found by linear interpolation of the
  // overlap, which near the end is linear in t up to a (t_end - t)^(5/2) term:
  // timing error ~ (dt/t0)^(5/2) t0 ~ 1e-7 t0. Tolerance: relative 1e-6.
  const double tc_scaled = independent(0.0, true).contact_time;
  const CollisionResult ref = simulate(0.0, 0.1, true);
  EXPECT_NEAR(ref.contact_time_s, tc_scaled * time_scale(0.1), 1e-6 * ref.contact_time_s);
  // The issue quotes 1.19e-4 s at 0.1 m/s, to three figures: the closed form's
  // 1.1858e-4 s must round to it (within half a unit of the last digit).
  EXPECT_NEAR(ref.contact_time_s, 1.19e-4, 0.005e-4);
  // Maximum overlap (5/4)^(2/5) x0: sampling a smooth maximum, error (dt/t0)^2.
  const double dt_t0 = ref.dt_s / time_scale(0.1);
  EXPECT_NEAR(ref.max_overlap_m, std::pow(1.25, 0.4) * length_scale(0.1),
              dt_t0 * dt_t0 * ref.max_overlap_m);
  for (double v : {0.01, 0.03, 0.3, 1.0}) {
    const CollisionResult sim = simulate(0.0, v, true);
    EXPECT_NEAR(sim.contact_time_s * std::pow(v / 0.1, 0.2), ref.contact_time_s, 1e-6 * ref.contact_time_s)
        << "v = " << v;
    EXPECT_NEAR(sim.contact_time_s, tc_scaled * time_scale(v), 1e-6 * sim.contact_time_s) << "v = " << v;
  }
}

// Linear spring-dashpot, unclamped: m_eff xi'' = -k xi - eta xi', eta = 2 zeta
// sqrt(m_eff k), zeta = -ln e / sqrt(pi^2 + ln^2 e). Overlap
// xi = (v / w_d) exp(-zeta w0 t) sin(w_d t) returns to zero at t = pi / w_d with
// speed v exp(-zeta w0 pi / w_d) = e v, at every impact speed.
TEST(LinearDashpot, RestitutionAndContactTimeClosedForm) {
  const double k = 1e7;
  const double m_eff = pair_m_eff();
  for (double e : {0.3, 0.7, 0.9, 1.0}) {
    const double l = std::log(e);
    const double zeta = -l / std::sqrt(std::numbers::pi * std::numbers::pi + l * l);
    const double w0 = std::sqrt(k / m_eff);
    const double eta = 2.0 * zeta * std::sqrt(m_eff * k);
    const double wd = std::sqrt(k / m_eff - (eta / (2.0 * m_eff)) * (eta / (2.0 * m_eff)));
    for (double v : {0.1, 1.0}) {
      CollisionSpec spec;
      spec.speed_m_s = v;
      spec.contact.normal = "linear_dashpot";
      spec.contact.stiffness_n_m = k;
      spec.contact.restitution = e;
      spec.contact.clamp_attractive = false;
      const CollisionResult sim = simulate_collision(spec);
      const double w0dt = w0 * sim.dt_s;
      std::printf("linear dashpot e = %g, v = %g: epsilon error %+.2e (bound %.2e), t_c relative error %+.2e\n", e, v,
                  sim.restitution - e, 4.0 * zeta * w0dt + w0dt * w0dt, sim.contact_time_s * wd / std::numbers::pi - 1.0);
      // The dashpot force jumps by eta v at the start and by eta e v at the end
      // of the contact; a step that straddles a jump makes a velocity error up
      // to (eta / m_eff) dt v = 2 zeta w0 dt v per jump (measured: 0 - 0.3 of
      // it, depending on where the jump falls in the step). The kink of the
      // spring force at first touch adds (w0 dt)^2.
      EXPECT_NEAR(sim.restitution, e, 4.0 * zeta * w0dt + w0dt * w0dt) << "e = " << e << ", v = " << v;
      // Contact time: the overlap crosses zero linearly, its interpolation and
      // the jumps shift the end by O(dt^2): relative (w0 dt)^2.
      EXPECT_NEAR(sim.contact_time_s, std::numbers::pi / wd, w0dt * w0dt * std::numbers::pi / wd)
          << "e = " << e << ", v = " << v;
    }
  }
}

TEST(LinearDashpot, ClampRaisesRestitution) {
  // Clamped, the attractive end of the dashpot force is cut: epsilon = 0.397
  // instead of 0.3 (measured), far outside the unclamped bound above.
  CollisionSpec spec;
  spec.contact.normal = "linear_dashpot";
  spec.contact.restitution = 0.3;
  spec.contact.clamp_attractive = true;
  EXPECT_GT(simulate_collision(spec).restitution, 0.3 + 0.05);
}

TEST(Calibration, DissipationForRestitutionRoundTrips) {
  struct Case {
    double e, v;
    bool clamp;
  };
  for (const Case c : {Case{0.5, 0.1, true}, Case{0.9, 1.0, true}, Case{0.9, 0.1, false}}) {
    const double a_d = shakedem::dissipation_for_restitution(c.e, pair_rho(), pair_m_eff(), c.v, c.clamp);
    // Bisection on a to 1e-12 relative, d epsilon / d a ~ 1: the library's own
    // theory returns e to ~1e-12.
    EXPECT_NEAR(shakedem::hertz_brilliantov_collision(pair_rho(), pair_m_eff(), a_d, c.v, c.clamp).restitution, c.e,
                1e-10)
        << "e = " << c.e;
    // The independent calculation at that a: the library theory's accuracy, 1e-6.
    const double a = shakedem::viscoelastic_damping_parameter(a_d, pair_rho(), pair_m_eff(), c.v);
    EXPECT_NEAR(a, a_d * std::pow(pair_rho() / pair_m_eff(), 0.4) * std::pow(c.v, 0.2), 1e-12 * a);
    EXPECT_NEAR(independent(a, c.clamp).restitution, c.e, 1e-6) << "e = " << c.e;
    // And the simulated collision with that A_d gives e.
    CollisionSpec spec;
    spec.speed_m_s = c.v;
    spec.contact.dissipation_s = a_d;
    spec.contact.clamp_attractive = c.clamp;
    const CollisionResult sim = simulate_collision(spec);
    std::printf("calibrate e = %g at %g m/s (%s): A_d = %.6e s, a = %.6f, simulated epsilon error %+.2e\n", c.e, c.v,
                c.clamp ? "clamped" : "unclamped", a_d, a, sim.restitution - c.e);
    EXPECT_NEAR(sim.restitution, c.e, edge_error_bound(a, sim.dt_s / time_scale(c.v))) << "e = " << c.e;
  }
  EXPECT_EQ(shakedem::dissipation_for_restitution(1.0, pair_rho(), pair_m_eff(), 0.1, true), 0.0);
}

}  // namespace
