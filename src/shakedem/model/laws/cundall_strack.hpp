// The tangential law cundall_strack: a tangential spring and dashpot capped by Coulomb (Cundall & Strack 1979).
// Registered in model/model.cpp (one row).
#pragma once

#include <algorithm>
#include <cmath>

#include "shakedem/base/error.hpp"
#include "shakedem/base/vec.hpp"
#include "shakedem/model/contact_spec.hpp"

namespace shakedem {

// Cundall & Strack, Geotechnique 29, 47 (1979): a tangential spring with a
// viscous dashpot, capped by Coulomb; static friction, which Haff-Werner lacks.
// xi_t [m] is the contact's tangential displacement (of the grain relative to
// its partner), kept from step to step while the contact lasts, 0 at its start:
//   1. xi_t is turned into the current tangent plane, xi_t - (xi_t . n) n,
//      rescaled to its old length (the contact pair rotates as a whole);
//   2. xi_t += v_t dt;
//   3. F_t = -k_t xi_t - gamma_t v_t;
//   4. sliding, |F_t| > mu F_n: F_t = mu F_n F_t / |F_t|, and the spring is
//      reset to the cap, xi_t = -(F_t + gamma_t v_t) / k_t (Luding, Granular
//      Matter 10, 235 (2008), sec. 2.2.3; LAMMPS' linear_history does the same).
// k_t [N/m] = kappa k_n(xi), k_n = dF_n/dxi the normal law's elastic
// stiffness. n [-] unit normal, v_t [m/s] tangential velocity, dt [s] the
// step (0: evaluate without advancing the displacement).
// Written as selections, not branches: each case's value is computed and
// the case picks it (the same numbers as the branches; the pair loop can then
// run several contacts in the lanes of one vector, engine/loops/pair_kernel.hpp).
template <int D>
[[gnu::always_inline]] inline Vec<D> pick(bool c, const Vec<D>& a, const Vec<D>& b) {
  Vec<D> r;
  for (int k = 0; k < D; ++k) r[k] = c ? a[k] : b[k];
  return r;
}

template <int D>
[[gnu::always_inline]] inline Vec<D> cundall_strack_force(double kt, double gamma_t, double mu, const Vec<D>& n,
                                                          const Vec<D>& vt, double fn_clamped, double dt,
                                                          Vec<D>& xi_t) {
  const double old_len2 = dot(xi_t, xi_t);
  const Vec<D> p = xi_t - n * dot(xi_t, n);
  const double new_len2 = dot(p, p);
  const Vec<D> turned = pick(new_len2 > 0.0, p * std::sqrt(old_len2 / new_len2), Vec<D>{});
  xi_t = pick(old_len2 > 0.0, turned, xi_t);
  xi_t += vt * dt;
  xi_t = pick(kt > 0.0, xi_t, Vec<D>{});  // no spring (a contact at exactly zero overlap)
  const Vec<D> ft = xi_t * (-kt) - vt * gamma_t;
  const double f2 = dot(ft, ft), cap = mu * fn_clamped;
  const bool slides = f2 > cap * cap;
  const Vec<D> capped = ft * (cap / std::sqrt(f2));
  const Vec<D> reset = pick(kt > 0.0, (capped + vt * gamma_t) * (-1.0 / kt), Vec<D>{});
  xi_t = pick(slides, reset, xi_t);
  return pick(slides, capped, ft);
}

struct CundallStrack {
  static constexpr const char* keyword = "cundall_strack";
  static constexpr bool kHistory = true;
  // The largest kappa: with it a sphere's tangential oscillation (which turns
  // it too: effective mass 2/7 m for a solid sphere) is exactly as fast as its
  // normal one, so the time-step check on the normal contact time covers it.
  static constexpr double kMaxStiffnessRatio = 2.0 / 7.0;
  double stiffness_ratio = kMaxStiffnessRatio;  // kappa = k_t / k_n [-]
  double gamma_t_kg_s = 0.3;                    // gamma_t [kg/s]
  double friction = 0.5;                        // mu [-]
  static constexpr LawParam kParams[] = {
      kFrictionParam,
      kTangentialDampingParam,
      {"tangential_stiffness_ratio", "", &ContactSpec::tangential_stiffness_ratio, nullptr,
       "cundall_strack: k_t / k_n, in (0, 2/7]"},
  };

  void validate() const {
    if (!(stiffness_ratio > 0.0 && stiffness_ratio <= kMaxStiffnessRatio))
      parameter_fail("contact.tangential_stiffness_ratio", stiffness_ratio, "",
                     "must be in (0, 2/7 = 0.2857]: above 2/7 a sphere's tangential oscillation is faster than "
                     "its normal one, which the time-step check does not cover");
    require_non_negative("contact.tangential_damping_kg_s", gamma_t_kg_s, "kg/s");
    require_non_negative("contact.friction", friction, "");
  }
  // kn: the normal law's stiffness at this overlap [N/m]; xi_t updated.
  template <int D>
  [[gnu::always_inline]] Vec<D> force(const Vec<D>& vt, double fn_clamped, const Vec<D>& n, double kn, double dt,
                                      Vec<D>& xi_t) const {
    return cundall_strack_force<D>(stiffness_ratio * kn, gamma_t_kg_s, friction, n, vt, fn_clamped, dt, xi_t);
  }
};

}  // namespace shakedem
