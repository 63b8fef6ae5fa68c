// The pattern verdict (experiment/states/pattern.hpp) on fields whose pattern
// is known by construction, and the height field (observe/height_field.hpp)
// against sums done by hand.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <numbers>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "shakedem/experiment/states/pattern.hpp"
#include "shakedem/io/surface_csv.hpp"
#include "shakedem/observe/height_field.hpp"

namespace shakedem {
namespace {

constexpr std::size_t kN = 40;        // cells a side
constexpr double kCell = 2e-3;        // [m]
constexpr double kLevel = 5e-3;       // the layer's mean height [m]
constexpr int kPeriods = 64;

using Shape = std::function<double(double x, double y)>;  // x, y in cells

// h_k = level + sign(k) a shape(x, y) + white noise of rms sigma [m].
std::vector<std::vector<double>> fields(const Shape& shape, const std::function<double(int)>& sign, double a,
                                        double sigma, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, sigma);
  std::vector<std::vector<double>> h(kPeriods, std::vector<double>(kN * kN));
  for (int k = 0; k < kPeriods; ++k)
    for (std::size_t y = 0; y < kN; ++y)
      for (std::size_t x = 0; x < kN; ++x)
        h[k][y * kN + x] = kLevel + sign(k) * a * shape(x + 0.5, y + 0.5) + (sigma > 0 ? noise(rng) : 0.0);
  return h;
}

double wave(double q, double angle_deg, double x, double y) {
  const double t = angle_deg * std::numbers::pi / 180.0;
  return std::cos(2.0 * std::numbers::pi * q / kN * (x * std::cos(t) + y * std::sin(t)));
}

const auto kF2 = [](int k) { return k % 2 ? -1.0 : 1.0; };

TEST(Pattern, StripesAtHalfTheFrequency) {
  const PatternVerdict v =
      classify_pattern(fields([](double x, double y) { return wave(8, 0, x, y); }, kF2, 1e-3, 5e-4, 1), kN, kCell);
  EXPECT_EQ(v.pattern, "stripes");
  EXPECT_EQ(v.period, 2);
  // 8 wavelengths across 40 cells of 2 mm: 10 mm; the ring's mean within a tenth of a cycle.
  EXPECT_NEAR(v.ring, 8.0, 0.1);
  EXPECT_NEAR(v.wavelength_m, 10e-3, 0.15e-3);
  EXPECT_GT(v.order2, 0.9);
  // Pattern variance a^2 / 2 = 5e-7 over noise 2.5e-7: coherence P / (P + N) = 2/3.
  EXPECT_NEAR(v.coherence, 2.0 / 3.0, 0.05);
  EXPECT_NEAR(v.amplitude_m, 1e-3 / std::sqrt(2.0), 0.05e-3);
}

TEST(Pattern, SquaresAndHexagons) {
  const PatternVerdict sq = classify_pattern(
      fields([](double x, double y) { return wave(6, 0, x, y) + wave(6, 90, x, y); }, kF2, 1e-3, 5e-4, 2), kN, kCell);
  EXPECT_EQ(sq.pattern, "squares");
  EXPECT_EQ(sq.period, 2);
  EXPECT_LT(sq.order2, 0.2);
  EXPECT_GT(sq.order4, 0.8);
  const PatternVerdict hex = classify_pattern(
      fields([](double x, double y) { return wave(7, 0, x, y) + wave(7, 60, x, y) + wave(7, 120, x, y); }, kF2, 1e-3,
             5e-4, 3),
      kN, kCell);
  EXPECT_EQ(hex.pattern, "hexagons");
  EXPECT_EQ(hex.period, 2);
  EXPECT_LT(hex.order2, kPatternMinOrder);
  EXPECT_LT(hex.order4, kPatternMinOrder);
  EXPECT_NEAR(hex.ring, 7.0, 0.5);
}

TEST(Pattern, SquaresAtAQuarterOfTheFrequency) {
  // a, b, -a, -b: the field repeats with a sign after two periods.
  std::mt19937_64 rng(4);
  std::normal_distribution<double> noise(0.0, 5e-4);
  std::vector<std::vector<double>> h(kPeriods, std::vector<double>(kN * kN));
  for (int k = 0; k < kPeriods; ++k)
    for (std::size_t y = 0; y < kN; ++y)
      for (std::size_t x = 0; x < kN; ++x) {
        const double a = wave(5, 0, x + 0.5, y + 0.5) + wave(5, 90, x + 0.5, y + 0.5);
        const double b = wave(5, 0, x + 0.5, y + 0.5) - wave(5, 90, x + 0.5, y + 0.5);
        const double sign = (k / 2) % 2 ? -1.0 : 1.0;
        h[k][y * kN + x] = kLevel + sign * 1e-3 * (k % 2 ? b : a) + noise(rng);
      }
  const PatternVerdict v = classify_pattern(h, kN, kCell);
  EXPECT_EQ(v.period, 4);
  EXPECT_EQ(v.pattern, "squares");
  EXPECT_NEAR(v.ring, 5.0, 0.1);
}

TEST(Pattern, NoiseAStillDeformationAndAWeakPatternAreFlat) {
  // White noise alone, in 20 windows: never a pattern (the false alarm of the
  // t test is 1e-3 per window, and the coherence must reach 1/2 besides).
  for (unsigned seed = 10; seed < 30; ++seed) {
    const PatternVerdict v = classify_pattern(fields([](double, double) { return 0.0; }, kF2, 0.0, 5e-4, seed), kN, kCell);
    EXPECT_EQ(v.pattern, "flat") << seed;
    EXPECT_EQ(v.period, 0);
    EXPECT_LT(std::abs(v.coherence), 0.1) << seed;  // noise: about 1 / sqrt(cells periods) = 4e-4
  }
  // A deformation that stands still (a heap, the walls' menisci): removed with the time mean.
  const PatternVerdict still = classify_pattern(
      fields([](double x, double y) { return wave(4, 0, x, y); }, [](int) { return 1.0; }, 2e-3, 5e-4, 40), kN, kCell);
  EXPECT_EQ(still.pattern, "flat");
  // A pattern below its noise: P / (P + N) = 0.2 < 1/2 (a^2 / 2 = sigma^2 / 4).
  const PatternVerdict weak = classify_pattern(
      fields([](double x, double y) { return wave(8, 0, x, y); }, kF2, std::sqrt(0.5) * 5e-4, 5e-4, 41), kN, kCell);
  EXPECT_EQ(weak.pattern, "flat");
  EXPECT_NEAR(weak.coherence, 0.2, 0.03);
}

TEST(Pattern, ACoherentFieldWithoutOrderIsDisordered) {
  // A random smooth field that reverses every period: coherent, isotropic.
  std::mt19937_64 rng(50);
  std::uniform_real_distribution<double> angle(0.0, 360.0), phase(0.0, 2.0 * std::numbers::pi);
  std::vector<std::pair<double, double>> waves;
  for (int j = 0; j < 24; ++j) waves.emplace_back(angle(rng), phase(rng));
  const Shape blob = [&](double x, double y) {
    double s = 0;
    for (const auto& [a, ph] : waves) {
      const double t = a * std::numbers::pi / 180.0;
      s += std::cos(2.0 * std::numbers::pi * 6.0 / kN * (x * std::cos(t) + y * std::sin(t)) + ph);
    }
    return s / std::sqrt(12.0);
  };
  const PatternVerdict v = classify_pattern(fields(blob, kF2, 1e-3, 5e-4, 51), kN, kCell);
  EXPECT_EQ(v.period, 2);
  EXPECT_EQ(v.pattern, "disordered");
}

// The point's tables (io/surface_csv.hpp) hold the classifier's own numbers: the
// spectrum read back from surface_spectrum.csv has the verdict's dominant ring to
// the last bit (one source: the verdict's spectrum, written, not computed again),
// one row per bin and per cell; a flat field keeps its f/2 demodulation, no ring.
TEST(Pattern, TheWrittenSpectrumHasTheVerdictsRing) {
  StatePoint p;
  p.pattern = classify_pattern(fields([](double x, double y) { return wave(6, 30, x, y); }, kF2, 1e-3, 5e-4, 60), kN, kCell);
  ASSERT_EQ(p.pattern.pattern, "stripes");
  p.pattern_cell_m = kCell;
  p.surface_m.assign(kN * kN, 0.0);
  ASSERT_TRUE(has_surface(p));
  const auto rows = [](const std::string& csv, const std::string& header) {
    std::istringstream in(csv);
    std::vector<std::vector<double>> out;
    std::string line;
    bool seen = false;
    while (std::getline(in, line)) {
      if (line.starts_with("#")) continue;
      if (!seen) {
        EXPECT_EQ(line, header);
        seen = true;
        continue;
      }
      std::vector<double> f;
      std::istringstream cells(line);
      for (std::string c; std::getline(cells, c, ',');) f.push_back(std::stod(c));
      out.push_back(f);
    }
    return out;
  };
  const std::string csv = surface_spectrum_csv(p);
  const auto spectrum = rows(csv, kSurfaceSpectrumCsvHeader);
  ASSERT_EQ(spectrum.size(), kN * kN);
  std::vector<double> power;
  for (const auto& r : spectrum) {
    ASSERT_EQ(r.size(), 3u);
    EXPECT_GE(r[0], -19.0);
    EXPECT_LE(r[0], 20.0);
    power.push_back(r[2]);
  }
  EXPECT_EQ(spectrum.front()[0], -19.0);
  EXPECT_EQ(spectrum.back()[1], 20.0);
  const pattern_detail::Ring ring = pattern_detail::dominant_ring(power, kN);
  EXPECT_EQ(ring.ring, p.pattern.ring);
  EXPECT_EQ(ring.order2, p.pattern.order2);
  EXPECT_NEAR(ring.ring, 6.0, 0.1);
  EXPECT_NE(csv.find(fmt::format("dominant ring {} cycles across the box, wavelength {} m", p.pattern.ring,
                                 p.pattern.wavelength_m)),
            std::string::npos)
      << csv.substr(0, 600);
  const auto height = rows(surface_height_csv(p), kSurfaceHeightCsvHeader);
  ASSERT_EQ(height.size(), kN * kN);
  EXPECT_DOUBLE_EQ(height[kN + 2][0], 2.5 * kCell);  // cell (2, 1)'s centre
  EXPECT_DOUBLE_EQ(height[kN + 2][1], 1.5 * kCell);
  EXPECT_EQ(height[kN + 2][3], p.pattern.field[kN + 2]);

  const PatternVerdict flat = classify_pattern(fields([](double, double) { return 0.0; }, kF2, 0.0, 5e-4, 61), kN, kCell);
  ASSERT_EQ(flat.pattern, "flat");
  EXPECT_EQ(flat.demodulated_period, 2);
  EXPECT_EQ(flat.spectrum.size(), kN * kN);
  EXPECT_TRUE(std::isnan(flat.ring));
  EXPECT_TRUE(std::isnan(flat.amplitude_m));
}

TEST(HeightField, GrainsShareTheirVolumeBilinearly) {
  const HeightGrid g{4, 1e-3};
  std::vector<double> h(g.cells()), w(g.cells());
  // One grain at the centre of cell (1, 2): all its weight there; one between cells
  // (0, 0) and (1, 0): half each.
  const double x[] = {1.5e-3, 1.0e-3}, y[] = {2.5e-3, 0.5e-3}, z[] = {3e-3, 1e-3}, vol[] = {2.0, 1.0};
  height_field(g, 2, x, y, z, vol, h, w);
  EXPECT_DOUBLE_EQ(w[2 * 4 + 1], 2.0);
  EXPECT_DOUBLE_EQ(w[0], 0.5);
  EXPECT_DOUBLE_EQ(w[1], 0.5);
  EXPECT_DOUBLE_EQ(h[2 * 4 + 1], 3e-3);
  EXPECT_DOUBLE_EQ(h[0], 1e-3);
  double total = 0;
  for (double v : w) total += v;
  EXPECT_DOUBLE_EQ(total, 3.0);  // every grain's volume, once
  // The empty cells take the held cells' mean, (3 + 1 + 1) / 3 mm.
  EXPECT_DOUBLE_EQ(h[15], 5e-3 / 3.0);
}

}  // namespace
}  // namespace shakedem
