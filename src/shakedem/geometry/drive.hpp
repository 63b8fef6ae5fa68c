// Prescribed motion of a driven wall: one object gives the displacement s(t)
// [m], velocity s'(t) [m/s] and acceleration s''(t) [m/s^2] from the same
// analytic expression, evaluated at whatever time level the integrator needs
// (never a finite difference of positions).
//
// The kinds are the rows of kDrives below, each {keyword, help with its
// equation, whether the phase is chirped, the carrier function}. A carrier
// g(t) is a function of the phase
//   phi(t) = 2 pi f0 t                     (phi' = w = 2 pi f0, phi'' = 0)
//   phi(t) = 2 pi (f0 t + r t^2 / 2)       chirped rows: f(t) = f0 + r t, phi'' = 2 pi r
// and gives g, g', g'' from A, phi, phi' and phi''. Adding a drive is one
// carrier function and one row.
// Any kind may carry an amplitude envelope over a ramp time T > 0:
//   e(t) = (1 - cos(pi t / T)) / 2 for t < T, 1 after  (C1-smooth: e' = 0 at 0 and T)
// and the motion is e(t) g(t) (derivatives by the product rule).
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <string>
#include <string_view>
#include <utility>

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

// --- the carriers: g, g', g'' [m, m/s, m/s^2] from the amplitude A [m], the
// phase phi [rad], phi' = w [rad/s] and phi'' = wdot [rad/s^2].

// g = 0.
inline Kinematics still_carrier(double, double, double, double) { return {}; }
// g = A cos(phi):  g' = -A phi' sin(phi),  g'' = -A (phi'' sin(phi) + phi'^2 cos(phi)).
inline Kinematics cosine_carrier(double a, double phi, double w, double wdot) {
  const double c = std::cos(phi), s = std::sin(phi);
  return {a * c, -a * w * s, -a * (wdot * s + w * w * c)};
}
// g = A (1 - cos(phi)) for phi'' = 0 (an unchirped row):  g' = A w sin(phi),  g'' = A w^2 cos(phi).
inline Kinematics wiggle_carrier(double a, double phi, double w, double) {
  const double c = std::cos(phi), s = std::sin(phi);
  return {a * (1.0 - c), a * w * s, a * w * w * c};
}

// --- the table -----------------------------------------------------------------

struct DriveRow {
  std::string_view keyword;  // DriveSpec::kind
  std::string_view help;     // the motion s(t) without envelope
  bool chirped;              // takes DriveSpec::chirp_rate_hz_s r: f(t) = f0 + r t
  Kinematics (*carrier)(double amplitude_m, double phi, double w, double wdot);
};

inline constexpr auto kDrives = std::to_array<DriveRow>({
    {"none", "s = 0 (a fixed wall)", false, &still_carrier},
    {"sinusoid", "s = A cos(w t), w = 2 pi f (the paper's eq. 25)", false, &cosine_carrier},
    {"wiggle", "s = A (1 - cos(w t)) (LAMMPS fix wall/gran ... wiggle)", false, &wiggle_carrier},
    {"chirp", "s = A cos(phi), phi = 2 pi (f0 t + r t^2 / 2), f(t) = f0 + r t", true, &cosine_carrier},
});

// A drive's row in kDrives. The enumerators name the rows that other code
// asks about by name; a new row needs none (Drive::kind() returns its index).
enum class DriveKind : std::uint8_t { none = 0, sinusoid = 1, wiggle = 2, chirp = 3 };
static_assert(kDrives[static_cast<std::size_t>(DriveKind::none)].keyword == "none");
static_assert(kDrives[static_cast<std::size_t>(DriveKind::sinusoid)].keyword == "sinusoid");
static_assert(kDrives[static_cast<std::size_t>(DriveKind::wiggle)].keyword == "wiggle");
static_assert(kDrives[static_cast<std::size_t>(DriveKind::chirp)].keyword == "chirp");

// The shortest envelope, in drive periods: e' peaks at pi / (2 T), so the
// envelope's own plate speed A pi / (2 T) stays at most the drive's peak speed
// A w = 2 pi f A for T >= 1 / (4 f). A shorter "ramp" is a jolt, not a ramp
// (--ramp-periods 1e-320 ended in a runaway overlap at step 0).
inline constexpr double kMinRampPeriods = 0.25;

// Why an envelope lasts at least kMinRampPeriods, for the refusals' messages.
inline constexpr std::string_view kMinRampReason =
    "a quarter period: the envelope's own plate speed A pi / (2 T) then stays at most the drive's peak speed A w";

// `name` = an envelope of `periods` drive periods: >= kMinRampPeriods.
inline void require_ramp_periods(std::string_view name, double periods) {
  if (!(periods >= kMinRampPeriods && std::isfinite(periods)))
    parameter_fail(name, periods, "periods", fmt::format("must be >= {:g} drive periods ({})", kMinRampPeriods, kMinRampReason));
}

struct DriveSpec {
  std::string kind = "sinusoid";
  double amplitude_m = 1e-3;     // A
  double frequency_hz = 10.0;    // f = w / 2 pi; for chirp the start frequency f0
  double chirp_rate_hz_s = 0.0;  // r, chirped rows only
  double ramp_time_s = 0.0;      // T; 0 = no envelope (abrupt start)
};

class Drive {
 public:
  Drive() = default;  // kind none
  explicit Drive(const DriveSpec& spec);

  DriveKind kind() const { return static_cast<DriveKind>(row_); }
  const DriveRow& row() const { return kDrives[row_]; }
  std::string_view keyword() const { return kDrives[row_].keyword; }
  double amplitude_m() const { return amplitude_; }
  double ramp_time_s() const { return ramp_; }

  // Instantaneous frequency [Hz] at time t (f0 + r t for a chirped row).
  double frequency_hz(double t) const { return chirped_ ? f0_ + rate_ * t : f0_; }
  // Phase [rad] of the oscillation at time t.
  double phase(double t) const { return 2.0 * std::numbers::pi * (chirped_ ? f0_ * t + 0.5 * rate_ * t * t : f0_ * t); }
  // Envelope e(t) in [0, 1].
  double envelope(double t) const;

  Kinematics at(double t) const;

  // The keywords of kDrives, comma separated.
  static std::string keywords() {
    std::string out;
    for (const DriveRow& r : kDrives) {
      if (!out.empty()) out += ", ";
      out += r.keyword;
    }
    return out;
  }

 private:
  // The carrier of row `row`, called directly (each kDrives[I].carrier is a
  // constant: the call inlines, with no indirect branch per evaluation).
  template <std::size_t... I>
  Kinematics carrier(std::size_t row, double phi, double w, double wdot, std::index_sequence<I...>) const {
    Kinematics g{};
    (void)((row == I && (g = kDrives[I].carrier(amplitude_, phi, w, wdot), true)) || ...);
    return g;
  }

  std::uint8_t row_ = 0;  // index in kDrives
  bool chirped_ = false;
  double amplitude_ = 0.0, f0_ = 0.0, rate_ = 0.0, ramp_ = 0.0;
};

inline Drive::Drive(const DriveSpec& s) {
  std::size_t r = 0;
  while (r < kDrives.size() && kDrives[r].keyword != s.kind) ++r;
  if (r == kDrives.size()) keyword_fail("drive.kind", s.kind, "must be one of " + keywords());
  row_ = static_cast<std::uint8_t>(r);
  chirped_ = kDrives[r].chirped;
  if (kind() == DriveKind::none) return;
  require_non_negative("drive.amplitude_m", s.amplitude_m, "m");
  require_positive("drive.frequency_hz", s.frequency_hz, "Hz");
  require_non_negative("drive.ramp_time_s", s.ramp_time_s, "s");
  if (chirped_) require_non_negative("drive.chirp_rate_hz_s", s.chirp_rate_hz_s, "Hz/s");
  amplitude_ = s.amplitude_m;
  f0_ = s.frequency_hz;
  rate_ = chirped_ ? s.chirp_rate_hz_s : 0.0;
  ramp_ = s.ramp_time_s;
}

inline double Drive::envelope(double t) const {
  if (ramp_ <= 0.0 || t >= ramp_) return 1.0;
  if (t <= 0.0) return 0.0;
  return 0.5 * (1.0 - std::cos(std::numbers::pi * t / ramp_));
}

inline Kinematics Drive::at(double t) const {
  if (kind() == DriveKind::none) return {};
  const double two_pi = 2.0 * std::numbers::pi;
  const double phi = phase(t);
  const double w = two_pi * frequency_hz(t);  // phi'
  const double wdot = two_pi * rate_;         // phi''
  const Kinematics g = carrier(row_, phi, w, wdot, std::make_index_sequence<kDrives.size()>{});
  if (ramp_ <= 0.0 || t >= ramp_) return g;
  if (t <= 0.0) return {};
  const double k = std::numbers::pi / ramp_;
  const double e = 0.5 * (1.0 - std::cos(k * t));
  const double e1 = 0.5 * k * std::sin(k * t);
  const double e2 = 0.5 * k * k * std::cos(k * t);
  return {e * g.position_m, e1 * g.position_m + e * g.velocity_m_s,
          e2 * g.position_m + 2.0 * e1 * g.velocity_m_s + e * g.acceleration_m_s2};
}

}  // namespace shakedem
