// The completely inelastic ball past its first flight: its take-off phases,
// period after period, on a floor vibrating as s(t) = A cos(w t) (the model
// behind the transition sequence of vibrated layers: Mehta & Luck, PRL 65,
// 393 (1990); Melo, Umbanhowar & Swinney, PRL 72, 172 (1994)), the reference
// the column's and the bed's take-off bifurcations are set against
// (docs/model.md, section 18).
//
// In units of A and of the phase phi = w t: floor s(phi) = cos(phi), the
// ball's acceleration -1/Gamma (Gamma = A w^2 / g). A ball resting on the floor
// leaves it when the floor's acceleration -cos(phi) falls below -1/Gamma, at
// phi0 = -arccos(1/Gamma) (mod 2 pi), with the floor's position and velocity,
// and flies on the parabola of experiment/bed/rigid_bed.hpp:
//   h(phi) = cos(phi0) - sin(phi0) (phi - phi0) - (phi - phi0)^2 / (2 Gamma) - cos(phi)
// until h = 0 (landing at phi1), where it stops on the floor (restitution 0).
// If the floor then still accelerates downward faster than g, cos(phi1) > 1/Gamma,
// it leaves again at once (take-off at phi1); otherwise it rests until the
// next phi0. Up to Gamma = 3.297 every flight ends within its period (period 1,
// take-off at phi0, experiment/bed/rigid_bed.hpp); beyond, flights last longer
// and the take-off phase bifurcates.
#pragma once

#include <cmath>
#include <numbers>
#include <utility>
#include <vector>

#include "shakedem/base/error.hpp"
#include "shakedem/experiment/bed/rigid_bed.hpp"

namespace shakedem {

struct InelasticBallRun {
  // Per drive period k (phases in [2 pi k - pi, 2 pi k + pi)): the first take-off's
  // phase, wrapped to [-pi, pi) [rad]; NaN in a period without one.
  std::vector<double> takeoff_phase_rad;
  std::vector<double> airborne_fraction;  // per period: the fraction of it in flight [-]
  // Its height above the floor's mean position [A], samples_per_period a period at
  // phases 2 pi j / samples_per_period - pi (empty if none asked).
  std::vector<double> height;
};

// The largest Gamma the map is computed for (a flight of at most ~Gamma / pi periods) [-].
inline constexpr double kInelasticBallMaxGamma = 1000.0;

// `periods` drive periods of the ball, starting at rest at phi = -pi.
inline InelasticBallRun inelastic_ball_run(double gamma, int periods, int samples_per_period = 0) {
  if (!(gamma >= 0.0 && gamma <= kInelasticBallMaxGamma))
    parameter_fail("gamma", gamma, "", fmt::format("must be in [0, {:g}]", kInelasticBallMaxGamma));
  if (periods < 1 || periods > 1000000) parameter_fail("periods", periods, "", "must be an integer in [1, 1e6]");
  if (samples_per_period < 0 || samples_per_period > 100000)
    parameter_fail("samples_per_period", samples_per_period, "", "must be an integer in [0, 1e5]");
  constexpr double kPi = std::numbers::pi, k2Pi = 2.0 * std::numbers::pi;
  InelasticBallRun run;
  run.takeoff_phase_rad.assign(static_cast<std::size_t>(periods), NAN);
  run.airborne_fraction.assign(static_cast<std::size_t>(periods), 0.0);
  std::vector<std::pair<double, double>> flights;  // [take-off, landing) phases
  // The height at the samples: on the floor, or on the flight's parabola.
  const auto sample = [&] {
    if (samples_per_period == 0) return;
    const long count = static_cast<long>(periods) * samples_per_period;
    run.height.resize(static_cast<std::size_t>(count));
    std::size_t f = 0;
    for (long j = 0; j < count; ++j) {
      const double phi = k2Pi * static_cast<double>(j) / samples_per_period - kPi;
      while (f < flights.size() && flights[f].second <= phi) ++f;
      const bool flying = f < flights.size() && flights[f].first <= phi;
      const double p0 = flying ? flights[f].first : 0.0;
      run.height[static_cast<std::size_t>(j)] =
          flying ? std::cos(p0) - std::sin(p0) * (phi - p0) - (phi - p0) * (phi - p0) / (2.0 * gamma) : std::cos(phi);
    }
  };
  if (gamma <= 1.0) {  // the floor never pulls away faster than g
    sample();
    return run;
  }
  const double phic = std::acos(1.0 / gamma);
  const double end = k2Pi * periods - kPi;  // the last period's end
  // Window k holds phases [2 pi k - pi, 2 pi k + pi).
  const auto window = [&](double phi) { return static_cast<long>(std::floor((phi + kPi) / k2Pi)); };
  // Flight [a, b) into the per-period airborne fractions.
  const auto fly = [&](double a, double b) {
    for (long k = window(a); k < periods && a < b; ++k) {
      const double w_end = k2Pi * static_cast<double>(k) + kPi;
      const double e = std::min(b, w_end);
      run.airborne_fraction[static_cast<std::size_t>(k)] += (e - a) / k2Pi;
      a = e;
    }
  };
  double p0 = -phic;  // first take-off from rest at -pi
  // Grid for the landing: 2^10 points per period, then bisection to round-off.
  constexpr double kStep = k2Pi / 1024.0;
  const double max_flight = k2Pi * (gamma / kPi + 4.0);
  while (p0 < end) {
    const long k = window(p0);
    double& first = run.takeoff_phase_rad[static_cast<std::size_t>(k)];
    if (std::isnan(first)) first = p0 - k2Pi * static_cast<double>(k);
    double lo = p0, hi = p0;
    bool landed = false;
    for (double s = kStep; s <= max_flight; s += kStep) {
      hi = p0 + s;
      if (rigid_bed_gap(gamma, p0, hi) < 0.0) {
        landed = true;
        break;
      }
      lo = hi;
    }
    if (!landed) throw SimulationError(fmt::format("inelastic ball: no landing within {:g} rad of the take-off at "
                                                   "{:g} rad (Gamma = {:g})",
                                                   max_flight, p0, gamma));
    for (int it = 0; it < 200 && hi - lo > 1e-13 * std::max(1.0, std::abs(hi)); ++it) {
      const double mid = 0.5 * (lo + hi);
      (rigid_bed_gap(gamma, p0, mid) < 0.0 ? hi : lo) = mid;
    }
    const double p1 = 0.5 * (lo + hi);
    fly(p0, std::min(p1, end));
    flights.emplace_back(p0, p1);
    if (std::cos(p1) > 1.0 / gamma && p1 - p0 > kStep) {
      p0 = p1;  // lands where the floor still falls faster than g: off again at once
    } else {
      // At rest until the next -phic (mod 2 pi) after the landing.
      double next = -phic + k2Pi * std::ceil((p1 + phic) / k2Pi);
      if (next <= p1) next += k2Pi;
      p0 = next;
    }
  }
  sample();
  return run;
}

}  // namespace shakedem
