// The state of a vibrated column or bed from its take-off phases: solid, or
// bouncing with a period of n drive periods (1, 2, 3, 4, ...), or aperiodic (docs/model.md,
// section 18, with the sources of each criterion).
//
// Input: per observed drive period k (phases in [2 pi k - pi, 2 pi k + pi)),
// the phase of the first take-off of the grains from the floor [rad], NaN if
// they did not leave it in that period.
//   solid       no take-off in any observed period (and not in flight most of
//               the window: one flight longer than it is aperiodic);
//   bouncing n  the sequence repeats after n periods: for every k >= n,
//               |phi_k - phi_{k-n}| (on the circle) <= tolerance, a period
//               without take-off matching only another without;
//               n is the smallest of 1 .. kMaxTakeoffPeriod that does (the
//               take-off map's period, as in the bifurcation diagram of the
//               inelastic ball: Mehta & Luck, PRL 65, 393 (1990));
//   aperiodic   none of them does (period 0 in the tables).
// The mismatch max_k |phi_k - phi_{k-n}| of n = 1, 2, 4 is reported beside the
// verdict (pi where a take-off meets a period without one).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "shakedem/observe/fields.hpp"

namespace shakedem {

// shakedem's choice: a take-off phase repeats if within 1 % of a period
// (0.0628 rad). The inelastic ball repeats to round-off; a column's take-off
// wanders by its inner collisions, so the mismatches are in the tables.
inline constexpr double kTakeoffPhaseTolerance = 0.02 * std::numbers::pi;
// The longest period tested [drive periods].
inline constexpr int kMaxTakeoffPeriod = 8;

struct TakeoffVerdict {
  std::string state;                 // "solid", "bouncing", "aperiodic"
  int period = 0;                    // drive periods: 1 .. kMaxTakeoffPeriod; 0 for aperiodic and solid
  std::array<double, 3> mismatch{};  // for n = 1, 2, 4 [rad]
  int takeoffs = 0;                  // periods with a take-off
  double mean_phase_rad = NAN;       // circular mean of the take-off phases [rad]
};

inline double circular_distance(double a, double b) { return std::abs(std::remainder(a - b, 2.0 * std::numbers::pi)); }

// airborne_fraction: the window's fraction in flight; without a take-off, a
// window mostly in flight (one flight longer than it) is aperiodic, not solid.
inline TakeoffVerdict classify_takeoffs(const std::vector<double>& phase, double tolerance = kTakeoffPhaseTolerance,
                                        double airborne_fraction = 0.0) {
  TakeoffVerdict v;
  double sx = 0, sy = 0;
  for (double p : phase)
    if (!std::isnan(p)) ++v.takeoffs, sx += std::cos(p), sy += std::sin(p);
  if (v.takeoffs > 0) v.mean_phase_rad = std::atan2(sy, sx);
  const auto mismatch = [&](std::size_t n) -> double {
    if (phase.size() <= n) return NAN;
    double m = 0;
    for (std::size_t k = n; k < phase.size(); ++k) {
      const bool a = std::isnan(phase[k]), b = std::isnan(phase[k - n]);
      m = std::max(m, a && b ? 0.0 : (a || b) ? std::numbers::pi : circular_distance(phase[k], phase[k - n]));
    }
    return m;
  };
  v.mismatch = {mismatch(1), mismatch(2), mismatch(4)};
  if (v.takeoffs == 0) {
    v.state = airborne_fraction > 0.5 ? "aperiodic" : "solid";
    return v;
  }
  for (int n = 1; n <= kMaxTakeoffPeriod; ++n)
    if (mismatch(static_cast<std::size_t>(n)) <= tolerance) {
      v.state = "bouncing";
      v.period = n;
      return v;
    }
  v.state = "aperiodic";
  return v;
}

// The profile verdict of a bed (docs/model.md section 18.2), from each
// sample's own packing fraction profile against the height above the floor
// (averages mislead: a bed that flies at phases that do not repeat is smeared
// over the heights, and one that bounces is inverted while in flight and not
// when it lands, so that its time average, or at period 2 its phase average,
// looks inverted). "gas" when the samples' densest packing, averaged over them,
// is under kGasMaxPacking. "leidenfrost" when the density is inverted in at
// least kLeidenfrostMinFraction of the samples: the densest bin lies at least
// kLeidenfrostMinBin bins above the floor with a bin below it under
// kLeidenfrostContrast of its packing fraction (a dense cluster floating on a
// dilute layer: Eshuis et al., PRL 95, 258001 (2005)); the dense part then
// meets the floor less than a tenth of the time. "" otherwise (the take-off
// decides).
inline constexpr int kLeidenfrostMinBin = 2;
inline constexpr double kLeidenfrostContrast = 0.5;     // shakedem's choice
inline constexpr double kLeidenfrostMinFraction = 0.9;  // shakedem's choice [-]
inline constexpr double kGasMaxPacking = 0.3;           // shakedem's choice [-]

// One profile's inversion: the least packing below its densest bin over that
// bin's packing, or 1 (none) when the densest bin lies under kLeidenfrostMinBin;
// NaN for an empty profile [-].
inline double inversion_contrast(const std::vector<double>& packing) {
  if (packing.empty()) return NAN;
  const auto top = std::max_element(packing.begin(), packing.end());
  if (!(*top > 0.0) || top - packing.begin() < kLeidenfrostMinBin) return 1.0;
  return *std::min_element(packing.begin(), top) / *top;
}

// The samples' profiles, one at a time: their mean densest packing and the
// fraction of them that is inverted.
struct ProfileSamples {
  double peak_sum = 0;
  long inverted = 0, samples = 0;
  // A sample's profile in any unit; `to_packing` converts it to packing fractions.
  void add(const std::vector<double>& profile, double to_packing = 1.0) {
    if (profile.empty()) return;
    ++samples;
    peak_sum += *std::max_element(profile.begin(), profile.end()) * to_packing;
    inverted += inversion_contrast(profile) < kLeidenfrostContrast;
  }
  double peak_packing() const { return samples ? peak_sum / static_cast<double>(samples) : NAN; }
  double inverted_fraction() const { return samples ? static_cast<double>(inverted) / static_cast<double>(samples) : NAN; }
};

inline std::string classify_profile(const ProfileSamples& p) {
  if (p.samples == 0) return "";
  if (!(p.peak_packing() >= kGasMaxPacking)) return "gas";
  return p.inverted_fraction() >= kLeidenfrostMinFraction ? "leidenfrost" : "";
}

// A single profile (one sample); `contrast` its inversion_contrast.
inline std::string classify_profile(const std::vector<double>& packing, double& contrast) {
  contrast = inversion_contrast(packing);
  ProfileSamples p;
  p.add(packing);
  return classify_profile(p);
}

// The flow verdict of a bed (docs/model.md section 18.3): "convection" when the
// time-averaged mean flow turns in two counter-rotating rolls, the left and right
// halves' circulations of opposite sign, whose mean speed around the loops is at
// least kConvectionMinRatio of the thermal speed sqrt(T) (the mean flow stands
// out of the fluctuations). The state is Eshuis et al.'s (Phys. Fluids 19,
// 123301 (2007)); the criterion and its threshold are shakedem's.
inline constexpr double kConvectionMinRatio = 0.1;  // shakedem's choice [-]

// Undulations (docs/model.md section 18.2): a standing wave of the layer at f/2.
// Per observed period k, at its first sample from phase 0 on (the plate at its
// top), the bed's height profile h_k(x): the mean height above the floor of the
// grains over each column one mean diameter wide (their centroid, each grain's
// share of area or volume in the column its weight; in 3D the columns across x,
// then those across y) [m]; the columns that never hold a grain are left out. It rises where the
// layer arches up or thickens. With d_k(x) = h_k(x) - <h(x)> over the periods,
// less its own mean over x (a whole bed rising and falling at f/2, the centre of
// mass's period doubling, is no wave), the alternation
//   a = -sum_k sum_x d_k d_{k+1} / sum_k sum_x d_k^2          [-]
// is 1 for a pattern that reverses every period (f/2), about 0 for noise, and
// the amplitude is sqrt(mean d_k^2) [m]. "undulations" when a >= kUndulationMinAlternation
// and the amplitude is at least kUndulationMinAmplitude mean diameters (both
// shakedem's choice; the state is Eshuis et al.'s, PRL 95, 258001 (2005); the
// f/2 waves of Melo, Umbanhowar & Swinney, PRL 72, 172 (1994)).
inline constexpr double kUndulationMinAlternation = 0.5;  // [-]
inline constexpr double kUndulationMinAmplitude = 0.25;   // [mean diameters]

struct Undulation {
  double alternation = NAN;   // a [-]
  double amplitude_m = NAN;   // sqrt(mean d^2) [m]
};

inline Undulation undulation(const std::vector<std::vector<double>>& heights) {
  Undulation u;
  if (heights.size() < 3 || heights[0].empty()) return u;
  const std::size_t nx = heights[0].size();
  const auto at = [&](std::size_t k, std::size_t j) { return j < heights[k].size() ? heights[k][j] : 0.0; };
  // The cells that hold grains in some period (a cylinder's corners never do).
  std::vector<double> mean(nx, 0.0);
  std::vector<char> active(nx, 0);
  std::size_t cells = 0;
  for (std::size_t k = 0; k < heights.size(); ++k)
    for (std::size_t j = 0; j < nx; ++j) {
      mean[j] += at(k, j) / static_cast<double>(heights.size());
      active[j] |= at(k, j) != 0.0;
    }
  for (char a : active) cells += a != 0;
  if (cells == 0) return u;
  // d_k(x), less its mean over the cells.
  std::vector<std::vector<double>> dev(heights.size(), std::vector<double>(nx, 0.0));
  for (std::size_t k = 0; k < heights.size(); ++k) {
    double offset = 0;
    for (std::size_t j = 0; j < nx; ++j)
      if (active[j]) offset += (at(k, j) - mean[j]) / static_cast<double>(cells);
    for (std::size_t j = 0; j < nx; ++j)
      if (active[j]) dev[k][j] = at(k, j) - mean[j] - offset;
  }
  double num = 0, den = 0, sq = 0;
  for (std::size_t k = 0; k < dev.size(); ++k)
    for (std::size_t j = 0; j < nx; ++j) {
      const double d = dev[k][j];
      sq += d * d;
      if (k + 1 < dev.size()) num += d * dev[k + 1][j], den += d * d;
    }
  u.alternation = den > 0 ? -num / den : NAN;
  u.amplitude_m = std::sqrt(sq / static_cast<double>(cells * heights.size()));
  return u;
}

inline bool classify_undulation(const Undulation& u, double mean_diameter_m) {
  return u.alternation >= kUndulationMinAlternation && u.amplitude_m >= kUndulationMinAmplitude * mean_diameter_m;
}

inline bool classify_convection(const Circulation& c) {
  if (!(c.thermal_speed_m_s > 0.0) || !std::isfinite(c.left_m2_s) || !std::isfinite(c.right_m2_s)) return false;
  return c.left_m2_s * c.right_m2_s < 0.0 && c.roll_speed_m_s >= kConvectionMinRatio * c.thermal_speed_m_s;
}

}  // namespace shakedem
