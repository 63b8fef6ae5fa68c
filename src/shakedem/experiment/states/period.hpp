// The temporal period of a driven system from one observed series z(t) (the
// centre of mass height of a column or bed, the inelastic ball's height), by its
// periodogram against the window's own noise (docs/model.md section 18.2).
//
// The window holds P drive periods (frequency f) sampled at times t_j; the series
// is detrended (its least-squares line removed) and its Fourier amplitudes taken
// at the window's Fourier frequencies nu_m = m f / P:
//   c_m = (2 / M) sum_j x_j exp(-i 2 pi nu_m t_j)       [unit of z]
// A motion of period n drive periods has lines only at multiples of f/n. The lines
// tested are at multiples of f/N, N the largest of 8, 4, 2 that divides P with at
// least 4 bins between two lines (N = 1 for P = 4: no subharmonic is tested); the
// bins between them are the noise.
//   - The family of divisor n' (2, 4, 8; n' <= N): the lines at the odd multiples
//     of f/n' below f (f/2; f/4, 3f/4; f/8 .. 7f/8), which a motion of period n'
//     has and one of a period dividing n'/2 lacks.
//   - A line's noise floor: the median |c_m|^2 of the non-line bins of a band
//     symmetric about it, up to 2 line spacings each side (fewer near 0 or the
//     Nyquist bin). For Gaussian noise whose spectrum is flat over the band, the
//     ordinates are independent and exponential, and for the k-th smallest X_(k)
//     of K of them, by Renyi's representation X_(k) = sum_{i<=k} E_i / (K - i + 1),
//       Prob(|c|^2 > q X_(k)) = prod_{i=1}^{k} (K - i + 1) / (K - i + 1 + q),
//     exactly, whatever K: q is the root where this equals the line's false-alarm
//     probability (q -> ln(1/alpha) / ln 2 = 9.97 for alpha = 1e-3 as K grows).
//   - A family is significant when one of its L lines exceeds its q, each line
//     at alpha = kLineFalseAlarm / L (Bonferroni): the family's false alarm is at
//     most kLineFalseAlarm.
//   - The harmonic fraction: the variance of the lines at multiples of f/N over
//     the series' variance (Parseval: a line carries |c_m|^2 / 2). White noise puts
//     N / P of its variance there.
// The period: 0 (aperiodic, broadband) when the harmonic fraction is under
// kMinHarmonicFraction, else the largest n' whose family is significant, else 1.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <numbers>
#include <utility>
#include <vector>

namespace shakedem {

// The false-alarm probability of one family's test on Gaussian noise (shakedem's
// choice: one false period in a thousand tests) [-].
inline constexpr double kLineFalseAlarm = 1e-3;
// A motion is periodic when its period-N lines carry at least half of its variance:
// the repeating part is then the larger, whatever shape the rest has (shakedem's
// choice; white noise gives N / P, 0.125 at 64 periods) [-].
inline constexpr double kMinHarmonicFraction = 0.5;
// The longest period tested [drive periods].
inline constexpr int kMaxSpectralPeriod = 8;

// q with prod_{i=1}^{k} (K - i + 1) / (K - i + 1 + q) = alpha, k = ceil(K / 2): a
// line's power over the median of K exponential noise ordinates that noise exceeds
// with probability alpha (K >= 1, alpha in (0, 1)) [-].
inline double line_threshold(int noise_bins, double alpha) {
  const int k = (noise_bins + 1) / 2;
  const auto false_alarm = [&](double q) {
    double p = 1.0;
    for (int i = 1; i <= k; ++i) {
      const double m = noise_bins - i + 1;
      p *= m / (m + q);
    }
    return p;
  };
  double lo = 0.0, hi = 1.0;
  while (false_alarm(hi) > alpha) hi *= 2.0;
  for (int it = 0; it < 100; ++it) {
    const double mid = 0.5 * (lo + hi);
    (false_alarm(mid) > alpha ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

struct LineFamily {
  int divisor = 0;                // n': the odd multiples of f/n' below f
  bool tested = false;            // the window holds its lines and noise bins
  bool significant = false;
  // Its line with the largest power over threshold:
  double amplitude = NAN;         // |c| [unit of z]
  double noise = NAN;             // sqrt of its band's median |c_m|^2 [unit of z]
  double power_over_noise = NAN;  // |c|^2 / that median [-]
  double threshold = NAN;         // q, in the same unit [-]
  int noise_bins = 0;             // K
};

struct PeriodSpectrum {
  int line_divisor = 1;                 // N: lines at multiples of f/N
  std::array<LineFamily, 3> families;   // n' = 2, 4, 8
  double harmonic_fraction = NAN;       // [-]
  double noise_harmonic_fraction = NAN; // white noise's: N / P [-]
  int period = 0;                       // drive periods; 0 aperiodic (or too few samples)
};

// samples: (t, z) over exactly `periods` drive periods of frequency f (t in 1/f's unit).
inline PeriodSpectrum period_spectrum(const std::vector<std::pair<double, double>>& samples, double frequency,
                                      int periods) {
  PeriodSpectrum s;
  const std::size_t M = samples.size();
  if (M < 8 || periods < 1) return s;
  for (int n : {8, 4, 2})
    if (periods % n == 0 && periods / n >= 4) {
      s.line_divisor = n;
      break;
    }
  const int N = s.line_divisor, spacing = periods / N;
  // The least-squares line.
  double tm = 0, zm = 0;
  for (const auto& [t, z] : samples) tm += t, zm += z;
  tm /= static_cast<double>(M), zm /= static_cast<double>(M);
  double stt = 0, stz = 0;
  for (const auto& [t, z] : samples) stt += (t - tm) * (t - tm), stz += (t - tm) * (z - zm);
  const double slope = stt > 0 ? stz / stt : 0.0;
  std::vector<double> x(M);
  double mean_square = 0;
  for (std::size_t j = 0; j < M; ++j) {
    x[j] = samples[j].second - zm - slope * (samples[j].first - tm);
    mean_square += x[j] * x[j] / static_cast<double>(M);
  }
  const int last_bin = static_cast<int>(M / 2) - 1;
  // |c_m|^2, each bin once. The phase factor exp(-i w t_j) advances by one rotation a
  // sample (the samples are evenly spaced), taken afresh from t_j every kAnchor samples
  // so that its rounding stays near 1e-16 (a polar a sample cost a long window minutes).
  constexpr std::size_t kAnchor = 256;
  const double dt_sample = M > 1 ? (samples[M - 1].first - samples[0].first) / static_cast<double>(M - 1) : 0.0;
  std::vector<double> powers(static_cast<std::size_t>(last_bin) + 2, -1.0);
  const auto power = [&](int m) {
    double& cached = powers[static_cast<std::size_t>(m)];
    if (cached >= 0.0) return cached;
    const double w = 2.0 * std::numbers::pi * frequency * m / periods;
    const std::complex<double> step = std::polar(1.0, -w * dt_sample);
    std::complex<double> c{}, turn{};
    for (std::size_t j = 0; j < M; ++j) {
      turn = j % kAnchor == 0 ? std::polar(1.0, -w * samples[j].first) : turn * step;
      c += x[j] * turn;
    }
    return cached = std::norm(2.0 * c / static_cast<double>(M));
  };
  double harmonic = 0;
  for (int m = spacing; m <= last_bin; m += spacing) harmonic += 0.5 * power(m);
  s.harmonic_fraction = mean_square > 0 ? harmonic / mean_square : NAN;
  s.noise_harmonic_fraction = static_cast<double>(N) / periods;
  int longest = 1;
  for (std::size_t i = 0; i < s.families.size(); ++i) {
    LineFamily& fam = s.families[i];
    fam.divisor = 2 << i;
    if (fam.divisor > N) continue;
    const int lines = fam.divisor / 2;
    double best = -1;
    for (int j = 1; j < fam.divisor; j += 2) {
      const int m0 = j * periods / fam.divisor;
      const int band = std::min({2 * spacing, m0 - 1, last_bin - m0});
      std::vector<double> noise;
      for (int d = 1; d <= band; ++d)
        if (d % spacing != 0) noise.push_back(power(m0 - d)), noise.push_back(power(m0 + d));
      if (noise.empty()) continue;
      const auto k = static_cast<std::ptrdiff_t>((noise.size() + 1) / 2 - 1);
      std::nth_element(noise.begin(), noise.begin() + k, noise.end());
      const double floor = noise[static_cast<std::size_t>(k)], p = power(m0);
      const double q = line_threshold(static_cast<int>(noise.size()), kLineFalseAlarm / lines);
      const double ratio = floor > 0 ? p / floor : (p > 0 ? INFINITY : 0.0);
      fam.tested = true;
      if (ratio / q > best) {
        best = ratio / q;
        fam.amplitude = std::sqrt(p), fam.noise = std::sqrt(floor), fam.power_over_noise = ratio, fam.threshold = q;
        fam.noise_bins = static_cast<int>(noise.size());
      }
    }
    fam.significant = fam.tested && best > 1.0;
    if (fam.significant) longest = fam.divisor;
  }
  s.period = s.harmonic_fraction >= kMinHarmonicFraction ? longest : 0;
  return s;
}

}  // namespace shakedem
