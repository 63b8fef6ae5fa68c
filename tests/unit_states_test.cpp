// The completely inelastic ball's take-off map (experiment/states/inelastic_ball.hpp)
// against the rigid body's closed forms and an independent time-stepped
// integration, and the classifier (experiment/states/classify.hpp) on
// constructed take-off sequences.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <utility>
#include <vector>

#include "shakedem/experiment/bed/rigid_bed.hpp"
#include "shakedem/experiment/states/classify.hpp"
#include "shakedem/experiment/states/inelastic_ball.hpp"

namespace {

using namespace shakedem;
constexpr double kPi = std::numbers::pi;

// The ball stepped in phase with a fixed step h: at rest it moves with the
// floor and leaves once cos(phi) > 1/Gamma; in flight its parabola is exact
// per step; it lands (and stops) at the first step where it is below the
// floor and moving down against it (the relative velocity keeps the round-off
// of a gap that grows as (phi - phi0)^3 from counting as landings). Take-off
// phases per period as inelastic_ball_run gives them, each known to within h.
std::vector<double> stepped_ball(double gamma, int periods, double h) {
  std::vector<double> phase(static_cast<std::size_t>(periods), NAN);
  bool resting = true;
  double b = -1, v = 0;  // height [A] and d/dphi, starting at rest at phi = -pi
  const long steps = std::lround(2 * kPi * periods / h);
  for (long i = 0; i < steps; ++i) {
    const double phi = -kPi + h * static_cast<double>(i);
    if (resting) {
      b = std::cos(phi), v = -std::sin(phi);
      if (std::cos(phi) > 1.0 / gamma) {
        resting = false;
        const auto k = static_cast<long>(std::floor((phi + kPi) / (2 * kPi)));
        double& p = phase[static_cast<std::size_t>(k)];
        if (std::isnan(p)) p = phi - 2 * kPi * static_cast<double>(k);
      }
      continue;
    }
    b += v * h - h * h / (2 * gamma);
    v -= h / gamma;
    if (b < std::cos(phi + h) && v < -std::sin(phi + h)) resting = true;  // below the floor, approaching: landed
  }
  return phase;
}

// The motion verdict of the ball's last `window` periods (64 samples a period).
MotionVerdict ball_verdict(const InelasticBallRun& r, int window) {
  std::vector<std::pair<double, double>> z;
  for (std::size_t j = r.height.size() - static_cast<std::size_t>(64 * window); j < r.height.size(); ++j)
    z.emplace_back(static_cast<double>(j) / 64.0, r.height[j]);
  double airborne = 0;
  for (std::size_t k = r.airborne_fraction.size() - static_cast<std::size_t>(window); k < r.airborne_fraction.size(); ++k)
    airborne += r.airborne_fraction[k];
  return classify_motion(z, 1.0, window,
                         std::vector<double>(r.takeoff_phase_rad.end() - window, r.takeoff_phase_rad.end()),
                         airborne / window);
}

TEST(InelasticBall, RestsUpToGammaOne) {
  const InelasticBallRun r = inelastic_ball_run(0.999, 50, 64);
  const MotionVerdict v = ball_verdict(r, 16);
  EXPECT_EQ(v.state, "solid");
  EXPECT_EQ(v.takeoff.takeoffs, 0);
}

TEST(InelasticBall, PeriodOneBelowAFlightOfOnePeriodMatchesTheRigidBody) {
  for (double gamma : {1.2, 2.0, 2.7, 3.0}) {
    const InelasticBallRun r = inelastic_ball_run(gamma, 40, 64);
    const std::vector<double> last(r.takeoff_phase_rad.end() - 16, r.takeoff_phase_rad.end());
    const MotionVerdict v = ball_verdict(r, 16);
    EXPECT_EQ(v.state, "bouncing") << gamma;
    EXPECT_EQ(v.period, 1) << gamma;
    // Take-off where the floor's acceleration reaches -g: phi0 = -arccos(1 / Gamma).
    EXPECT_NEAR(last.back(), -std::acos(1.0 / gamma), 1e-12) << gamma;
    // In flight for the rigid body's fraction of each period (bisection to 1e-14 rad, landings to 1e-13).
    EXPECT_NEAR(r.airborne_fraction.back(), rigid_bed_flight_fraction(gamma), 1e-10) << gamma;
  }
}

TEST(InelasticBall, BifurcationsAgreeWithATimeSteppedBall) {
  // h = 2 pi / 2e5: phases agree within a few h (landing detected one step late at most,
  // and a take-off right after a landing within a step of it).
  const double h = 2 * kPi / 2e5;
  for (double gamma : {2.0, 3.5, 4.5, 5.5, 6.8}) {
    const int periods = 120;
    const std::vector<double> exact = inelastic_ball_run(gamma, periods).takeoff_phase_rad;
    const std::vector<double> stepped = stepped_ball(gamma, periods, h);
    const std::vector<double> a(exact.end() - 32, exact.end()), b(stepped.end() - 32, stepped.end());
    for (std::size_t k = 0; k < a.size(); ++k) {
      ASSERT_EQ(std::isnan(a[k]), std::isnan(b[k])) << gamma << " period " << k;
      if (!std::isnan(a[k])) {
        EXPECT_NEAR(a[k], b[k], 50 * h) << gamma << " period " << k;
      }
    }
  }
}

// The period-1 orbit without rest, past Gamma = sqrt(pi^2 + 1) (a flight from rest
// longer than a period), in closed form. The ball leaves at phi* with the floor's
// velocity -sin(phi*) and lands one period later where it left: a flight of 2 pi gives
// -sin(phi*) 2 pi = (2 pi)^2 / (2 Gamma), sin(phi*) = -pi / Gamma. Differentiating the
// landing condition at the orbit, a take-off d earlier lands d (1 - Gamma cos(phi*))
// off, the map's multiplier m = 1 - sqrt(Gamma^2 - pi^2). m = -1 (period doubling) at
// Gamma = sqrt(pi^2 + 4) = 3.72419 (derivation: docs/model.md section 18.3).
TEST(InelasticBall, PeriodOneOrbitAndItsDoublingAgreeWithTheClosedForm) {
  for (double gamma : {3.4, 3.6}) {
    const std::vector<double> p = inelastic_ball_run(gamma, 400).takeoff_phase_rad;
    const double orbit = -std::asin(kPi / gamma), m = 1.0 - std::sqrt(gamma * gamma - kPi * kPi);
    EXPECT_NEAR(p.back(), orbit, 1e-9) << gamma;  // the bisection's round-off: 1e-13
    // The multiplier from the deviations while they are small: second order in d, so
    // within a few |d| ~ 1e-4 of m (rather than the round-off).
    int checked = 0;
    for (std::size_t k = 1; k + 1 < p.size(); ++k) {
      const double d = p[k] - orbit, next = p[k + 1] - orbit;
      if (std::abs(d) > 1e-4 || std::abs(d) < 1e-6) continue;
      EXPECT_NEAR(next / d, m, 3e-3) << gamma << " period " << k;
      ++checked;
    }
    EXPECT_GE(checked, 2) << gamma;  // at 3.4 (m = -0.31) the deviation passes the window in 3 periods
  }
  // Either side of the doubling: converged to one phase, or to two that alternate.
  const double doubling = std::sqrt(kPi * kPi + 4.0);
  const auto last = [](double gamma) {
    const std::vector<double> p = inelastic_ball_run(gamma, 4000).takeoff_phase_rad;
    return std::vector<double>(p.end() - 4, p.end());
  };
  const std::vector<double> below = last(doubling - 0.01), above = last(doubling + 0.01);
  EXPECT_NEAR(below[3], below[2], 1e-9);
  EXPECT_NEAR(below[3], -std::asin(kPi / (doubling - 0.01)), 1e-9);
  EXPECT_GT(std::abs(above[3] - above[2]), 0.05);  // the split grows as sqrt(Gamma - 3.72419)
  EXPECT_NEAR(above[3], above[1], 1e-9);
}

TEST(InelasticBall, RefusesAGammaOutOfRange) {
  EXPECT_THROW(inelastic_ball_run(-1, 10), ParameterError);
  EXPECT_THROW(inelastic_ball_run(NAN, 10), ParameterError);
  EXPECT_THROW(inelastic_ball_run(2, 0), ParameterError);
}

TEST(TakeoffStatistics, ConstructedSequences) {
  std::vector<double> two, three, none(32, NAN), skip, scattered;
  for (int k = 0; k < 32; ++k) {
    two.push_back(k % 2 ? -1.3 : -0.5);
    three.push_back(k % 3 == 0 ? -1.4 : NAN);
    skip.push_back(k % 2 ? NAN : -1.2);  // a flight of two periods
  }
  // Two take-offs of 64 0.5 rad off: 4 of 63 differences, which the 90 % quantile does
  // not see and a maximum would.
  for (int k = 0; k < 64; ++k) scattered.push_back(k % 32 == 5 ? -0.5 : -1.0);
  const TakeoffStatistics a = takeoff_statistics(two);
  EXPECT_EQ(a.takeoffs, 32);
  EXPECT_NEAR(a.quantile_rad[0], 0.8, 1e-12);
  EXPECT_EQ(a.quantile_rad[1], 0.0);
  EXPECT_NEAR(a.mean_phase_rad, -0.9, 1e-12);
  // Two phases 0.8 apart, half each: R = cos(0.4), spread sqrt(-2 ln R).
  EXPECT_NEAR(a.spread_rad, std::sqrt(-2.0 * std::log(std::cos(0.4))), 1e-12);
  EXPECT_EQ(takeoff_statistics(three).takeoffs, 11);
  EXPECT_EQ(takeoff_statistics(skip).quantile_rad[0], kPi);  // a take-off against a period without one
  EXPECT_EQ(takeoff_statistics(skip).quantile_rad[1], 0.0);
  EXPECT_EQ(takeoff_statistics(scattered).quantile_rad[0], 0.0);
  EXPECT_EQ(takeoff_statistics(none).takeoffs, 0);
  EXPECT_TRUE(std::isnan(takeoff_statistics(none).spread_rad));
  // Phases across the cut at +-pi are close on the circle.
  EXPECT_NEAR(takeoff_statistics(std::vector<double>{3.13, -3.13, 3.13, -3.13}).quantile_rad[0],
              2 * kPi - 6.26, 1e-12);
}

TEST(MotionClassifier, SolidOrAFlightLongerThanTheWindow) {
  std::vector<std::pair<double, double>> z;
  for (int j = 0; j < 64 * 16; ++j) z.emplace_back(j / 64.0, std::cos(2 * kPi * j / 64.0));
  const std::vector<double> none(16, NAN);
  EXPECT_EQ(classify_motion(z, 1.0, 16, none, 0.0).state, "solid");
  EXPECT_EQ(classify_motion(z, 1.0, 16, none, 0.0).evidence.measure, "takeoffs");
  // No take-off because one flight outlasts the window: not solid.
  const MotionVerdict v = classify_motion(z, 1.0, 16, none, 1.0);
  EXPECT_EQ(v.state, "aperiodic");
  EXPECT_EQ(v.evidence.measure, "airborne_fraction");
  // The inelastic ball at Gamma = 500: its flights last about Gamma / pi periods.
  EXPECT_EQ(ball_verdict(inelastic_ball_run(500.0, 400, 64), 64).state, "aperiodic");
}

}  // namespace

namespace {

TEST(ProfileClassifier, ConstructedProfiles) {
  double contrast = 0;
  // A settled bed: dense from the floor up, then the surface.
  EXPECT_EQ(shakedem::classify_profile({0.72, 0.83, 0.82, 0.81, 0.4, 0.01}, contrast), "");
  // A dense cluster on a dilute layer (density inversion).
  EXPECT_EQ(shakedem::classify_profile({0.10, 0.12, 0.30, 0.70, 0.75, 0.3}, contrast), "leidenfrost");
  EXPECT_NEAR(contrast, 0.10 / 0.75, 1e-15);
  // Dilute everywhere.
  EXPECT_EQ(shakedem::classify_profile({0.2, 0.15, 0.1, 0.05}, contrast), "gas");
  // Denser higher up but no dilute layer below (contrast above one half): not an inversion.
  EXPECT_EQ(shakedem::classify_profile({0.5, 0.6, 0.7, 0.8}, contrast), "");
  EXPECT_NEAR(contrast, 0.5 / 0.8, 1e-15);
}

// A bed that bounces: in flight its dense part hangs above an empty gap, when it lands it
// lies on the floor. Averaged over time it looks inverted; sample by sample it is
// inverted only while in flight.
TEST(ProfileClassifier, ABouncingBedIsNotInvertedWhenItLands) {
  const std::vector<double> flight{0.0, 0.02, 0.6, 0.8, 0.8, 0.3}, landed{0.8, 0.8, 0.8, 0.3, 0.0, 0.0};
  // Period 2, 8 samples a period: on the floor for 2 samples of every other period.
  shakedem::ProfileSamples own;
  std::vector<double> mean(flight.size(), 0.0);
  for (int j = 0; j < 16; ++j) {
    const std::vector<double>& now = j < 2 ? landed : flight;
    own.add(now);
    for (std::size_t k = 0; k < mean.size(); ++k) mean[k] += now[k] / 16.0;
  }
  double contrast = 0;
  EXPECT_EQ(shakedem::classify_profile(mean, contrast), "leidenfrost");  // the time average is fooled
  EXPECT_DOUBLE_EQ(own.inverted_fraction(), 14.0 / 16.0);
  EXPECT_EQ(shakedem::classify_profile(own), "");
  // A cluster floating on a gas that breathes with the drive: inverted in every sample.
  shakedem::ProfileSamples floating;
  for (int k = 0; k < 16; ++k) floating.add(k % 8 == 5 ? std::vector<double>{0.2, 0.25, 0.7, 0.8, 0.5, 0.1} : flight);
  EXPECT_DOUBLE_EQ(floating.inverted_fraction(), 1.0);
  EXPECT_DOUBLE_EQ(floating.peak_packing(), 0.8);
  EXPECT_EQ(shakedem::classify_profile(floating), "leidenfrost");
}

// A dense bed flying at phases that do not repeat: every average smears it below a gas's
// packing, while each sample's own densest bin stays dense.
TEST(ProfileClassifier, AGasIsDiluteAtEveryInstant) {
  std::vector<double> smeared(12, 0.0);
  shakedem::ProfileSamples own;
  for (int k = 0; k < 4; ++k) {  // a dense slab 3 bins thick at 4 heights
    std::vector<double> now(12, 0.0);
    for (int j = 0; j < 3; ++j) now[static_cast<std::size_t>(3 * k + j)] = 0.7;
    own.add(now);
    for (std::size_t j = 0; j < now.size(); ++j) smeared[j] += now[j] / 4.0;
  }
  double contrast = 0;
  EXPECT_EQ(shakedem::classify_profile(smeared, contrast), "gas");  // the average alone: 0.175
  EXPECT_DOUBLE_EQ(own.peak_packing(), 0.7);
  EXPECT_EQ(shakedem::classify_profile(own), "");
  // Dilute at every instant: a gas.
  shakedem::ProfileSamples dilute;
  for (int k = 0; k < 4; ++k) dilute.add({0.2, 0.15, 0.1 + 0.02 * k, 0.05});
  EXPECT_EQ(shakedem::classify_profile(dilute), "gas");
}

}  // namespace

// Undulations (states/classify.hpp) on constructed height profiles: a standing wave
// that reverses every period, noise, a pattern that stays, a reversing wave too small.
TEST(UndulationClassifier, ConstructedHeightProfiles) {
  constexpr double d = 0.01;  // mean diameter [m]
  const auto profiles = [&](double amplitude, double noise, bool reverse) {
    std::vector<std::vector<double>> h(64, std::vector<double>(50));
    unsigned seed = 7;
    for (std::size_t k = 0; k < h.size(); ++k)
      for (std::size_t j = 0; j < h[k].size(); ++j) {
        seed = seed * 1664525u + 1013904223u;
        const double r = (static_cast<double>(seed >> 8) / 16777216.0 - 0.5) * 2.0 * noise;
        const double sign = reverse && k % 2 ? -1.0 : 1.0;
        h[k][j] = 0.1 + sign * amplitude * std::cos(2.0 * std::numbers::pi * static_cast<double>(j) / 12.5) + r;
      }
    return h;
  };
  // a = 1 exactly; the rms of a cos is its amplitude / sqrt(2).
  const shakedem::Undulation wave = shakedem::undulation(profiles(d, 0.0, true));
  EXPECT_NEAR(wave.alternation, 1.0, 1e-12);
  EXPECT_NEAR(wave.amplitude_m, d / std::sqrt(2.0), 1e-12);
  EXPECT_TRUE(shakedem::classify_undulation(wave, d));
  // Noise alone: the alternation is about 0 (within a few 1 / sqrt(63 x 50)).
  const shakedem::Undulation noise = shakedem::undulation(profiles(0.0, d, false));
  EXPECT_LT(std::abs(noise.alternation), 0.1);
  EXPECT_FALSE(shakedem::classify_undulation(noise, d));
  // The wave in noise of half its amplitude still is one.
  EXPECT_TRUE(shakedem::classify_undulation(shakedem::undulation(profiles(d, 0.5 * d, true)), d));
  // A heap that stays: no deviation from the mean profile, no verdict.
  EXPECT_FALSE(shakedem::classify_undulation(shakedem::undulation(profiles(d, 0.0, false)), d));
  // A reversing wave of 0.1 d: below kUndulationMinAmplitude.
  const shakedem::Undulation small = shakedem::undulation(profiles(0.1 * d, 0.0, true));
  EXPECT_NEAR(small.alternation, 1.0, 1e-12);
  EXPECT_FALSE(shakedem::classify_undulation(small, d));
  // The whole bed a diameter higher every other period (its centre of mass at f/2) with
  // a small wave that stays: no wave reverses, the offset is taken out.
  auto lifted = profiles(0.1 * d, 0.0, false);
  for (std::size_t k = 1; k < lifted.size(); k += 2)
    for (double& v : lifted[k]) v += d;
  const shakedem::Undulation flat = shakedem::undulation(lifted);
  EXPECT_NEAR(flat.amplitude_m, 0.0, 1e-12);
  EXPECT_FALSE(shakedem::classify_undulation(flat, d));
  // Cells that never hold a grain (a cylinder's corners) change nothing.
  auto padded = profiles(d, 0.0, true);
  for (auto& h : padded) h.insert(h.end(), 30, 0.0);
  const shakedem::Undulation same = shakedem::undulation(padded);
  EXPECT_NEAR(same.alternation, 1.0, 1e-12);
  EXPECT_NEAR(same.amplitude_m, d / std::sqrt(2.0), 1e-12);
}
