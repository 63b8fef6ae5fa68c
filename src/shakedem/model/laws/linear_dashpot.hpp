// The normal law linear_dashpot: a linear spring and dashpot of constant restitution.
// Registered in model/model.cpp (one row).
#pragma once

#include <algorithm>
#include <cmath>
#include <numbers>

#include "shakedem/base/error.hpp"
#include "shakedem/model/contact_spec.hpp"
#include "shakedem/model/restitution_theory.hpp"

namespace shakedem {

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

  // Its restitution is the scenario's [contact] restitution (a row of its
  // own there, shared with hertz_brilliantov, whose row comes first in the
  // laws' union); here with the field it sets, so that what reads this law's
  // parameters (the settled-bed cache key) sees it.
  static constexpr LawParam kParams[] = {
      {kRestitutionParam.key, kRestitutionParam.unit, &ContactSpec::restitution, nullptr, kRestitutionParam.help},
      kClampParam,
      {"stiffness_n_m", "N/m", &ContactSpec::stiffness_n_m, nullptr, "linear_dashpot: k"},
  };
  void validate() {
    require_positive("contact.stiffness_n_m", stiffness_n_m, "N/m");
    if (!(restitution > 0.0 && restitution <= 1.0))
      parameter_fail("contact.restitution", restitution, "", "must be in (0, 1]");
    zeta = linear_dashpot_damping_ratio(restitution);
  }
  double force(const PairCoefficients& p, double xi, double xi_rate) const {
    return linear_dashpot_force(stiffness_n_m, zeta, p.m_eff, xi, xi_rate, clamp_attractive);
  }
  // The same without the clamp, on plain numbers (rho [N/m^(3/2)], m_eff [kg]):
  // the chain kernel applies the clamp once for all pairs, in a SIMD loop [N].
  double unclamped_force(double, double m_eff, double xi, double xi_rate) const {
    return linear_dashpot_force(stiffness_n_m, zeta, m_eff, xi, xi_rate, false);
  }
  double elastic_energy(const PairCoefficients&, double xi) const { return 0.5 * stiffness_n_m * xi * xi; }
  double stiffness(const PairCoefficients&, double) const { return stiffness_n_m; }  // k [N/m]

  // --- traits (closed forms, independent of the impact speed)
  // Contact time pi / (w0 sqrt(1 - zeta^2)), w0 = sqrt(k / m_eff) [s].
  double contact_time(const PairCoefficients& p, double) const {
    const double w0 = std::sqrt(stiffness_n_m / p.m_eff);
    return std::numbers::pi / (w0 * std::sqrt(1.0 - zeta * zeta));
  }
  // m_eff / eta, eta = 2 zeta sqrt(m_eff k) [s]; INFINITY without damping.
  double damping_time(const PairCoefficients& p, double) const {
    const double eta = 2.0 * zeta * std::sqrt(p.m_eff * stiffness_n_m);
    return eta > 0.0 ? p.m_eff / eta : INFINITY;
  }
  // e exactly (unclamped); the clamp raises it slightly.
  double restitution_of(const PairCoefficients&, double) const { return restitution; }
};

}  // namespace shakedem
