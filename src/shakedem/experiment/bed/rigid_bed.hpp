// The rigid bed: a completely inelastic rigid body on a floor vibrating as
// s(t) = A cos(w t), the reference the bed's onset of surface fluidization is
// judged against (docs/model.md section 16.5, tests/physics_bed_test.cpp).
//
// A bed whose lowest elastic mode is far above the drive frequency moves with
// the floor as one body. It leaves the floor when the floor's downward
// acceleration exceeds g, s'' = -A w^2 cos(w t) < -g, i.e. at the phase
// phi0 = -arccos(1 / Gamma), Gamma = A w^2 / g, with the floor's velocity,
// and flies on a parabola until it meets the floor again, where it stops
// (restitution 0). In units of A and of the phase phi = w t, the gap between
// body and floor is
//   h(phi) = cos(phi0) - sin(phi0) (phi - phi0) - (phi - phi0)^2 / (2 Gamma) - cos(phi),
// with h(phi0) = h'(phi0) = h''(phi0) = 0; the flight ends at its first zero
// phi1 > phi0. Airborne fraction of a period: (phi1 - phi0) / (2 pi).
// Close to Gamma = 1, h'' = cos(phi) - 1/Gamma ~ (1 - 1/Gamma) - phi^2 / 2 gives
// h = -(e^2 / 6) (u + 1)^3 (u - 3), phi = sqrt(2 e) u, e = 1 - 1/Gamma: the
// body lands at u = 3, so the fraction tends to (2 / pi) sqrt(2 (1 - 1/Gamma))
// (rigid_bed_flight_fraction_near_one).
//
// Domain: Gamma <= 3, where the flight is shorter than one period (95 % of
// one at Gamma = 3; the same gap function gives a flight of exactly one
// period at Gamma = 3.297). Gamma <= 1: 0.
#pragma once

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace shakedem {

// The gap h(phi) [units of A] of a body that took off at phi0 (see above).
inline double rigid_bed_gap(double gamma, double phi0, double phi) {
  const double s = phi - phi0;
  return std::cos(phi0) - std::sin(phi0) * s - s * s / (2.0 * gamma) - std::cos(phi);
}

// Fraction of a period [-] a completely inelastic rigid body on the floor
// A cos(w t) is airborne, for Gamma = A w^2 / g [-] in [0, 3].
inline double rigid_bed_flight_fraction(double gamma) {
  if (!(gamma >= 0.0 && gamma <= 3.0))
    throw std::invalid_argument("rigid_bed_flight_fraction: Gamma = " + std::to_string(gamma) +
                                " must be in [0, 3] (a flight shorter than one period)");
  if (gamma <= 1.0) return 0.0;
  const double phi0 = -std::acos(1.0 / gamma);
  // h grows as -sin(phi0) s^3 / 6 after take-off and turns negative within a
  // period (the parabola falls below the bounded cos): the first grid point
  // of spacing 2 pi / 2^14 past phi0 with h < 0, then bisection between it
  // and the point before (h >= 0; phi0 itself, where h = 0, for a flight
  // shorter than one spacing) to round-off.
  constexpr int kGrid = 1 << 14;
  const double step = 2.0 * std::numbers::pi / kGrid;
  double lo = phi0, hi = phi0;
  bool landed = false;
  for (int k = 1; k <= kGrid; ++k) {
    hi = phi0 + step * static_cast<double>(k);
    if (rigid_bed_gap(gamma, phi0, hi) < 0.0) {
      landed = true;
      break;
    }
    lo = hi;
  }
  if (!landed) return 1.0;  // not reached for Gamma <= 3: a flight of a period or more
  for (int it = 0; it < 200 && hi - lo > 1e-14; ++it) {
    const double mid = 0.5 * (lo + hi);
    (rigid_bed_gap(gamma, phi0, mid) < 0.0 ? hi : lo) = mid;
  }
  return (0.5 * (lo + hi) - phi0) / (2.0 * std::numbers::pi);
}

// The limit of rigid_bed_flight_fraction as Gamma -> 1+ (see above) [-].
inline double rigid_bed_flight_fraction_near_one(double gamma) {
  return gamma <= 1.0 ? 0.0 : (2.0 / std::numbers::pi) * std::sqrt(2.0 * (1.0 - 1.0 / gamma));
}

// The Gamma [-] at which the rigid bed is airborne `fraction` [-] of a period,
// 0 < fraction <= rigid_bed_flight_fraction(3): bisection (the fraction
// grows with Gamma).
inline double rigid_bed_gamma_for_flight_fraction(double fraction) {
  if (!(fraction > 0.0 && fraction <= rigid_bed_flight_fraction(3.0)))
    throw std::invalid_argument("rigid_bed_gamma_for_flight_fraction: fraction = " + std::to_string(fraction) +
                                " must be in (0, fraction at Gamma = 3]");
  double lo = 1.0, hi = 3.0;
  for (int it = 0; it < 200 && hi - lo > 1e-14; ++it) {
    const double mid = 0.5 * (lo + hi);
    (rigid_bed_flight_fraction(mid) < fraction ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace shakedem
