// The normal law hertz_brilliantov: viscoelastic Hertz (Brilliantov et al. 1996).
// Registered in model/model.cpp (one row).
#pragma once

#include <algorithm>
#include <cmath>
#include <numbers>

#include "shakedem/base/error.hpp"
#include "shakedem/model/contact_spec.hpp"
#include "shakedem/model/restitution_theory.hpp"

namespace shakedem {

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

  static constexpr LawParam kParams[] = {
      {"dissipation_s", "s", &ContactSpec::dissipation_s, nullptr, "hertz_brilliantov: A_d"},
      kRestitutionParam,
      {"restitution_speed_m_s", "m/s", nullptr, nullptr, "hertz_brilliantov: reference impact speed of restitution"},
      kClampParam,
  };
  void validate() const { require_non_negative("contact.dissipation_s", dissipation_s, "s"); }
  double force(const PairCoefficients& p, double xi, double xi_rate) const {
    return hertz_brilliantov_force(p.rho, dissipation_s, xi, xi_rate, clamp_attractive);
  }
  // The same without the clamp, on plain numbers (rho [N/m^(3/2)], m_eff [kg]):
  // the chain kernel applies the clamp once for all pairs, in a SIMD loop [N].
  double unclamped_force(double rho, double, double xi, double xi_rate) const {
    return hertz_brilliantov_force(rho, dissipation_s, xi, xi_rate, false);
  }
  // Elastic energy stored in the contact: (2/5) rho xi^(5/2) [J].
  double elastic_energy(const PairCoefficients& p, double xi) const { return 0.4 * p.rho * xi * xi * std::sqrt(xi); }
  // Elastic stiffness dF/dxi = (3/2) rho sqrt(xi) [N/m] at overlap xi (sets k_t of cundall_strack).
  double stiffness(const PairCoefficients& p, double xi) const { return 1.5 * p.rho * std::sqrt(xi); }

  // --- traits: the time scales and restitution of an impact at speed v [m/s]
  // Elastic Hertz contact time t_c = 3.2147 (m_eff / rho)^(2/5) v^(-1/5) [s]
  // (model/restitution_theory.hpp, hertz_scales).
  double contact_time(const PairCoefficients& p, double v) const {
    return elastic_contact_time_scaled() * hertz_scales(p.rho, p.m_eff, v).time_s;
  }
  // m_eff / c with the damping coefficient c = rho A_d sqrt(xi_max) at the
  // largest overlap of an elastic impact, xi_max = (5/4)^(2/5) x0 [s]; an
  // explicit step much longer than it is unstable. INFINITY without damping.
  double damping_time(const PairCoefficients& p, double v) const {
    const double xi_max = elastic_max_overlap_scaled() * hertz_scales(p.rho, p.m_eff, v).length_m;
    const double c = p.rho * dissipation_s * std::sqrt(xi_max);
    return c > 0.0 ? p.m_eff / c : INFINITY;
  }
  // Restitution of the impact from the theory (Schwager & Poeschel 1998; the
  // integration of model/restitution_theory.cpp).
  double restitution_of(const PairCoefficients& p, double v) const {
    return hertz_brilliantov_collision(p.rho, p.m_eff, dissipation_s, v, clamp_attractive).restitution;
  }
};

}  // namespace shakedem
