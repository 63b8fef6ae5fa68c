#include "shakedem/model/restitution_theory.hpp"

#include <algorithm>
#include <cmath>

#include "shakedem/base/error.hpp"

namespace shakedem {

HertzScales hertz_scales(double rho, double m_eff, double v) {
  const double x0 = std::pow(m_eff * v * v / rho, 0.4);
  return {x0, x0 / v};
}

double viscoelastic_damping_parameter(double A_d, double rho, double m_eff, double v) {
  return A_d * std::pow(rho / m_eff, 0.4) * std::pow(v, 0.2);
}

static double beta_fn(double p, double q) { return std::tgamma(p) * std::tgamma(q) / std::tgamma(p + q); }

// Substituting u = (4/5) x^(5/2) in the elastic energy integral x'^2 = 1 - (4/5) x^(5/2).
double elastic_contact_time_scaled() { return 2.0 * 0.4 * std::pow(1.25, 0.4) * beta_fn(0.4, 0.5); }
double elastic_max_overlap_scaled() { return std::pow(1.25, 0.4); }
// Energy lost to first order: a * 2 * integral sqrt(x) x' dx over the elastic path.
double restitution_first_order_coefficient() { return 2.0 * 0.4 * std::pow(1.25, 0.6) * beta_fn(0.6, 1.5); }

CollisionOutcome viscoelastic_collision(double a, bool clamp) {
  // Step: 1e-5 of the scaled contact time keeps the RK4 error (limited by the
  // sqrt(x) singularity at the ends) far below 1e-6 in epsilon.
  const double h = 1e-5;
  auto accel = [a, clamp](double x, double p) {
    const double f = std::sqrt(std::max(x, 0.0)) * (x + a * p);
    return -(clamp ? std::max(f, 0.0) : f);
  };
  // End event: clamped, the force (sign of x + a p) reaches zero; unclamped, x reaches zero.
  auto event = [a, clamp](double x, double p) { return clamp ? x + a * p : x; };
  double x = 0.0, p = 1.0, t = 0.0, xmax = 0.0;
  // An elastic contact lasts 3.2 t0; a clamped damped one less. Unclamped, a
  // strong dashpot can hold the grains together for ever: give up at 100 t0.
  for (long step = 0; step * h < 100.0; ++step) {
    const double k1x = p, k1p = accel(x, p);
    const double k2x = p + 0.5 * h * k1p, k2p = accel(x + 0.5 * h * k1x, p + 0.5 * h * k1p);
    const double k3x = p + 0.5 * h * k2p, k3p = accel(x + 0.5 * h * k2x, p + 0.5 * h * k2p);
    const double k4x = p + h * k3p, k4p = accel(x + h * k3x, p + h * k3p);
    const double xn = x + h / 6.0 * (k1x + 2 * k2x + 2 * k3x + k4x);
    const double pn = p + h / 6.0 * (k1p + 2 * k2p + 2 * k3p + k4p);
    if (!std::isfinite(xn) || !std::isfinite(pn))
      throw ParameterError(fmt::format("dissipation: the collision theory's integration diverges at the scaled "
                                       "damping a = {:g} (the step h = 1e-5 t0 is too long for it)",
                                       a));
    xmax = std::max(xmax, xn);
    const double g0 = event(x, p), g1 = event(xn, pn);
    if (step > 0 && g1 <= 0.0 && g0 > 0.0) {
      const double s = g0 / (g0 - g1);  // linear interpolation inside the step
      return {-(p + s * (pn - p)), t + s * h, xmax};
    }
    x = xn;
    p = pn;
    t += h;
  }
  throw ParameterError(fmt::format(
      "dissipation: the grains do not separate within 100 t0 (scaled damping a = {:g}, {}): the attractive "
      "dashpot force of the unclamped law holds them together; use clamp_attractive or a smaller A_d",
      a, clamp ? "clamped" : "unclamped"));
}

CollisionOutcome hertz_brilliantov_collision(double rho, double m_eff, double A_d, double v, bool clamp) {
  const HertzScales sc = hertz_scales(rho, m_eff, v);
  CollisionOutcome c = viscoelastic_collision(viscoelastic_damping_parameter(A_d, rho, m_eff, v), clamp);
  return {c.restitution, c.contact_time * sc.time_s, c.max_overlap * sc.length_m};
}

double dissipation_for_restitution(double e, double rho, double m_eff, double v, bool clamp) {
  if (!(e > 0.0 && e <= 1.0)) parameter_fail("restitution", e, "", "must be in (0, 1]");
  require_positive("speed_m_s", v, "m/s");
  if (e == 1.0) return 0.0;
  double lo = 0.0, hi = 1.0;
  while (viscoelastic_collision(hi, clamp).restitution > e) {
    hi *= 2.0;
    if (hi > 1e3) parameter_fail("restitution", e, "", "is too small for the viscoelastic law to reach");
  }
  for (int it = 0; it < 60 && hi - lo > 1e-12 * hi; ++it) {
    const double mid = 0.5 * (lo + hi);
    (viscoelastic_collision(mid, clamp).restitution > e ? lo : hi) = mid;
  }
  const double a = 0.5 * (lo + hi);
  return a / (std::pow(rho / m_eff, 0.4) * std::pow(v, 0.2));
}

}  // namespace shakedem
