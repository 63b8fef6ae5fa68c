// The temperature of a dilute granular gas of discs (2D) in a box on a floor
// vibrating as s(t) = A cos(w t), from its energy balance: shakedem's own
// calculation (docs/model.md, section 18.6), the reference its driven gas is
// tested against. Its scaling, T proportional to (A w)^2 and to 1 / (1 - e),
// is the dilute limit of kinetic theories of vibrated gases (e.g. Kumaran,
// J. Fluid Mech. 364, 163 (1998), not read here: the numbers below are derived,
// not quoted).
//
// Assumptions: the velocities are Maxwellian with one temperature theta =
// <v_x^2> = <v_z^2> [m^2/s^2] everywhere (weak dissipation); A is small
// against the scale height h = theta / g, so the floor's hits come at uniform
// phases, weighted by the speed of approach; restitution e constant, the same
// against the grains and the walls (linear_dashpot), no friction.
// - The floor. A grain coming down at v meets the floor, moving up at
//   u = -A w sin(phi), at the rate (v + u)_+ and leaves at v' = e (v + u) + u.
//   Over the half-Maxwellian f(v) = exp(-v^2 / (2 theta)) / sqrt(2 pi theta)
//   and the phase, the mean momentum and energy given per unit of arrivals are
//     I_p = <(v + u)_+ (v' + v)>,  I_E = <(v + u)_+ (v'^2 - v^2) / 2>;
//   the time-averaged force on the floor is the gas's weight N m g, so the
//   floor gives the power P = N m g I_E / I_p [W] (no density needed).
// - Between the grains, the collision rate per area in 2D is n^2 d chi
//   sqrt(pi theta) and each loses (1 - e^2) m theta on average: the loss per
//   area is sqrt(pi) (1 - e^2) chi n^2 d m theta^(3/2) [W/m^2] (Haff's, in 2D).
// - Each side wall is hit at n_w sqrt(theta / (2 pi)) per unit height, each hit
//   losing (1 - e^2) m theta; the momentum the hits carry is the pressure,
//   n_w (1 + e) m theta / 2 = p, and int p dz over the height is the weight's
//   moment m g (N / W) zbar.
// - The density: hydrostatic, dp/dz = -n m g, with the Enskog pressure of
//   inelastic discs p = n m theta (1 + (1 + e) nu chi(nu)) (Jenkins & Richman,
//   Phys. Fluids 28, 3485 (1985)), nu = n pi R^2 the area fraction of the
//   centres' density, chi(nu) = (1 - 7 nu / 16) / (1 - nu)^2 (Henderson, Mol.
//   Phys. 30, 971 (1975)); z counts from the centres' lowest height R.
// theta solves P(theta) = the grains' loss + the walls' loss (bisection).
#pragma once

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "shakedem/base/error.hpp"

namespace shakedem {

struct DrivenGasSpec {
  int grains = 20;           // N
  double width_m = 0.04;     // W: the box's width [m]
  double radius_m = 1e-3;    // R: the discs' radius (one size) [m]
  double restitution = 0.95; // e, grains and walls [-]
  double amplitude_m = 5e-4; // A [m]
  double omega_rad_s = 628;  // w [rad/s]
  double gravity_m_s2 = 9.81;
};

struct DrivenGasTheory {
  double temperature_m2_s2 = NAN;  // theta [m^2/s^2]
  double scale_height_m = NAN;     // theta / g [m]
  double floor_packing = NAN;      // nu at the floor (the centres' lowest height) [-]
  double mean_height_m = NAN;      // the centres' mean height above R [m]
  // At theta: the floor's power and the grains' and the walls' losses per kg of gas [W/kg]
  double floor_power_w_kg = NAN, grain_loss_w_kg = NAN, wall_loss_w_kg = NAN;
};

// Henderson's contact value of the pair correlation of hard discs at area fraction nu [-].
inline double disc_contact_value(double nu) { return (1.0 - 7.0 * nu / 16.0) / ((1.0 - nu) * (1.0 - nu)); }

// The floor's momentum and energy given per unit of arrivals, I_p [m^2/s^2] and I_E [m^3/s^3]
// (header), at temperature theta [m^2/s^2] for a floor speed amplitude U = A w [m/s].
struct FloorMoments {
  double momentum = 0, energy = 0;
};
inline FloorMoments floor_moments(double theta, double restitution, double speed_amplitude) {
  constexpr int kPhases = 256, kSpeeds = 1024;  // Simpson over v in [0, 12 sqrt(theta)]
  const double s = std::sqrt(theta), vmax = 12.0 * s, dv = vmax / kSpeeds;
  std::vector<double> u(kPhases);
  for (int j = 0; j < kPhases; ++j)
    u[static_cast<std::size_t>(j)] = -speed_amplitude * std::sin(2.0 * std::numbers::pi * (j + 0.5) / kPhases);
  FloorMoments m;
  for (int i = 0; i <= kSpeeds; ++i) {
    const double v = i * dv;
    const double weight = (i == 0 || i == kSpeeds ? 1.0 : i % 2 ? 4.0 : 2.0) * dv / 3.0 *
                          std::exp(-0.5 * v * v / theta) / std::sqrt(2.0 * std::numbers::pi * theta) / kPhases;
    for (const double uj : u) {
      const double w = v + uj;
      if (!(w > 0.0)) continue;
      const double out = restitution * w + uj;
      m.momentum += weight * w * (out + v);
      m.energy += weight * w * 0.5 * (out * out - v * v);
    }
  }
  return m;
}

// The hydrostatic Enskog profile at scale height h [m] holding `column` = N pi R^2 / W [m]
// of area fraction per unit width: nu at the floor, the mean height int nu z dz / column [m]
// and int chi nu^2 dz [m].
struct GasProfile {
  double floor_packing = 0, mean_height_m = 0, loss_integral_m = 0;
};
inline GasProfile gas_profile(double scale_height_m, double column_m, double restitution) {
  // d Pi(nu) / dz = -nu / h, Pi(nu) = nu (1 + (1 + e) nu chi(nu)), so nu' = -nu / (h Pi'(nu)) with
  // Pi' = 1 + (1 + e)(2 nu chi + nu^2 chi'), chi' = (25 / 16 - 7 nu / 16) / (1 - nu)^3.
  const double c = 1.0 + restitution;
  const auto pressure = [&](double x) { return x * (1.0 + c * x * disc_contact_value(x)); };
  const auto rate = [&](double nu) {
    const double chi_prime = (25.0 / 16.0 - 7.0 * nu / 16.0) / std::pow(1.0 - nu, 3);
    return -nu / (scale_height_m * (1.0 + c * (2.0 * nu * disc_contact_value(nu) + nu * nu * chi_prime)));
  };
  // Integrated from the floor up, h Pi(nu0) = int nu dz = column: nu0 by bisection on Pi.
  double lo = 0, hi = 0.8;
  for (int it = 0; it < 60; ++it) {
    const double mid = 0.5 * (lo + hi);
    (scale_height_m * pressure(mid) < column_m ? lo : hi) = mid;
  }
  const double nu0 = 0.5 * (lo + hi);
  // RK4 from nu0 up to 40 h; the trapezoids of int nu dz, int nu z dz and int chi nu^2 dz.
  constexpr int kSteps = 4000;
  const double dz = 40.0 * scale_height_m / kSteps;
  double nu = nu0, m0 = 0, m1 = 0, q = 0;
  for (int k = 0; k < kSteps; ++k) {
    const double z = k * dz;
    const double k1 = rate(nu), k2 = rate(nu + 0.5 * dz * k1), k3 = rate(nu + 0.5 * dz * k2), k4 = rate(nu + dz * k3);
    const double next = std::max(0.0, nu + dz * (k1 + 2 * k2 + 2 * k3 + k4) / 6.0);
    m0 += 0.5 * dz * (nu + next);
    m1 += 0.5 * dz * (nu * z + next * (z + dz));
    q += 0.5 * dz * (disc_contact_value(nu) * nu * nu + disc_contact_value(next) * next * next);
    nu = next;
  }
  return GasProfile{nu0, m1 / m0, q};
}

// theta of the gas of `s` (header), with the balance's terms at theta.
inline DrivenGasTheory driven_gas_temperature(const DrivenGasSpec& s) {
  if (!(s.grains > 0 && s.width_m > 2 * s.radius_m && s.radius_m > 0 && s.restitution > 0 && s.restitution < 1 &&
        s.amplitude_m > 0 && s.omega_rad_s > 0 && s.gravity_m_s2 > 0))
    throw ParameterError(fmt::format("driven gas: N = {}, W = {:g} m, R = {:g} m, e = {:g}, A = {:g} m, w = {:g} rad/s, "
                                     "g = {:g} m/s^2: needs N > 0, W > 2 R > 0, 0 < e < 1 and A, w, g > 0",
                                     s.grains, s.width_m, s.radius_m, s.restitution, s.amplitude_m, s.omega_rad_s,
                                     s.gravity_m_s2));
  const double e = s.restitution, g = s.gravity_m_s2, n_per_w = s.grains / s.width_m;
  const double area = std::numbers::pi * s.radius_m * s.radius_m, d = 2.0 * s.radius_m;
  // Each term per unit of the gas's mass N m [W/kg]; the balance's residual at theta.
  const auto terms = [&](double theta, DrivenGasTheory& t) {
    const FloorMoments fm = floor_moments(theta, e, s.amplitude_m * s.omega_rad_s);
    const GasProfile prof = gas_profile(theta / g, n_per_w * area, e);
    t.temperature_m2_s2 = theta, t.scale_height_m = theta / g;
    t.floor_packing = prof.floor_packing, t.mean_height_m = prof.mean_height_m;
    t.floor_power_w_kg = g * fm.energy / fm.momentum;
    // W sqrt(pi) (1 - e^2) d m theta^(3/2) int chi n^2 dz / (N m), n = nu / (pi R^2)
    t.grain_loss_w_kg = std::sqrt(std::numbers::pi) * (1 - e * e) * d * std::pow(theta, 1.5) *
                        prof.loss_integral_m / (area * area * n_per_w);
    // 2 walls: sqrt(theta / (2 pi)) (1 - e^2) m theta int n_w dz, int n_w dz = 2 (N / W) zbar / ((1 + e) h), / (N m)
    t.wall_loss_w_kg = 2.0 * std::sqrt(theta / (2.0 * std::numbers::pi)) * (1 - e * e) * theta *
                       2.0 / (1.0 + e) * (prof.mean_height_m / (theta / g)) / s.width_m;
    return t.floor_power_w_kg - t.grain_loss_w_kg - t.wall_loss_w_kg;
  };
  // The floor's gain falls behind the losses as theta grows: bisect in log theta.
  const double u2 = std::pow(s.amplitude_m * s.omega_rad_s, 2);
  double lo = 1e-4 * u2, hi = 1e6 * u2;
  DrivenGasTheory t;
  for (int it = 0; it < 45; ++it) {
    const double mid = std::sqrt(lo * hi);
    (terms(mid, t) > 0 ? lo : hi) = mid;
  }
  terms(std::sqrt(lo * hi), t);
  return t;
}

}  // namespace shakedem
