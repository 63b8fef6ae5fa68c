// A resting column of N steel balls on a fixed plate, in 2D (the paper's system
// at zero drive): every contact carries the weight above it, so its Hertz
// overlap is xi_k = (W_k / rho_k)^(2/3), W_k = (N - k) m g, with
// rho_k = 2 Y sqrt(R_eff) / (3 (1 - nu^2)) for the grain pairs (R_eff = R/2) and
// (4/3) E* sqrt(R) with E* = Y / (2 (1 - nu^2)) for the steel plate (R_eff = R).
//
// Two checks: (1) dropped from just-touching grains and settled by a strong
// dissipation, the column reaches those overlaps (the statics do not depend on
// A_d); (2) started at the analytic equilibrium it stays there at rest.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

#include "shakedem/experiment/column/column.hpp"

namespace {

using shakedem::ColumnSpec;
using shakedem::Simulation;
using shakedem::SimulationOptions;

constexpr double kRadius = 12.5e-3;
constexpr double kYoung = 210e9;
constexpr double kPoisson = 0.29;
constexpr double kDensity = 7700.0;
constexpr double kG = 9.81;

double mass() { return 4.0 / 3.0 * std::numbers::pi * kRadius * kRadius * kRadius * kDensity; }

// Hertz prefactor of contact k (k = 0: plate), written from the paper's
// eq. (17) for two balls and from E* = Y / (2 (1 - nu^2)) for steel on steel.
double rho_of_contact(int k) {
  const double r_eff = k == 0 ? kRadius : 0.5 * kRadius;
  return 2.0 * kYoung * std::sqrt(r_eff) / (3.0 * (1.0 - kPoisson * kPoisson));
}

std::vector<double> expected_overlaps(int n) {
  std::vector<double> xi;
  for (int k = 0; k < n; ++k) xi.push_back(std::pow((n - k) * mass() * kG / rho_of_contact(k), 2.0 / 3.0));
  return xi;
}

// Contact stiffness dF/dxi = (3/2) rho sqrt(xi) at the equilibrium overlaps.
std::vector<double> stiffnesses(int n) {
  const std::vector<double> xi = expected_overlaps(n);
  std::vector<double> k(xi.size());
  for (int j = 0; j < n; ++j) k[static_cast<std::size_t>(j)] = 1.5 * rho_of_contact(j) * std::sqrt(xi[j]);
  return k;
}

// Lowest angular frequency [rad/s] of the linearized chain (plate fixed,
// springs k_j between grain j-1 and j): inverse iteration on the tridiagonal
// stiffness matrix, K_ii = k_i + k_(i+1), K_i,i+1 = -k_(i+1).
double lowest_mode(int n) {
  const std::vector<double> k = stiffnesses(n);
  const auto kk = [&](int j) { return j < n ? k[static_cast<std::size_t>(j)] : 0.0; };
  std::vector<double> x(static_cast<std::size_t>(n), 1.0), y(x.size()), c(x.size());
  double lambda = 0.0;
  for (int it = 0; it < 200; ++it) {
    // Solve K y = x (Thomas algorithm).
    std::vector<double> d(x.size()), b(x.size());
    for (int i = 0; i < n; ++i) {
      const double diag = kk(i) + kk(i + 1), off = -kk(i + 1);
      const double lower = i > 0 ? -kk(i) : 0.0;
      const double denom = diag - (i > 0 ? lower * c[static_cast<std::size_t>(i - 1)] : 0.0);
      c[static_cast<std::size_t>(i)] = off / denom;
      d[static_cast<std::size_t>(i)] =
          (x[static_cast<std::size_t>(i)] - (i > 0 ? lower * d[static_cast<std::size_t>(i - 1)] : 0.0)) / denom;
    }
    for (int i = n - 1; i >= 0; --i)
      y[static_cast<std::size_t>(i)] =
          d[static_cast<std::size_t>(i)] - (i < n - 1 ? c[static_cast<std::size_t>(i)] * y[static_cast<std::size_t>(i + 1)] : 0.0);
    double xy = 0.0, yy = 0.0;
    for (int i = 0; i < n; ++i) {
      xy += x[static_cast<std::size_t>(i)] * y[static_cast<std::size_t>(i)];
      yy += y[static_cast<std::size_t>(i)] * y[static_cast<std::size_t>(i)];
    }
    lambda = xy / yy;  // Rayleigh quotient estimate of the lowest eigenvalue of K
    for (int i = 0; i < n; ++i) x[static_cast<std::size_t>(i)] = y[static_cast<std::size_t>(i)] / std::sqrt(yy);
  }
  return std::sqrt(lambda / mass());
}

struct Column {
  SimulationOptions opt;
  ColumnSpec spec;
};

Column column_setup(int n, double dissipation_s) {
  Column c;
  c.opt.dt_s = 1e-6;  // the paper's step
  // Grains dropped from touching reach ~sqrt(2 g xi) ~ 5e-3 m/s: 0.05 m/s bounds
  // the impact speeds, for the engine's contact- and damping-time checks.
  c.opt.typical_speed_m_s = 0.05;
  c.opt.gravity_m_s2 = kG;
  c.opt.contact.dissipation_s = dissipation_s;
  c.spec.balls = n;
  c.spec.radius_m = kRadius;
  c.spec.material.young_pa = kYoung;
  c.spec.material.poisson = kPoisson;
  c.spec.material.density_kg_m3 = kDensity;
  c.spec.tube = true;  // the side walls stay clear of a centred column (0.1 mm gap)
  return c;
}

// Overlap of contact k now (k = 0: plate - grain 0).
double contact_overlap(const Simulation<2>& sim, int k) {
  return k == 0 ? sim.wall_overlap(0, 0) : sim.overlap(static_cast<std::size_t>(k - 1), static_cast<std::size_t>(k));
}

double worst_relative_error(const Simulation<2>& sim, const std::vector<double>& xi) {
  double worst = 0.0;
  for (int k = 0; k < static_cast<int>(xi.size()); ++k)
    worst = std::max(worst, std::abs(contact_overlap(sim, k) / xi[static_cast<std::size_t>(k)] - 1.0));
  return worst;
}

double max_speed(const Simulation<2>& sim) {
  double v = 0.0;
  for (double c : sim.state().vel) v = std::max(v, std::abs(c));
  return v;
}

TEST(Column, AnalyticOverlapsMatchLibrary) {
  // column_equilibrium_overlaps() against the formula written here (both are
  // closed forms: agreement to rounding, 1e-12).
  for (int n : {2, 20}) {
    const Column c = column_setup(n, 1e-4);
    const std::vector<double> lib = shakedem::column_equilibrium_overlaps(c.spec, kG);
    const std::vector<double> mine = expected_overlaps(n);
    ASSERT_EQ(lib.size(), mine.size());
    for (std::size_t k = 0; k < lib.size(); ++k) EXPECT_NEAR(lib[k], mine[k], 1e-12 * mine[k]) << "contact " << k;
  }
}

// A dropped column settles to the analytic overlaps. A_d = 1e-4 s: the
// statics do not depend on A_d; it only sets the decay. The damping term is
// proportional to the stiffness (dF/dxi' = rho A_d sqrt(xi) = (2/3) A_d k), so
// the linearized column has modal damping ratio zeta_n = A_d w_n / 3 and decay
// rate sigma_n = A_d w_n^2 / 3, slowest for the lowest mode w_1. Settling time:
// the dropped column starts with overlap errors of order 1 (relative), which
// must fall to 1e-8, i.e. ln(1e8) / sigma_1, plus 50 % for the nonlinear drop
// (softer contacts at small overlap). The step is safe for the damping: the
// fastest mode has damping rate (2/3) A_d w_max^2 with w_max^2 <= 4 max k / m,
// giving rate * dt <= 0.08, inside Gear-5's stability limit 0.30.
void settle_and_check(int n) {
  Column c = column_setup(n, 1e-4);
  Simulation<2> sim(c.opt);
  build_column(sim, c.spec, {});  // overlaps empty: grains just touch (zero overlap)
  sim.initialize();
  const double w1 = lowest_mode(n);
  const double sigma1 = c.opt.contact.dissipation_s * w1 * w1 / 3.0;
  const double settle_s = 1.5 * std::log(1e8) / sigma1;
  const std::vector<double> xi = expected_overlaps(n);
  const std::vector<double> k = stiffnesses(n);
  const double k_max = *std::max_element(k.begin(), k.end());
  ASSERT_LT(2.0 / 3.0 * c.opt.contact.dissipation_s * 4.0 * k_max / mass() * c.opt.dt_s, 0.1);

  sim.run(static_cast<std::int64_t>(settle_s / c.opt.dt_s));
  const double worst = worst_relative_error(sim, xi);
  std::printf("column N = %d: lowest mode %.4g rad/s, settle %.3g s, worst relative overlap error %.3g, max |v| %.3g m/s\n",
              n, w1, settle_s, worst, max_speed(sim));
  // The tolerance: relative 1e-4 (the residual transient is 1e-8 by
  // construction; the rounding floor is ~1e-9: positions ~0.5 m carry 1e-16
  // relative, i.e. 5e-17 m against overlaps >= 1.4e-7 m).
  for (int k = 0; k < n; ++k)
    EXPECT_NEAR(contact_overlap(sim, k), xi[static_cast<std::size_t>(k)], 1e-4 * xi[static_cast<std::size_t>(k)])
        << "N = " << n << ", contact " << k << " (0 = plate)";
  // Side walls untouched, grains centred.
  for (std::size_t i = 0; i < sim.size(); ++i) EXPECT_EQ(sim.state().pos[i], 0.0);
}

TEST(Column, DroppedTwoBallColumnSettlesToHertzOverlaps) { settle_and_check(2); }
TEST(Column, DroppedTwentyBallColumnSettlesToHertzOverlaps) { settle_and_check(20); }

// Started at the analytic equilibrium (build_column with the overlaps) the
// column must stay at rest. The only disturbances are rounding: overlaps are
// differences of positions ~0.5 m, off by ~1e-16 x 0.5 m, a relative force
// imbalance ~1e-9. Tolerances: overlaps within 1e-6 (relative), and speeds
// below 1e-6 of w_top xi_top (the velocity amplitude of an oscillation of the
// top contact with amplitude equal to its overlap, ~1e-3 m/s).
TEST(Column, StartedAtEquilibriumStaysAtRest) {
  for (int n : {2, 20}) {
    Column c = column_setup(n, 3e-6);  // default dissipation: rest must not rely on damping
    Simulation<2> sim(c.opt);
    const std::vector<double> xi = expected_overlaps(n);
    build_column(sim, c.spec, shakedem::column_equilibrium_overlaps(c.spec, kG));
    sim.initialize();
    const double k_top = stiffnesses(n).back();
    const double v_scale = std::sqrt(k_top / mass()) * xi.back();
    double worst = 0.0, vmax = 0.0;
    sim.run(50000, [&](const Simulation<2>& s) {  // 0.05 s, ~100 periods of the fastest mode
      if (s.step_count() % 100 == 0) {
        worst = std::max(worst, worst_relative_error(s, xi));
        vmax = std::max(vmax, max_speed(s));
      }
      return true;
    });
    std::printf("column N = %d at equilibrium: worst relative overlap error %.3g, max |v| %.3g m/s (scale %.3g m/s)\n", n,
                worst, vmax, v_scale);
    EXPECT_LT(worst, 1e-6) << "N = " << n;
    EXPECT_LT(vmax, 1e-6 * v_scale) << "N = " << n;
  }
}

}  // namespace
