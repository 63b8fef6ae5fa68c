// The period verdict from a series' periodogram (experiment/states/period.hpp) on
// synthetic series: periodic signals of period 1, 2 and 4 in Gaussian noise, broadband
// noise and a chaotic (logistic-map) modulation, the false-alarm rate on pure noise
// against its design value, and the completely inelastic ball's own height either side
// of its period doubling at Gamma = sqrt(pi^2 + 4) = 3.724.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <utility>
#include <vector>

#include "shakedem/experiment/states/classify.hpp"
#include "shakedem/experiment/states/inelastic_ball.hpp"
#include "shakedem/experiment/states/period.hpp"

namespace {

using namespace shakedem;
constexpr double kPi = std::numbers::pi;

// P periods of f = 1, S samples a period, of signal(t) plus Gaussian noise of rms sigma.
template <class F>
std::vector<std::pair<double, double>> series(int periods, int samples, double sigma, unsigned seed, F signal) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, sigma);
  std::vector<std::pair<double, double>> z;
  for (int j = 0; j < periods * samples; ++j) {
    const double t = static_cast<double>(j) / samples;
    z.emplace_back(t, signal(t) + noise(rng));
  }
  return z;
}

// A bouncing motion: the fundamental and a harmonic.
double bounce(double t) { return std::cos(2 * kPi * t) + 0.3 * std::cos(4 * kPi * t + 0.4); }

TEST(LineThreshold, ClosedFormAndItsLimit) {
  // One noise bin: Prob(I > q X) = 1 / (1 + q).
  EXPECT_NEAR(line_threshold(1, 1e-3), 999.0, 1e-6);
  // Three: the median X_(2), (3 / (3 + q)) (2 / (2 + q)) = alpha.
  const double q = line_threshold(3, 1e-2);
  EXPECT_NEAR(3.0 / (3.0 + q) * 2.0 / (2.0 + q), 1e-2, 1e-12);
  // Many bins: the median of exponentials is ln 2 of their mean, q -> ln(1 / alpha) / ln 2.
  EXPECT_NEAR(line_threshold(20001, 1e-3), std::log(1e3) / std::log(2.0), 0.02);
  EXPECT_GT(line_threshold(28, 1e-3), std::log(1e3) / std::log(2.0));  // a median of 28 is itself noisy
}

TEST(PeriodSpectrum, PeriodOneTwoAndFourInNoise) {
  for (unsigned seed = 1; seed <= 5; ++seed) {
    const auto one = series(64, 64, 0.1, seed, bounce);
    const auto two = series(64, 64, 0.1, seed, [](double t) { return bounce(t) + 0.1 * std::cos(kPi * t + 1.0); });
    const auto four = series(64, 64, 0.1, seed, [](double t) {
      return bounce(t) + 0.1 * std::cos(kPi * t + 1.0) + 0.05 * std::cos(1.5 * kPi * t + 0.3);
    });
    const PeriodSpectrum s1 = period_spectrum(one, 1.0, 64), s2 = period_spectrum(two, 1.0, 64),
                         s4 = period_spectrum(four, 1.0, 64);
    EXPECT_EQ(s1.line_divisor, 8);
    EXPECT_EQ(s1.period, 1) << seed;
    EXPECT_EQ(s2.period, 2) << seed;
    EXPECT_EQ(s4.period, 4) << seed;  // its f/4 family by the 3f/4 line
    EXPECT_GT(s1.harmonic_fraction, 0.9) << seed;
    EXPECT_NEAR(s1.noise_harmonic_fraction, 0.125, 1e-15);
    // The decided verdict carries its family: f/2 absent at period 1, f/4 absent at 2.
    std::vector<double> takeoffs(64, -1.0);
    const MotionVerdict v1 = classify_motion(one, 1.0, 64, takeoffs, 0.5),
                        v2 = classify_motion(two, 1.0, 64, takeoffs, 0.5);
    EXPECT_EQ(v1.state, "bouncing");
    EXPECT_EQ(v1.evidence.measure, "f2_line_m");
    EXPECT_LT(v1.evidence.value, v1.evidence.threshold);
    EXPECT_EQ(v2.evidence.measure, "f4_line_m");
    EXPECT_GT(s2.families[0].power_over_noise, s2.families[0].threshold);
    // The f/2 line's amplitude: 0.1 (the noise adds sigma sqrt(2 / M) = 2e-3 rms).
    EXPECT_NEAR(s2.families[0].amplitude, 0.1, 0.01) << seed;
    // The noise floor: sqrt(median |c|^2) = sigma sqrt(4 ln 2 / M) for white noise.
    EXPECT_NEAR(s2.families[0].noise, 0.1 * std::sqrt(4 * std::log(2.0) / 4096), 1e-3) << seed;
  }
}

TEST(PeriodSpectrum, PeriodEightAtTheLongestTested) {
  const auto eight = series(64, 32, 0.05, 7, [](double t) { return bounce(t) + 0.1 * std::cos(0.25 * kPi * t); });
  EXPECT_EQ(period_spectrum(eight, 1.0, 64).period, 8);
  const MotionVerdict v = classify_motion(eight, 1.0, 64, std::vector<double>(64, -1.0), 0.5);
  EXPECT_EQ(v.evidence.measure, "f8_line_m");
  EXPECT_GT(v.evidence.value, v.evidence.threshold);
}

TEST(PeriodSpectrum, BroadbandIsAperiodic) {
  const auto noise = series(64, 64, 1.0, 3, [](double) { return 0.0; });
  const PeriodSpectrum s = period_spectrum(noise, 1.0, 64);
  EXPECT_EQ(s.period, 0);
  EXPECT_NEAR(s.harmonic_fraction, 0.125, 0.03);  // white noise: N / P
  // A chaotic amplitude from period to period: x_{k+1} = 4 x_k (1 - x_k), the bounce scaled
  // by x_k - 1/2 (uncorrelated from one period to the next, mean zero).
  std::vector<double> x{0.1234};
  for (int k = 0; k < 64; ++k) x.push_back(4 * x.back() * (1 - x.back()));
  const auto chaos = series(64, 64, 0.01, 4, [&](double t) {
    return (x[static_cast<std::size_t>(t)] - 0.5) * bounce(t);
  });
  const MotionVerdict v = classify_motion(chaos, 1.0, 64, std::vector<double>(64, -1.0), 0.5);
  EXPECT_EQ(v.state, "aperiodic");
  EXPECT_EQ(v.evidence.measure, "harmonic_fraction");
  EXPECT_LT(v.evidence.value, kMinHarmonicFraction);
}

TEST(PeriodSpectrum, ShortWindowsTestWhatTheyHold) {
  // 16 periods: lines every f/4 (4 bins apart); 8: every f/2; 4: none.
  const auto two = [](int periods) {
    return series(periods, 64, 0.02, 5, [](double t) { return bounce(t) + 0.2 * std::cos(kPi * t); });
  };
  EXPECT_EQ(period_spectrum(two(16), 1.0, 16).line_divisor, 4);
  EXPECT_EQ(period_spectrum(two(16), 1.0, 16).period, 2);
  EXPECT_EQ(period_spectrum(two(8), 1.0, 8).line_divisor, 2);
  EXPECT_EQ(period_spectrum(two(8), 1.0, 8).period, 2);
  const PeriodSpectrum s4 = period_spectrum(two(4), 1.0, 4);
  EXPECT_EQ(s4.line_divisor, 1);
  EXPECT_FALSE(s4.families[0].tested);
}

// Each family's false alarms on Gaussian white noise over many windows: the design is
// kLineFalseAlarm = 1e-3 per family. 2000 windows x 3 families: 6 expected; Poisson(6)
// lies in [1, 14] with probability 0.99. The naive threshold ln(1000) / ln 2 = 9.97 x
// the median (the median of 28 bins taken as exact) gives several times more on the
// f/2 line alone.
TEST(SlowPeriodSpectrum, FalseAlarmRateOnNoiseIsTheDesignOne) {
  int alarms = 0, tests = 0, naive = 0;
  for (unsigned seed = 0; seed < 2000; ++seed) {
    const PeriodSpectrum s = period_spectrum(series(64, 16, 1.0, 1000 + seed, [](double) { return 0.0; }), 1.0, 64);
    naive += s.families[0].power_over_noise > std::log(1e3) / std::log(2.0);
    for (const LineFamily& f : s.families) {
      ASSERT_TRUE(f.tested);
      ++tests;
      alarms += f.significant;
    }
  }
  std::printf("false alarms: %d of %d family tests (design %g: %g expected); the naive threshold on the f/2 "
              "line: %d of 2000\n",
              alarms, tests, kLineFalseAlarm, kLineFalseAlarm * tests, naive);
  EXPECT_GT(naive, 4);  // 2 expected at the design rate
  EXPECT_GE(alarms, 1);
  EXPECT_LE(alarms, 14);
}

// The ball's height over its last 64 periods (64 samples a period) after 400.
MotionVerdict ball(double gamma) {
  const InelasticBallRun r = inelastic_ball_run(gamma, 400, 64);
  std::vector<std::pair<double, double>> z;
  for (std::size_t j = r.height.size() - 64 * 64; j < r.height.size(); ++j)
    z.emplace_back(static_cast<double>(j) / 64.0, r.height[j]);
  return classify_motion(z, 1.0, 64, std::vector<double>(r.takeoff_phase_rad.end() - 64, r.takeoff_phase_rad.end()),
                         0.5);
}

TEST(PeriodSpectrum, TheInelasticBallDoublesAtItsClosedForm) {
  // sqrt(pi^2 + 4) = 3.724: period 1 below, 2 above (the map's multipliers at 3.65 and
  // 3.8, -0.86 and -1.2: the deviations decay within the 336 periods before the window,
  // or grow to the 2-cycle). Period 4 at 6.8 (the map's own number: 6.600 to 7.220).
  for (double gamma : {2.0, 3.0, 3.5, 3.65}) EXPECT_EQ(ball(gamma).period, 1) << gamma;
  for (double gamma : {3.8, 4.5, 6.0}) EXPECT_EQ(ball(gamma).period, 2) << gamma;
  EXPECT_EQ(ball(6.8).period, 4);
  EXPECT_EQ(ball(4.5).state, "bouncing");
}

}  // namespace
