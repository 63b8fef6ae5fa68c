// Normal contact force laws. Each is a pure function of the pair coefficients,
// the overlap xi [m] and its rate dxi/dt [m/s] (positive while the grains
// approach), returning the magnitude F_n [N] of the repulsion (positive pushes
// the grains apart). A thin struct holds the validated parameters.
//
// Keywords (model/model.hpp registers them): hertz_brilliantov, linear_dashpot.
#pragma once

#include <algorithm>
#include <cmath>
#include <numbers>

#include "shakedem/base/error.hpp"

namespace shakedem {

// What a normal law may need about one contact, computed by the caller.
struct PairCoefficients {
  double rho;    // Hertz prefactor (4/3) E* sqrt(R_eff) [N / m^(3/2)]
  double m_eff;  // effective mass m_i m_j / (m_i + m_j) [kg]; m_i for a wall
};

// Viscoelastic Hertz law of Brilliantov, Spahn, Hertzsch & Poschel,
// Phys. Rev. E 53, 5382 (1996); the paper's eq. (18):
//   F_n = rho (xi^(3/2) + A_d sqrt(xi) dxi/dt)
// A_d [s] is the dissipative constant in the 1996 convention (later papers,
// e.g. Schwager & Poschel 1998, write (3/2) A for the same term).
// clamp_attractive: at the end of a collision the damping term exceeds the
// elastic one and the raw law pulls; clamped (default) F_n = max(F_n, 0).
inline double hertz_brilliantov_force(double rho, double dissipation_s, double xi, double xi_rate,
                                      bool clamp_attractive) {
  const double sq = std::sqrt(xi);
  const double f = rho * sq * (xi + dissipation_s * xi_rate);  // xi^(3/2) as xi * sqrt(xi)
  return clamp_attractive ? std::max(f, 0.0) : f;
}

struct HertzBrilliantov {
  static constexpr const char* keyword = "hertz_brilliantov";
  double dissipation_s = 3e-6;  // A_d [s]
  bool clamp_attractive = true;

  void validate() const { require_non_negative("contact.dissipation_s", dissipation_s, "s"); }
  double force(const PairCoefficients& p, double xi, double xi_rate) const {
    return hertz_brilliantov_force(p.rho, dissipation_s, xi, xi_rate, clamp_attractive);
  }
  // Elastic energy stored in the contact: (2/5) rho xi^(5/2) [J].
  double elastic_energy(const PairCoefficients& p, double xi) const { return 0.4 * p.rho * xi * xi * std::sqrt(xi); }
  // Elastic stiffness dF/dxi = (3/2) rho sqrt(xi) [N/m] at overlap xi (sets k_t of cundall_strack).
  double stiffness(const PairCoefficients& p, double xi) const { return 1.5 * p.rho * std::sqrt(xi); }
};

// Linear spring-dashpot (Cundall & Strack 1979):
//   F_n = k xi + eta dxi/dt,  eta = 2 zeta sqrt(m_eff k),  zeta = -ln e / sqrt(pi^2 + ln^2 e)
// which gives (unclamped) the restitution e at every impact speed and the
// contact time pi / sqrt(k/m_eff - (eta / (2 m_eff))^2).
inline double linear_dashpot_damping_ratio(double restitution) {
  const double l = std::log(restitution);
  return -l / std::sqrt(std::numbers::pi * std::numbers::pi + l * l);
}

inline double linear_dashpot_force(double stiffness_n_m, double zeta, double m_eff, double xi, double xi_rate,
                                   bool clamp_attractive) {
  const double eta = 2.0 * zeta * std::sqrt(m_eff * stiffness_n_m);
  const double f = stiffness_n_m * xi + eta * xi_rate;
  return clamp_attractive ? std::max(f, 0.0) : f;
}

struct LinearDashpot {
  static constexpr const char* keyword = "linear_dashpot";
  double stiffness_n_m = 1e7;  // k [N/m]
  double restitution = 0.9;    // e [-] in (0, 1]
  bool clamp_attractive = true;
  double zeta = linear_dashpot_damping_ratio(0.9);  // derived, set by validate()

  void validate() {
    require_positive("contact.stiffness_n_m", stiffness_n_m, "N/m");
    if (!(restitution > 0.0 && restitution <= 1.0))
      parameter_fail("contact.restitution", restitution, "", "must be in (0, 1]");
    zeta = linear_dashpot_damping_ratio(restitution);
  }
  double force(const PairCoefficients& p, double xi, double xi_rate) const {
    return linear_dashpot_force(stiffness_n_m, zeta, p.m_eff, xi, xi_rate, clamp_attractive);
  }
  double elastic_energy(const PairCoefficients&, double xi) const { return 0.5 * stiffness_n_m * xi * xi; }
  double stiffness(const PairCoefficients&, double) const { return stiffness_n_m; }  // k [N/m]
};

}  // namespace shakedem
