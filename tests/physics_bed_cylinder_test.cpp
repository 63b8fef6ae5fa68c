// A 3D bed in a round container ([bed] container = "cylinder": the vertical
// cylinder wall of geometry/walls/cylinder.hpp, diameter W):
//  1. the fill and the settled bed lie inside the cylinder (every centre at
//     most R_c - R from the axis, up to the resting overlaps, micrometres);
//  2. the settled spheres pack as the box's do (physics_bed_test.cpp: between
//     random loose packing of frictional spheres, 0.55, and the top of the
//     frictionless jamming range, 0.66), measured in the disc 2 diameters
//     inside the wall;
//  3. 1 and 2 threads give the same observables bit for bit;
//  4. a cylinder is refused for a 2D bed, and the box's cache key is not
//     changed by the new key.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>

#include "bed_test_support.hpp"
#include "shakedem/experiment/bed/bed.hpp"

namespace {

using shakedem::BedModel;
using shakedem::SettledBed;

std::filesystem::path test_cache(const std::string& name) {
  return std::filesystem::path(::testing::TempDir()) / ("shakedem_cylinder_" + name);
}

BedModel cylinder_bed(int grains, double width_m) {
  BedModel m = shakedem::default_bed_model();
  m.bed.dimension = 3;
  m.bed.container = "cylinder";
  m.bed.grains = grains;
  m.bed.width_m = width_m;
  return m;
}

// The largest excess of a centre's distance from the axis over R_c - R_i [m].
double worst_outside(const SettledBed& s, const BedModel& m) {
  const std::size_t n = s.size();
  const double c = 0.5 * m.bed.width_m;
  double worst = -INFINITY;
  for (std::size_t i = 0; i < n; ++i) {
    const double r = std::hypot(s.pos[i] - c, s.pos[n + i] - c);
    worst = std::max(worst, r - (c - s.radius[i]));
  }
  return worst;
}

TEST(CylinderBed, TheFillLiesInsideTheCylinder) {
  const BedModel m = cylinder_bed(300, 0.06);
  const SettledBed fill = shakedem::random_fill(m.bed);
  ASSERT_EQ(fill.size(), 300u);
  EXPECT_LE(worst_outside(fill, m), 0.0);  // placed with the margin R_i: no overlap at all
}

TEST(CylinderBed, OneAndTwoThreadsGiveTheSameObservables) {
  BedModel m = cylinder_bed(40, 0.04);
  m.bed.settle_energy_fraction = 1e-4;  // only a start state
  m.cache_dir = test_cache("threads");
  const SettledBed bed = shakedem::settle_bed(m);
  // Resting overlaps of a few micrometres (Hertz, 5 mm steel under a few grains' weight): 1e-3 R bounds them.
  EXPECT_LE(worst_outside(bed, m), 1e-3 * m.bed.radius_m);
  shakedem::test::expect_threads_agree(m, bed);
}

TEST(SlowCylinderBed, SettledSpheresPackAsInTheBox) {
  BedModel m = cylinder_bed(400, 0.08);  // R_c = 8 diameters, about 7 layers
  m.bed.settle_energy_fraction = 1e-6;
  m.bed.compaction_periods = 0;  // poured, as the box's bounds are for poured packings
  m.cache_dir = test_cache("packing");
  std::filesystem::remove_all(m.cache_dir);
  const auto t0 = std::chrono::steady_clock::now();
  const SettledBed s = shakedem::settle_bed(m);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double phi = shakedem::packing_fraction(s, m.bed);
  std::printf(
      "3D bed in a cylinder of diameter %.3f m: %zu spheres settled in %.4f s simulated (%.1f s wall), "
      "packing fraction %.4f, worst excess over R_c - R %.3g m\n",
      m.bed.width_m, s.size(), s.settle_time_s, wall, phi, worst_outside(s, m));
  EXPECT_LE(worst_outside(s, m), 1e-3 * m.bed.radius_m);
  EXPECT_GE(phi, 0.55);
  EXPECT_LE(phi, 0.66);
}

TEST(CylinderBed, RefusedIn2DAndTheBoxKeepsItsCacheKey) {
  BedModel m = shakedem::default_bed_model();
  const std::string box_key = shakedem::bed_cache_key(m);
  m.bed.container = "cylinder";
  try {
    shakedem::validate(m.bed);
    FAIL() << "no ParameterError";
  } catch (const shakedem::ParameterError& e) {
    EXPECT_EQ(std::string(e.what()),
              "bed.container = cylinder: a cylinder needs dimension = 3 (a 2D bed lies in a box)");
  }
  m.bed.container = "round";
  EXPECT_THROW(shakedem::validate(m.bed), shakedem::ParameterError);
  m.bed.container = "box";
  EXPECT_EQ(shakedem::bed_cache_key(m), box_key);
  m.bed.dimension = 3;
  const std::string box3 = shakedem::bed_cache_key(m);
  m.bed.container = "cylinder";
  EXPECT_NE(shakedem::bed_cache_key(m), box3);
}

}  // namespace
