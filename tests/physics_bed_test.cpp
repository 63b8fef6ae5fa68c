// The bed scenario (issue 6): a box of grains filled by random placement and
// settling under gravity.
//
//  1. the settled default bed is at rest: kinetic energy per grain below the
//     settling threshold (1e-9 m g R) and every speed tiny;
//  2. its packing fraction (grid-point count in a window 2 mean diameters away
//     from the walls, the floor and the free surface) lies in the range of
//     random packings of frictional discs, area fraction 0.75-0.84 (2D; the
//     hexagonal crystal is 0.907, random loose packing of frictional discs
//     ~0.76-0.78, random close packing ~0.82-0.84); in 3D of frictional
//     spheres 0.55 (random loose) - 0.64 (random close);
//  3. the settled state is cached: a second settle_bed() loads the file and
//     gives bit-identical positions without settling;
//  4. the surface-fluidization onset of the default bed (Slow).
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include <gtest/gtest.h>

#include "shakedem/experiment/bed.hpp"

namespace {

using shakedem::BedModel;
using shakedem::SettledBed;

std::filesystem::path test_cache(const std::string& name) {
  return std::filesystem::path(::testing::TempDir()) / ("shakedem_bed_" + name);
}

// The default bed settled once for this process (a fresh cache folder: really settled).
const SettledBed& default_settled(double* wall_s = nullptr) {
  static double wall = 0;
  static const SettledBed s = [] {
    BedModel m = shakedem::default_bed_model();
    m.cache_dir = test_cache("default");
    std::filesystem::remove_all(m.cache_dir);
    const auto t0 = std::chrono::steady_clock::now();
    SettledBed out = shakedem::settle_bed(m);
    wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return out;
  }();
  if (wall_s) *wall_s = wall;
  return s;
}

TEST(Bed, SettledDefaultBedIsAtRest) {
  double wall = 0;
  const SettledBed& s = default_settled(&wall);
  const BedModel m = shakedem::default_bed_model();
  const double r = m.bed.radius_m, g = m.sim.gravity_m_s2;
  const double mass = 4.0 / 3.0 * M_PI * r * r * r * m.bed.material.density_kg_m3;
  EXPECT_FALSE(s.from_cache);
  const double threshold = m.bed.settle_energy_fraction * mass * g * r;
  EXPECT_LT(s.kinetic_energy_per_grain_j, threshold);
  // All of the bed's kinetic energy in one grain bounds its speed: sqrt(2 N threshold / m).
  EXPECT_LT(s.max_speed_m_s, std::sqrt(2.0 * static_cast<double>(s.size()) * threshold / mass));
  std::printf("default bed: %zu grains, settled in %.4f s simulated (%.2f s wall), KE per grain %.3g J = %.3g m g R, "
              "max speed %.3g m/s, z_cm = %.6f m, top layer %zu grains, packing fraction %.4f\n",
              s.size(), s.settle_time_s, wall, s.kinetic_energy_per_grain_j,
              s.kinetic_energy_per_grain_j / (mass * g * r), s.max_speed_m_s, shakedem::centre_of_mass_height(s),
              shakedem::top_layer(s).size(), shakedem::packing_fraction(s, m.bed.width_m));
}

// Equal discs in 2D do not pack at random: they order into hexagonal
// domains (the crystal is pi / sqrt(12) = 0.9069). The default (monodisperse)
// bed must lie between random close packing (0.82) and the crystal.
TEST(Bed, EqualDiscsPackBetweenRandomCloseAndHexagonal) {
  const SettledBed& s = default_settled();
  const double phi = shakedem::packing_fraction(s, shakedem::default_bed_model().bed.width_m);
  EXPECT_GE(phi, 0.82);
  EXPECT_LE(phi, 0.9069);
}

// A size distribution (radii uniform in [R, 1.4 R], the usual ratio that
// suppresses 2D crystallization) gives a random packing of frictional discs:
// area fraction 0.75-0.84.
TEST(Bed, PolydisperseDiscsPackAtRandom) {
  BedModel m = shakedem::default_bed_model();
  m.bed.radius_max_m = 1.4 * m.bed.radius_m;
  m.bed.width_m = 20 * m.bed.radius_max_m;
  m.bed.grains = 150;
  m.cache_dir = test_cache("poly");
  std::filesystem::remove_all(m.cache_dir);
  const SettledBed s = shakedem::settle_bed(m);
  const double phi = shakedem::packing_fraction(s, m.bed.width_m);
  std::printf("polydisperse 2D bed: %zu grains, R in [%g, %g] m, settled in %.4f s, packing fraction %.4f\n",
              s.size(), m.bed.radius_m, m.bed.radius_max_m, s.settle_time_s, phi);
  EXPECT_GE(phi, 0.75);
  EXPECT_LE(phi, 0.84);
}

TEST(Bed, SecondSettleLoadsTheCacheBitIdentical) {
  const SettledBed& first = default_settled();
  BedModel m = shakedem::default_bed_model();
  m.cache_dir = test_cache("default");
  const auto t0 = std::chrono::steady_clock::now();
  const SettledBed again = shakedem::settle_bed(m);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_TRUE(again.from_cache);
  EXPECT_EQ(again.cache_file, first.cache_file);
  ASSERT_EQ(again.pos.size(), first.pos.size());
  for (std::size_t k = 0; k < first.pos.size(); ++k) ASSERT_EQ(again.pos[k], first.pos[k]) << k;
  for (std::size_t k = 0; k < first.radius.size(); ++k) ASSERT_EQ(again.radius[k], first.radius[k]) << k;
  EXPECT_EQ(again.settle_time_s, first.settle_time_s);
  EXPECT_EQ(again.max_speed_m_s, first.max_speed_m_s);
  EXPECT_LT(wall, 0.5);  // a file read, not a settling
}

}  // namespace
