// The tangential law haff_werner: viscous friction capped by Coulomb (Haff & Werner 1986).
// Registered in model/model.cpp (one row).
#pragma once

#include <algorithm>
#include <cmath>

#include "shakedem/base/error.hpp"
#include "shakedem/base/vec.hpp"
#include "shakedem/model/contact_spec.hpp"

namespace shakedem {

// Haff & Werner, Powder Technology 48, 239 (1986); the paper's eqs. (19)-(20):
//   F_t = -sign(v_t) min(gamma_t |v_t|, mu |F_n|)
// gamma_t [kg/s] viscous tangential damping, mu [-] Coulomb friction. No
// tangential spring: a contact at rest carries no static friction.
// The viscous branch is chosen by comparing squares (both sides >= 0), so the
// square root |v_t| is taken only when sliding.
template <int D>
inline Vec<D> haff_werner_force(double gamma_t, double mu, const Vec<D>& vt, double fn_clamped) {
  const double speed2 = dot(vt, vt);
  const double coulomb = mu * fn_clamped;
  if (gamma_t * gamma_t * speed2 <= coulomb * coulomb) return vt * (-gamma_t);  // also covers v_t = 0
  return vt * (-coulomb / std::sqrt(speed2));
}

struct HaffWerner {
  static constexpr const char* keyword = "haff_werner";
  static constexpr bool kHistory = false;
  double gamma_t_kg_s = 0.3;  // gamma_t [kg/s]
  double friction = 0.5;      // mu [-]
  static constexpr LawParam kParams[] = {
      kFrictionParam,
      kTangentialDampingParam,
  };

  void validate() const {
    require_non_negative("contact.tangential_damping_kg_s", gamma_t_kg_s, "kg/s");
    require_non_negative("contact.friction", friction, "");
  }
  template <int D>
  Vec<D> force(const Vec<D>& vt, double fn_clamped) const {
    return haff_werner_force<D>(gamma_t_kg_s, friction, vt, fn_clamped);
  }
};

}  // namespace shakedem
