// The rigid bed (experiment/bed/rigid_bed.hpp): a completely inelastic rigid body
// on a floor A cos(w t), the reference of the bed's onset test window.
//  - no flight up to Gamma = 1; bad Gamma and fractions refused;
//  - the closed form near Gamma = 1, (2 / pi) sqrt(2 (1 - 1/Gamma)), approached
//    at first order in e = 1 - 1/Gamma;
//  - an independent calculation: the body stepped through the cycle in small
//    phase steps (on the floor until its acceleration exceeds g, then free
//    fall), landing where it first meets the floor;
//  - the figures docs/model.md and the onset test quote.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "shakedem/experiment/bed/rigid_bed.hpp"

namespace {

using shakedem::rigid_bed_flight_fraction;
using shakedem::rigid_bed_flight_fraction_near_one;
using shakedem::rigid_bed_gamma_for_flight_fraction;

TEST(RigidBed, NoFlightUpToGammaOneAndBadInputRefused) {
  for (double g : {0.0, 0.5, 0.99, 1.0}) EXPECT_EQ(rigid_bed_flight_fraction(g), 0.0) << g;
  EXPECT_GT(rigid_bed_flight_fraction(1.0 + 1e-9), 0.0);
  EXPECT_THROW(rigid_bed_flight_fraction(-0.1), std::invalid_argument);
  EXPECT_THROW(rigid_bed_flight_fraction(3.5), std::invalid_argument);
  EXPECT_THROW(rigid_bed_flight_fraction(std::nan("")), std::invalid_argument);
  EXPECT_THROW(rigid_bed_gamma_for_flight_fraction(0.0), std::invalid_argument);
  EXPECT_THROW(rigid_bed_gamma_for_flight_fraction(0.99), std::invalid_argument);
}

// h'' = cos(phi) - 1/Gamma = e - phi^2/2 + phi^4/24 - ...: the closed form keeps
// the first two terms. The next one, relative to phi^2 / 2, is phi^2 / 12, at
// most 18 e / 12 = 1.5 e over the flight (|phi| <= 3 sqrt(2 e)): the relative
// error must stay below 1.5 e and fall in proportion to e (first order).
TEST(RigidBed, ApproachesTheClosedFormNearGammaOneAtFirstOrder) {
  double prev_ratio = 0.0;
  for (double e : {1e-2, 1e-3, 1e-4}) {
    const double gamma = 1.0 / (1.0 - e);
    const double f = rigid_bed_flight_fraction(gamma), f0 = rigid_bed_flight_fraction_near_one(gamma);
    const double rel = f / f0 - 1.0;
    EXPECT_LT(std::abs(rel), 1.5 * e) << "e = " << e;
    if (prev_ratio > 0.0) {
      EXPECT_NEAR(rel / e, prev_ratio, 0.1 * prev_ratio) << "not first order at e = " << e;
    }
    prev_ratio = rel / e;
  }
}

// The body and the floor, in units of A and of the phase phi = w t (floor
// s = cos phi, s'' = -cos phi; gravity -1/Gamma), stepped from the bottom of
// the cycle: on the floor while s'' >= -1/Gamma, then a free parabola (exact
// per step), landing at the first step that finds it below the floor. The
// flight is resolved to one step, dphi = 2 pi / 200 000: 5e-6 of a period.
double stepped_flight_fraction(double gamma) {
  constexpr int kSteps = 200000;
  const double dphi = 2.0 * std::numbers::pi / kSteps;
  double phi = -std::numbers::pi, y = -1.0, v = 0.0, t_off = 0.0;
  bool flying = false;
  for (int k = 0; k < 2 * kSteps; ++k) {
    const double next = phi + dphi;
    if (!flying) {
      if (-std::cos(phi) < -1.0 / gamma) {  // the floor pulls away faster than g
        flying = true;
        t_off = phi;
        y = std::cos(phi), v = -std::sin(phi);
      }
    }
    if (flying) {
      y += v * dphi - dphi * dphi / (2.0 * gamma);
      v -= dphi / gamma;
      if (y < std::cos(next)) return (next - t_off) / (2.0 * std::numbers::pi);
    }
    phi = next;
  }
  return 1.0;
}

TEST(RigidBed, AgreesWithTheBodySteppedThroughTheCycle) {
  for (double gamma : {1.0031, 1.01, 1.05, 1.2, 1.5, 2.0, 3.0}) {
    // Take-off and landing are each found within one step of the stepper.
    EXPECT_NEAR(rigid_bed_flight_fraction(gamma), stepped_flight_fraction(gamma), 2.0 / 200000) << gamma;
  }
}

// The figures of docs/model.md section 16.5, to the digits quoted there.
TEST(RigidBed, TheFiguresTheOnsetTestWindowRestsOn) {
  EXPECT_NEAR(rigid_bed_gamma_for_flight_fraction(0.05), 1.0031, 0.00005);
  EXPECT_NEAR(rigid_bed_flight_fraction(1.01), 0.090, 0.0005);
  EXPECT_NEAR(rigid_bed_gamma_for_flight_fraction(0.20), 1.0508, 0.00005);
  EXPECT_NEAR(rigid_bed_flight_fraction(rigid_bed_gamma_for_flight_fraction(0.20)), 0.20, 1e-12);
}

}  // namespace
