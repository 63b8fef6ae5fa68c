// Prescribed motion of a driven wall: one object gives the displacement s(t)
// [m], velocity s'(t) [m/s] and acceleration s''(t) [m/s^2] from the same
// analytic expression, evaluated at whatever time level the integrator needs
// (never a finite difference of positions).
//
// Kinds (keyword):
//   none       s = 0
//   sinusoid   s = A cos(w t)                       the paper's eq. (25)
//   wiggle     s = A (1 - cos(w t))                  LAMMPS fix wall/gran ... wiggle
//   chirp      s = A cos(phi(t)), phi = 2 pi (f0 t + r t^2 / 2), f(t) = f0 + r t
// Any kind may carry an amplitude envelope over a ramp time T > 0:
//   e(t) = (1 - cos(pi t / T)) / 2 for t < T, 1 after  (C1-smooth: e' = 0 at 0 and T)
// and the motion is e(t) g(t) (derivatives by the product rule).
#pragma once

#include <cmath>
#include <numbers>
#include <string>
#include <string_view>

#include "shakedem/base/error.hpp"

namespace shakedem {

// The drive's peak acceleration in units of g, Gamma = A w^2 / g with
// w = 2 pi f [-] (the paper's Froude number): A [m], f [Hz], g [m/s^2].
inline double drive_gamma(double amplitude_m, double frequency_hz, double g_m_s2) {
  const double w = 2.0 * std::numbers::pi * frequency_hz;
  return amplitude_m * w * w / g_m_s2;
}

struct Kinematics {
  double position_m = 0.0;
  double velocity_m_s = 0.0;
  double acceleration_m_s2 = 0.0;
};

enum class DriveKind { none, sinusoid, wiggle, chirp };

struct DriveSpec {
  std::string kind = "sinusoid";
  double amplitude_m = 1e-3;       // A
  double frequency_hz = 10.0;      // f = w / 2 pi; for chirp the start frequency f0
  double chirp_rate_hz_s = 0.0;    // r, chirp only
  double ramp_time_s = 0.0;        // T; 0 = no envelope (abrupt start)
};

class Drive {
 public:
  Drive() = default;  // kind none
  explicit Drive(const DriveSpec& spec);

  DriveKind kind() const { return kind_; }
  std::string_view keyword() const;
  double amplitude_m() const { return amplitude_; }
  double ramp_time_s() const { return ramp_; }

  // Instantaneous frequency [Hz] at time t (f0 + r t for a chirp).
  double frequency_hz(double t) const {
    return kind_ == DriveKind::chirp ? f0_ + rate_ * t : f0_;
  }
  // Phase [rad] of the oscillation at time t.
  double phase(double t) const {
    return 2.0 * std::numbers::pi * (kind_ == DriveKind::chirp ? f0_ * t + 0.5 * rate_ * t * t : f0_ * t);
  }
  // Envelope e(t) in [0, 1].
  double envelope(double t) const;

  Kinematics at(double t) const;

  static std::string keywords() { return "none, sinusoid, wiggle, chirp"; }

 private:
  DriveKind kind_ = DriveKind::none;
  double amplitude_ = 0.0, f0_ = 0.0, rate_ = 0.0, ramp_ = 0.0;
};

inline Drive::Drive(const DriveSpec& s) {
  if (s.kind == "none") kind_ = DriveKind::none;
  else if (s.kind == "sinusoid") kind_ = DriveKind::sinusoid;
  else if (s.kind == "wiggle") kind_ = DriveKind::wiggle;
  else if (s.kind == "chirp") kind_ = DriveKind::chirp;
  else keyword_fail("drive.kind", s.kind, "must be one of " + keywords());
  if (kind_ == DriveKind::none) return;
  require_non_negative("drive.amplitude_m", s.amplitude_m, "m");
  require_positive("drive.frequency_hz", s.frequency_hz, "Hz");
  require_non_negative("drive.ramp_time_s", s.ramp_time_s, "s");
  if (kind_ == DriveKind::chirp) require_non_negative("drive.chirp_rate_hz_s", s.chirp_rate_hz_s, "Hz/s");
  amplitude_ = s.amplitude_m;
  f0_ = s.frequency_hz;
  rate_ = kind_ == DriveKind::chirp ? s.chirp_rate_hz_s : 0.0;
  ramp_ = s.ramp_time_s;
}

inline std::string_view Drive::keyword() const {
  switch (kind_) {
    case DriveKind::none: return "none";
    case DriveKind::sinusoid: return "sinusoid";
    case DriveKind::wiggle: return "wiggle";
    case DriveKind::chirp: return "chirp";
  }
  return "none";
}

inline double Drive::envelope(double t) const {
  if (ramp_ <= 0.0 || t >= ramp_) return 1.0;
  if (t <= 0.0) return 0.0;
  return 0.5 * (1.0 - std::cos(std::numbers::pi * t / ramp_));
}

inline Kinematics Drive::at(double t) const {
  if (kind_ == DriveKind::none) return {};
  const double two_pi = 2.0 * std::numbers::pi;
  const double phi = phase(t);
  const double w = two_pi * frequency_hz(t);  // phi'
  const double wdot = two_pi * rate_;         // phi''
  const double c = std::cos(phi), s = std::sin(phi);
  // g, g', g'' of the carrier.
  double g, g1, g2;
  if (kind_ == DriveKind::wiggle) {
    g = amplitude_ * (1.0 - c);
    g1 = amplitude_ * w * s;
    g2 = amplitude_ * w * w * c;
  } else {  // sinusoid and chirp: A cos(phi)
    g = amplitude_ * c;
    g1 = -amplitude_ * w * s;
    g2 = -amplitude_ * (wdot * s + w * w * c);
  }
  if (ramp_ <= 0.0 || t >= ramp_) return {g, g1, g2};
  if (t <= 0.0) return {};
  const double k = std::numbers::pi / ramp_;
  const double e = 0.5 * (1.0 - std::cos(k * t));
  const double e1 = 0.5 * k * std::sin(k * t);
  const double e2 = 0.5 * k * k * std::cos(k * t);
  return {e * g, e1 * g + e * g1, e2 * g + 2.0 * e1 * g1 + e * g2};
}

}  // namespace shakedem
