// Drives (geometry/drive.hpp): the velocity and acceleration returned by
// Drive::at() are the time derivatives of its position, for every kind, with
// and without the amplitude envelope; the envelope is C1; closed-form values
// at t = 0.
//
// Central differences, step h:
//   (s(t+h) - s(t-h)) / 2h = s'(t) + h^2 s'''(xi) / 6,
// so |difference - s'| <= h^2 M3 / 6 + (rounding), with M_n a bound on |s^(n)|.
// Bound used: every kind is e(t) g(t), |g| <= 2A, and with
//   Omega = 2 pi f_max + pi / T + 2 sqrt(2 pi r)
// (carrier frequency, envelope rate, chirp rate) |s^(n)| <= 2 A Omega^n: the
// product rule with |e^(k)| <= (pi/T)^k, and for cos(phi) with phi'' = 2 pi r
// constant, |d^n cos(phi)| <= (phi' + 2 sqrt(phi''))^n for n <= 4.
// Rounding: s is computed to ~eps |s| and t +- h carries an error eps t, so
// each difference quotient adds <= 2 eps (M0 + t M1) / h (and with M1, M2 for
// differences of the velocity).
// The envelope is only C1 at t = 0 and t = T (s'' jumps), so samples keep 2h
// away from those points.
#include <cmath>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "shakedem/base/error.hpp"
#include "shakedem/geometry/drive.hpp"

namespace {

using shakedem::Drive;
using shakedem::DriveSpec;
using shakedem::Kinematics;

constexpr double kA = 1e-3;      // m
constexpr double kF = 10.0;      // Hz
constexpr double kRate = 5.0;    // Hz/s (chirp)
constexpr double kRamp = 0.25;   // s
constexpr double kTmax = 1.0;    // s, sampled interval
constexpr double kEps = std::numeric_limits<double>::epsilon();

DriveSpec spec(const std::string& kind, double ramp) {
  DriveSpec s;
  s.kind = kind;
  s.amplitude_m = kA;
  s.frequency_hz = kF;
  for (const shakedem::DriveRow& r : shakedem::kDrives)
    if (r.keyword == kind && r.chirped) s.chirp_rate_hz_s = kRate;
  s.ramp_time_s = ramp;
  return s;
}

double omega_bound(const DriveSpec& s) {
  const double f_max = s.frequency_hz + s.chirp_rate_hz_s * kTmax;
  const double envelope_rate = s.ramp_time_s > 0 ? std::numbers::pi / s.ramp_time_s : 0.0;
  return 2.0 * std::numbers::pi * f_max + envelope_rate + 2.0 * std::sqrt(2.0 * std::numbers::pi * s.chirp_rate_hz_s);
}

double bound(const DriveSpec& s, int n) { return 2.0 * s.amplitude_m * std::pow(omega_bound(s), n); }

std::vector<double> sample_times(double ramp, double h) {
  std::vector<double> t;
  for (double x = 0.0137; x < kTmax; x += 0.0173) t.push_back(x);
  // Close to the points where the envelope's second derivative jumps.
  for (double x : {2.5 * h, 10 * h}) t.push_back(x);
  if (ramp > 0)
    for (double x : {ramp - 2.5 * h, ramp + 2.5 * h, ramp - 10 * h, ramp + 10 * h}) t.push_back(x);
  return t;
}

struct Case {
  std::string kind;
  double ramp;
};
const std::vector<Case> kCases = {{"sinusoid", 0.0}, {"sinusoid", kRamp}, {"wiggle", 0.0},
                                  {"wiggle", kRamp},   {"chirp", 0.0},      {"chirp", kRamp}};

std::string name(const Case& c) { return c.kind + (c.ramp > 0 ? " with envelope" : ""); }

TEST(Drive, VelocityIsDerivativeOfPosition) {
  const double h = 1e-5;
  for (const Case& c : kCases) {
    const DriveSpec s = spec(c.kind, c.ramp);
    const Drive d(s);
    const double tol = h * h * bound(s, 3) / 6.0 + 2.0 * kEps * (bound(s, 0) + kTmax * bound(s, 1)) / h;
    for (double t : sample_times(c.ramp, h)) {
      const double fd = (d.at(t + h).position_m - d.at(t - h).position_m) / (2.0 * h);
      EXPECT_NEAR(d.at(t).velocity_m_s, fd, tol) << name(c) << " at t = " << t;
    }
  }
}

TEST(Drive, AccelerationIsDerivativeOfVelocity) {
  const double h = 1e-5;
  for (const Case& c : kCases) {
    const DriveSpec s = spec(c.kind, c.ramp);
    const Drive d(s);
    const double tol = h * h * bound(s, 4) / 6.0 + 2.0 * kEps * (bound(s, 1) + kTmax * bound(s, 2)) / h;
    // Second difference of the position: error h^2 M4 / 12, rounding 4 eps (M0 + t M1) / h^2.
    const double tol2 = h * h * bound(s, 4) / 12.0 + 4.0 * kEps * (bound(s, 0) + kTmax * bound(s, 1)) / (h * h);
    for (double t : sample_times(c.ramp, h)) {
      const Kinematics k = d.at(t);
      const double fd = (d.at(t + h).velocity_m_s - d.at(t - h).velocity_m_s) / (2.0 * h);
      EXPECT_NEAR(k.acceleration_m_s2, fd, tol) << name(c) << " at t = " << t;
      const double fd2 = (d.at(t + h).position_m - 2.0 * k.position_m + d.at(t - h).position_m) / (h * h);
      EXPECT_NEAR(k.acceleration_m_s2, fd2, tol2) << name(c) << " at t = " << t;
    }
  }
}

TEST(Drive, EnvelopeIsC1AtBothEnds) {
  // Across t = 0 and t = T the position and velocity are continuous: over a
  // gap 2 delta they may change by at most 2 delta M1 and 2 delta M2. A
  // non-smooth ramp (e.g. linear) would jump in velocity by ~A / T = 4e-3 m/s.
  const double delta = 1e-9;
  for (const std::string kind : {"sinusoid", "wiggle", "chirp"}) {
    const DriveSpec s = spec(kind, kRamp);
    const Drive d(s);
    for (double t0 : {0.0, kRamp}) {
      const Kinematics before = d.at(t0 - delta), after = d.at(t0 + delta);
      EXPECT_NEAR(before.position_m, after.position_m, 2 * delta * bound(s, 1) + 4 * kEps * kA) << kind << " t = " << t0;
      EXPECT_NEAR(before.velocity_m_s, after.velocity_m_s, 2 * delta * bound(s, 2) + 4 * kEps * bound(s, 1))
          << kind << " t = " << t0;
    }
    // The envelope itself: e(0) = 0, e(T) = 1, e'(0) = e'(T) = 0 (its slope
    // changes by at most 2 delta e''_max = 2 delta (pi/T)^2 / 2 across each end).
    EXPECT_EQ(d.envelope(0.0), 0.0);
    EXPECT_EQ(d.envelope(kRamp), 1.0);
    EXPECT_NEAR(d.envelope(0.5 * kRamp), 0.5, 1e-15);
    const double e2max = 0.5 * std::pow(std::numbers::pi / kRamp, 2);
    for (double t0 : {0.0, kRamp}) {
      const double slope = (d.envelope(t0 + delta) - d.envelope(t0 - delta)) / (2 * delta);
      EXPECT_NEAR(slope, 0.0, delta * e2max + 2 * kEps / delta) << kind << " t = " << t0;
    }
    // Before the start the drive is at rest at s = 0; after T it is the bare carrier.
    const Kinematics early = d.at(-0.1);
    EXPECT_EQ(early.position_m, 0.0);
    EXPECT_EQ(early.velocity_m_s, 0.0);
    const Drive bare(spec(kind, 0.0));
    for (double t : {kRamp, kRamp + 0.1, 0.9}) {
      EXPECT_EQ(d.at(t).position_m, bare.at(t).position_m) << kind;
      EXPECT_EQ(d.at(t).velocity_m_s, bare.at(t).velocity_m_s) << kind;
      EXPECT_EQ(d.at(t).acceleration_m_s2, bare.at(t).acceleration_m_s2) << kind;
    }
  }
}

TEST(Drive, ClosedFormsAtStart) {
  const double w = 2.0 * std::numbers::pi * kF;
  // Sinusoid, the paper's y = A cos(w t): at t = 0 position A, at rest, acceleration -A w^2.
  const Kinematics s0 = Drive(spec("sinusoid", 0.0)).at(0.0);
  EXPECT_DOUBLE_EQ(s0.position_m, kA);
  EXPECT_EQ(s0.velocity_m_s, 0.0);
  EXPECT_DOUBLE_EQ(s0.acceleration_m_s2, -kA * w * w);
  // Wiggle z = A (1 - cos w t): starts at 0 at rest, acceleration +A w^2.
  const Kinematics w0 = Drive(spec("wiggle", 0.0)).at(0.0);
  EXPECT_EQ(w0.position_m, 0.0);
  EXPECT_EQ(w0.velocity_m_s, 0.0);
  EXPECT_DOUBLE_EQ(w0.acceleration_m_s2, kA * w * w);
  // Chirp A cos(2 pi (f0 t + r t^2 / 2)): at t = 0 like the sinusoid.
  const Kinematics c0 = Drive(spec("chirp", 0.0)).at(0.0);
  EXPECT_DOUBLE_EQ(c0.position_m, kA);
  EXPECT_DOUBLE_EQ(c0.acceleration_m_s2, -kA * w * w);
  // With an envelope every kind starts from rest at s = 0.
  for (const std::string kind : {"sinusoid", "wiggle", "chirp"}) {
    const Kinematics k = Drive(spec(kind, kRamp)).at(0.0);
    EXPECT_EQ(k.position_m, 0.0) << kind;
    EXPECT_EQ(k.velocity_m_s, 0.0) << kind;
  }
  // Sinusoid one period later: same state (rounding of w t ~ 2 pi: 1e-15 relative).
  const Drive carrier(spec("sinusoid", 0.0));
  EXPECT_NEAR(carrier.at(0.37 + 1.0 / kF).position_m, carrier.at(0.37).position_m, 1e-14 * kA);
  // Kind none: no motion.
  const Kinematics none = Drive().at(0.3);
  EXPECT_EQ(none.position_m, 0.0);
  EXPECT_EQ(none.velocity_m_s, 0.0);
  EXPECT_EQ(none.acceleration_m_s2, 0.0);
}

TEST(Drive, ChirpFrequencyIsPhaseRate) {
  // f(t) = f0 + r t must equal phi'(t) / 2 pi: the phase is the integral of the
  // frequency, not f(t) t. phi is quadratic, so its central difference is exact
  // up to rounding of phi (~eps 2 pi f t ~ 1e-14) / h.
  const Drive d(spec("chirp", 0.0));
  const double h = 1e-6;
  for (double t : {0.0, 0.3, 0.77, 2.0}) {
    const double rate = (d.phase(t + h) - d.phase(t - h)) / (2.0 * h) / (2.0 * std::numbers::pi);
    EXPECT_NEAR(rate, kF + kRate * t, 1e-7) << "t = " << t;
    EXPECT_DOUBLE_EQ(d.frequency_hz(t), kF + kRate * t);
  }
}

TEST(Drive, EveryTableRowDifferentiatesItsPosition) {
  // Each row of kDrives, with and without envelope: velocity and acceleration
  // against central differences of the position, with their truncation errors
  //   (s(t+h) - s(t-h)) / 2h           = s'  + h^2 s^(3)(xi) / 6   -> tol h^2 M3 / 6  + 2 eps (M0 + t M1) / h
  //   (s(t+h) - 2 s(t) + s(t-h)) / h^2 = s'' + h^2 s^(4)(xi) / 12  -> tol h^2 M4 / 12 + 4 eps (M0 + t M1) / h^2
  // (M_n = 2 A Omega^n bounds |s^(n)|, see the top of this file; the second
  // terms bound the rounding). With h = 1e-4 s the loosest case, the chirp
  // with envelope, gets ~5e-6 m/s and ~3e-4 m/s^2 (its acceleration is ~9 m/s^2;
  // dropping the chirp's phi'' term alone would be off by A 2 pi r = 3e-2 m/s^2).
  const double h = 1e-4;
  for (const shakedem::DriveRow& row : shakedem::kDrives) {
    for (double ramp : {0.0, kRamp}) {
      const DriveSpec s = spec(std::string(row.keyword), ramp);
      const Drive d(s);
      EXPECT_EQ(d.keyword(), row.keyword);
      const double tol1 = h * h * bound(s, 3) / 6.0 + 2.0 * kEps * (bound(s, 0) + kTmax * bound(s, 1)) / h;
      const double tol2 = h * h * bound(s, 4) / 12.0 + 4.0 * kEps * (bound(s, 0) + kTmax * bound(s, 1)) / (h * h);
      for (double t : sample_times(ramp, h)) {
        const Kinematics k = d.at(t), up = d.at(t + h), down = d.at(t - h);
        EXPECT_NEAR(k.velocity_m_s, (up.position_m - down.position_m) / (2.0 * h), tol1)
            << row.keyword << " ramp " << ramp << " at t = " << t;
        EXPECT_NEAR(k.acceleration_m_s2, (up.position_m - 2.0 * k.position_m + down.position_m) / (h * h), tol2)
            << row.keyword << " ramp " << ramp << " at t = " << t;
      }
    }
  }
}

TEST(Drive, UnknownKeywordListsEveryRow) {
  try {
    Drive d(spec("square", 0.0));
    FAIL() << "no error for kind square";
  } catch (const shakedem::ParameterError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("drive.kind = square"), std::string::npos) << msg;
    for (const shakedem::DriveRow& row : shakedem::kDrives)
      EXPECT_NE(msg.find(std::string(row.keyword)), std::string::npos) << row.keyword << " missing in: " << msg;
  }
  EXPECT_EQ(Drive::keywords(), "none, sinusoid, wiggle, chirp");
  // Drive::kind() is the row's index.
  for (std::size_t r = 0; r < shakedem::kDrives.size(); ++r)
    EXPECT_EQ(static_cast<std::size_t>(Drive(spec(std::string(shakedem::kDrives[r].keyword), 0.0)).kind()), r);
}

}  // namespace
