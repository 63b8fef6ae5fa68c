// The pattern of a 3D layer from its surface height field (docs/model.md
// section 18.7): flat, stripes, squares, hexagons or disordered, its period in
// drive periods and its wavelength, as Bizon et al. (PRL 80, 57 (1998)) and
// Melo, Umbanhowar & Swinney (PRL 72, 172 (1994); PRL 75, 3838 (1995)) name them.
//
// Input: the height field h_k(x, y) (observe/height_field.hpp) at one drive
// phase of each observed period k = 0 .. K-1. The steps, each with its reason:
//  1. d_k = h_k - <h>_k, less its mean over the cells. The time mean holds what
//     stands still (the walls' menisci, a heap); a subharmonic pattern has none.
//  2. The field's repetition, rho(l) = sum_k d_k . d_{k+l} / sum_k d_k . d_k over
//     the pairs of periods l apart. A pattern at f/2 reverses every period
//     (rho(1) = -1, rho(2) = 1), one at f/4 every two (rho(2) = -1, rho(4) = 1);
//     incoherent fluctuations give 0. For a pattern of variance P under
//     incoherent noise of variance N, |rho| = P / (P + N).
//  3. The pattern's period n (2, then 4): the weaker of -rho(n/2) and rho(n)
//     (the coherence) must reach kPatternMinCoherence = 1/2, the pattern
//     holding at least as much of the field's variance as its noise (the
//     threshold undulations use, classify.hpp), and stand out of its own noise:
//     over kFlowBlocks blocks of whole periods, each block's rho, their mean
//     beyond t times their standard error, t Student's at the false-alarm
//     probability kConvectionFalseAlarm (as the convection verdict). Neither:
//     "flat" (no subharmonic pattern; the layer's motion may still double).
//  4. The pattern itself: the fields demodulated at its period, P = (1/K)
//     sum_k (-1)^k d_k at f/2; at f/4 the two quadratures with weights
//     (1, 0, -1, 0) and (0, 1, 0, -1), whose spectra add. Their 2D power
//     spectrum S(q) under a Hann window (the side walls make the field
//     non-periodic), q = (q_x, q_y) in cycles across the box. A flat field is
//     demodulated at f/2 all the same, for the point's picture (its ring is
//     not measured: no pattern has one).
//  5. The dominant ring: |q| rounded, from 2 (at least two wavelengths across
//     the box, for a symmetry to be seen) to n / 2 (the grid's Nyquist
//     limit), the ring of the largest total power; wavelength = W / <|q|>, the
//     power-weighted mean over the modes within 1 of that ring.
//  6. Its symmetry from the angular harmonics of the power on the ring,
//     C_m = |sum S e^{i m theta}| / sum S (theta the wavevector's angle):
//     one pair of peaks (stripes) gives C_2 = 1; two at 90 degrees (squares)
//     C_2 = 0, C_4 = 1; three at 60 degrees (hexagons) C_2 = C_4 = 0, C_6 = 1.
//     The first of C_2, C_4, C_6 that reaches kPatternMinOrder = 1/2, halfway
//     from an isotropic ring (0) to a perfect lattice (1), names it: stripes,
//     squares, hexagons; none: "disordered" (a coherent pattern with no order).
// The criterion and its constants are shakedem's, fixed before any comparison.
#pragma once

#include <cmath>
#include <complex>
#include <cstddef>
#include <numbers>
#include <string>
#include <vector>

#include "shakedem/experiment/states/classify.hpp"

namespace shakedem {

inline constexpr double kPatternMinCoherence = 0.5;  // [-]
inline constexpr double kPatternMinOrder = 0.5;      // [-]
inline constexpr int kPatternMinRing = 2;            // [cycles across the box]
inline constexpr std::size_t kPatternPhases = 4;     // the quarters of a period sampled (states.cpp) [-]

struct PatternVerdict {
  std::string pattern;        // flat, stripes, squares, hexagons, disordered; empty: not measured
  int period = 0;             // 2 or 4 drive periods; 0: none
  double wavelength_m = NAN;  // [m]
  double coherence = NAN;     // the weaker of -rho(n/2) and rho(n) of the period tested (2 when none) [-]
  double coherence_se = NAN;  // its blocks' standard error [-]
  double coherence_threshold = NAN;  // max(kPatternMinCoherence, t se) [-]
  double order2 = NAN, order4 = NAN, order6 = NAN;  // C_2, C_4, C_6 on the ring [-]
  double ring = NAN;          // <|q|> of the dominant ring [cycles across the box]
  double amplitude_m = NAN;   // rms of the demodulated pattern P [m]
  // The demodulated pattern P (f/4: its first quadrature) on the grid, and its power
  // spectrum S(q), q_x, q_y from -n/2 + 1 to n/2, row-major in q_y; both at
  // demodulated_period, the verdict's period or, for a flat field, 2 (for its picture).
  int demodulated_period = 0;    // 2 or 4; 0: not measured
  std::vector<double> field;     // [m]
  std::vector<double> spectrum;  // [m^2]
};

namespace pattern_detail {

// d_k: each field less the fields' time mean and its own mean over the cells.
inline std::vector<std::vector<double>> deviations(const std::vector<std::vector<double>>& h) {
  std::vector<std::vector<double>> d = h;
  if (h.empty()) return d;
  const std::size_t cells = h[0].size();
  std::vector<double> mean(cells, 0.0);
  for (const auto& f : h)
    for (std::size_t c = 0; c < cells; ++c) mean[c] += f[c] / static_cast<double>(h.size());
  for (auto& f : d) {
    double offset = 0;
    for (std::size_t c = 0; c < cells; ++c) offset += (f[c] - mean[c]) / static_cast<double>(cells);
    for (std::size_t c = 0; c < cells; ++c) f[c] -= mean[c] + offset;
  }
  return d;
}

inline double dot(const std::vector<double>& a, const std::vector<double>& b) {
  double s = 0;
  for (std::size_t c = 0; c < a.size(); ++c) s += a[c] * b[c];
  return s;
}

// rho(lag) over the periods [first, last) (pairs within them); NaN: no pair.
inline double repetition(const std::vector<std::vector<double>>& d, std::size_t lag, std::size_t first,
                         std::size_t last) {
  double num = 0, den = 0;
  for (std::size_t k = first; k + lag < last; ++k) num += dot(d[k], d[k + lag]), den += dot(d[k], d[k]);
  return den > 0 ? num / den : NAN;
}

// The coherence of period n: min(-rho(n/2), rho(n)), over the window and its blocks' noise.
struct Coherence {
  double value = NAN, se = NAN, threshold = NAN;
  bool holds() const { return value >= threshold; }
};

inline Coherence coherence(const std::vector<std::vector<double>>& d, std::size_t n) {
  Coherence c;
  const std::size_t periods = d.size();
  const auto of = [&](std::size_t first, std::size_t last) {
    return std::min(-repetition(d, n / 2, first, last), repetition(d, n, first, last));
  };
  c.value = of(0, periods);
  // Blocks of whole periods, each long enough for its pairs n apart.
  const std::size_t blocks = std::min<std::size_t>(kFlowBlocks, periods / (2 * n));
  std::vector<double> v;
  for (std::size_t b = 0; b < blocks; ++b) {
    const double x = of(b * periods / blocks, (b + 1) * periods / blocks);
    if (std::isfinite(x)) v.push_back(x);
  }
  if (v.size() < 3) return c;
  double mean = 0, ss = 0;
  for (double x : v) mean += x / static_cast<double>(v.size());
  for (double x : v) ss += (x - mean) * (x - mean);
  c.se = std::sqrt(ss / static_cast<double>(v.size() - 1) / static_cast<double>(v.size()));
  c.threshold = std::max(kPatternMinCoherence,
                         student_t_two_sided(kConvectionFalseAlarm, static_cast<int>(v.size()) - 1) * c.se);
  return c;
}

// |DFT|^2 of f (n x n, row-major in y) under a Hann window, added into s,
// indexed by q from -n/2 + 1 to n/2 in each direction.
inline void add_power(const std::vector<double>& f, std::size_t n, std::vector<double>& s) {
  using cd = std::complex<double>;
  std::vector<double> hann(n);
  for (std::size_t j = 0; j < n; ++j)
    hann[j] = 0.5 - 0.5 * std::cos(2.0 * std::numbers::pi * (static_cast<double>(j) + 0.5) / static_cast<double>(n));
  std::vector<cd> twiddle(n);
  for (std::size_t j = 0; j < n; ++j) twiddle[j] = std::polar(1.0, -2.0 * std::numbers::pi * static_cast<double>(j) / static_cast<double>(n));
  // Along x for every row, then along y for every column (the transform is separable).
  std::vector<cd> rows(n * n), out(n * n);
  for (std::size_t y = 0; y < n; ++y)
    for (std::size_t qx = 0; qx < n; ++qx) {
      cd acc{};
      for (std::size_t x = 0; x < n; ++x) acc += hann[x] * hann[y] * f[y * n + x] * twiddle[(qx * x) % n];
      rows[y * n + qx] = acc;
    }
  for (std::size_t qx = 0; qx < n; ++qx)
    for (std::size_t qy = 0; qy < n; ++qy) {
      cd acc{};
      for (std::size_t y = 0; y < n; ++y) acc += rows[y * n + qx] * twiddle[(qy * y) % n];
      out[qy * n + qx] = acc;
    }
  const auto half = static_cast<std::ptrdiff_t>(n / 2);
  for (std::size_t qy = 0; qy < n; ++qy)
    for (std::size_t qx = 0; qx < n; ++qx) {
      // Signed q in (-n/2, n/2], stored from index 0 at q = -n/2 + 1.
      auto sx = static_cast<std::ptrdiff_t>(qx), sy = static_cast<std::ptrdiff_t>(qy);
      if (sx > half) sx -= static_cast<std::ptrdiff_t>(n);
      if (sy > half) sy -= static_cast<std::ptrdiff_t>(n);
      const auto ix = static_cast<std::size_t>(sx + half - 1 + (n % 2)), iy = static_cast<std::size_t>(sy + half - 1 + (n % 2));
      s[iy * n + ix] += std::norm(out[qy * n + qx]) / static_cast<double>(n * n);
    }
}

// The fields demodulated at period n (2 or 4): P = (1/K) sum_k (-1)^k d_k at
// f/2; at f/4 the two quadratures with weights (1, 0, -1, 0) and (0, 1, 0, -1).
inline std::vector<std::vector<double>> demodulate(const std::vector<std::vector<double>>& d, int period) {
  const std::size_t cells = d.empty() ? 0 : d[0].size(), periods = d.size();
  std::vector<std::vector<double>> quadratures(period == 2 ? 1 : 2, std::vector<double>(cells, 0.0));
  for (std::size_t k = 0; k < periods; ++k)
    for (std::size_t q = 0; q < quadratures.size(); ++q) {
      const std::size_t phase = period == 2 ? k % 2 : (k + 4 - q) % 4;  // weight +1 at 0, -1 at 2 (f/2: at 1)
      const double weight = phase == 0 ? 1.0 : (period == 2 ? (phase == 1 ? -1.0 : 0.0) : (phase == 2 ? -1.0 : 0.0));
      if (weight != 0.0)
        for (std::size_t c = 0; c < cells; ++c) quadratures[q][c] += weight * d[k][c] / static_cast<double>(periods);
    }
  return quadratures;
}

// The dominant ring of a spectrum s (add_power's layout, n x n) and the
// angular harmonics on it; ring NaN if it holds no power.
struct Ring {
  double ring = NAN;                                // <|q|> [cycles across the box]
  double order2 = NAN, order4 = NAN, order6 = NAN;  // C_2, C_4, C_6 [-]
};

inline Ring dominant_ring(const std::vector<double>& spectrum, std::size_t n) {
  const auto half = static_cast<std::ptrdiff_t>(n / 2);
  const auto offset = half - 1 + static_cast<std::ptrdiff_t>(n % 2);
  std::vector<double> ring_power(static_cast<std::size_t>(half) + 1, 0.0);
  const auto each_mode = [&](auto&& use) {  // the half plane q_y > 0, or q_y = 0 and q_x > 0
    for (std::size_t iy = 0; iy < n; ++iy)
      for (std::size_t ix = 0; ix < n; ++ix) {
        const double qx = static_cast<double>(static_cast<std::ptrdiff_t>(ix) - offset);
        const double qy = static_cast<double>(static_cast<std::ptrdiff_t>(iy) - offset);
        if (qy < 0 || (qy == 0 && qx <= 0)) continue;
        use(qx, qy, spectrum[iy * n + ix]);
      }
  };
  each_mode([&](double qx, double qy, double s) {
    const auto r = static_cast<std::size_t>(std::lround(std::hypot(qx, qy)));
    if (r < ring_power.size()) ring_power[r] += s;
  });
  std::size_t best = kPatternMinRing;
  for (std::size_t r = kPatternMinRing; r < ring_power.size(); ++r)
    if (ring_power[r] > ring_power[best]) best = r;
  double sum = 0, sum_q = 0;
  std::complex<double> c2{}, c4{}, c6{};
  each_mode([&](double qx, double qy, double s) {
    const double q = std::hypot(qx, qy);
    if (std::abs(q - static_cast<double>(best)) >= 1.0) return;
    const double theta = std::atan2(qy, qx);
    sum += s, sum_q += s * q;
    c2 += s * std::polar(1.0, 2.0 * theta);
    c4 += s * std::polar(1.0, 4.0 * theta);
    c6 += s * std::polar(1.0, 6.0 * theta);
  });
  Ring out;
  if (!(sum > 0)) return out;
  out.ring = sum_q / sum;
  out.order2 = std::abs(c2) / sum, out.order4 = std::abs(c4) / sum, out.order6 = std::abs(c6) / sum;
  return out;
}

}  // namespace pattern_detail

// The verdict from the fields h[k] (each n x n cells of side cell_m [m]) at one drive phase.
inline PatternVerdict classify_pattern(const std::vector<std::vector<double>>& h, std::size_t n, double cell_m) {
  using namespace pattern_detail;
  PatternVerdict v;
  if (h.size() < 8 || n < 2 * kPatternMinRing || h[0].size() != n * n) return v;
  const std::vector<std::vector<double>> d = deviations(h);
  v.pattern = "flat";
  Coherence c = coherence(d, 2);
  if (!c.holds()) {
    const Coherence c4 = coherence(d, 4);
    if (c4.holds()) c = c4, v.period = 4;
  } else {
    v.period = 2;
  }
  v.coherence = c.value, v.coherence_se = c.se, v.coherence_threshold = c.threshold;
  // The demodulated pattern (f/4: two quadratures); a flat field at f/2, for its picture alone.
  v.demodulated_period = v.period == 0 ? 2 : v.period;
  std::vector<std::vector<double>> quadratures = demodulate(d, v.demodulated_period);
  v.field = quadratures[0];
  v.spectrum.assign(n * n, 0.0);
  for (const auto& f : quadratures) add_power(f, n, v.spectrum);
  if (v.period == 0) return v;
  v.amplitude_m = std::sqrt(dot(v.field, v.field) / static_cast<double>(n * n));
  const Ring ring = dominant_ring(v.spectrum, n);
  if (!std::isfinite(ring.ring)) return v;
  v.ring = ring.ring;
  v.wavelength_m = static_cast<double>(n) * cell_m / v.ring;
  v.order2 = ring.order2, v.order4 = ring.order4, v.order6 = ring.order6;
  v.pattern = v.order2 >= kPatternMinOrder   ? "stripes"
              : v.order4 >= kPatternMinOrder ? "squares"
              : v.order6 >= kPatternMinOrder ? "hexagons"
                                             : "disordered";
  return v;
}

}  // namespace shakedem
