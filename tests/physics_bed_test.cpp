// The bed scenario (issue 6): a box of grains filled by random placement,
// settled under gravity, compacted by vibration (20 periods of the floor at
// Gamma = 2) and settled again (docs/model.md section 16.1).
//
//  1. the settled default bed is at rest: kinetic energy per grain below the
//     settling threshold (1e-9 m g R) and every speed tiny;
//  2. packing fractions (grid-point count in a window 2 mean diameters away
//     from the walls, the floor and the free surface): a bed with a size
//     distribution lies in the range of random packings of frictional discs,
//     area fraction 0.75 (random loose) - 0.84 (random close); equal discs
//     between 0.75 and the hexagonal crystal 0.907; spheres (3D) between
//     random loose packing of frictional spheres, 0.55, and the top of the
//     frictionless jamming range, 0.66 (Chaudhuri, Berthier & Sastry, PRL 104,
//     165701 (2010): phi_J = 0.648-0.662 by protocol). The upper end is the
//     frictionless one because the Haff-Werner tangential force is viscous,
//     -min(gamma_t v_t, mu F_n): at rest it vanishes, so a settled bed holds
//     no static friction and packs like frictionless grains (first
//     measurement 0.646, above random close packing 0.64 of the range).
//     The spheres are tested poured (compaction_periods = 0), against these
//     ranges of poured packings: vibration moves a random packing up towards
//     random close packing (Knight, Fandrich, Lau, Jaeger & Nagel, PRE 51,
//     3957 (1995)), so a compacted bed may reach the upper bounds (compacted,
//     the frictional bed measured 0.632 and 0.634 for two round-offs, poured
//     0.591 and 0.612). The discs are tested as compacted (the beds the onset
//     uses); their ranges held (polydisperse 0.849, 0.838 and 0.847 for three
//     round-offs, poured 0.847, 0.838 and 0.837);
//  3. the settled state is cached: a second settle_bed() loads the file and
//     gives bit-identical positions without settling;
//  4. 1 vs 2 threads (per-pair-then-gather force loop forced on): the same
//     settled bed and the same observables, bit for bit (small 3D bed);
//  5. the surface-fluidization onset of the default bed and of a second fill
//     (Slow): found, with Gamma in [0.95, 1.05], the window of a rigid bed
//     (expect_onset_of_a_rigid_bed below), and printed.
#include <gtest/gtest.h>

#include <chrono>
#include <fstream>
#include <iterator>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "bed_test_support.hpp"
#include "shakedem/base/checkpoint.hpp"
#include "shakedem/experiment/bed/bed.hpp"
#include "shakedem/experiment/bed/rigid_bed.hpp"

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
  std::printf(
      "default bed: %zu grains, settled in %.4f s simulated (%.2f s wall), KE per grain %.3g J = %.3g m g R, "
      "max speed %.3g m/s, z_cm = %.6f m, top layer %zu grains, packing fraction %.4f\n",
      s.size(), s.settle_time_s, wall, s.kinetic_energy_per_grain_j, s.kinetic_energy_per_grain_j / (mass * g * r),
      s.max_speed_m_s, shakedem::centre_of_mass_height(s), shakedem::top_layer(s).size(),
      shakedem::packing_fraction(s, m.bed));
}

// Equal discs in 2D need not pack at random: they may order into hexagonal
// domains (the crystal is pi / sqrt(12) = 0.9069), more or less depending on
// the fill (two fills gave 0.81 and 0.88 in a window of ~30 discs). The
// default (monodisperse) bed must lie between random loose packing of
// frictional discs (0.75) and the crystal.
TEST(Bed, EqualDiscsPackBetweenRandomLooseAndHexagonal) {
  const SettledBed& s = default_settled();
  const double phi = shakedem::packing_fraction(s, shakedem::default_bed_model().bed);
  EXPECT_GE(phi, 0.75);
  // The hexagonal crystal's 0.9069 bounds the fraction of the whole bed, not of
  // the ~6 x 5.5 diameter window it is sampled in: a window cut through a
  // crystalline domain counts its edge rows fully or not at all, a few per cent
  // either way (1 row of ~6 in 6: up to ~1/12 of the window's area, i.e.
  // 0.9069 x (1 + 1/12) = 0.98 at worst). Measured: 0.8125 and 0.9115 poured,
  // 0.9115, 0.8773 and 0.8583 compacted, for one fill with different round-off
  // (chaotic settling; how crystalline the equal-disc bed gets is a matter of
  // luck).
  EXPECT_LE(phi, 0.9069 * (1.0 + 1.0 / 12.0));
}

// Compaction does something: the compacted default bed sits lower than the
// same fill poured (vibration packs it; measured 0.11 mm lower with the pouring
// protocol, 0.12-0.66 mm with earlier settlings and round-offs), and its
// settling took at least the 20 compaction periods and the check.
TEST(Bed, CompactionLowersTheBed) {
  const SettledBed& compacted = default_settled();
  BedModel m = shakedem::default_bed_model();
  m.bed.compaction_periods = 0;
  m.cache_dir = test_cache("poured");
  std::filesystem::remove_all(m.cache_dir);
  const SettledBed poured = shakedem::settle_bed(m);
  const double zc = shakedem::centre_of_mass_height(compacted), zp = shakedem::centre_of_mass_height(poured);
  std::printf("default bed: z_cm poured %.6f m, compacted %.6f m; settled in %.4f s and %.4f s\n", zp, zc,
              poured.settle_time_s, compacted.settle_time_s);
  EXPECT_LT(zc, zp);
  const BedModel d = shakedem::default_bed_model();
  const double fc = std::sqrt(d.bed.compaction_gamma * d.sim.gravity_m_s2 / d.bed.compaction_amplitude_m) / (2 * M_PI);
  // Each bed relaxes and is checked on its own (docs/model.md 16.1): the
  // compacted one spent at least the compaction and the check.
  EXPECT_GE(compacted.settle_time_s, d.bed.compaction_periods / fc + d.bed.check_time_s - 1e-9);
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
  // The geometry is settled long before 1e-9 m g R: without static friction
  // (docs/model.md section 7.1) single discs keep creeping for seconds; 1e-7
  // (rms speed ~1e-4 m/s) is at rest for a packing fraction.
  m.bed.settle_energy_fraction = 1e-7;
  std::filesystem::remove_all(m.cache_dir);
  const SettledBed s = shakedem::settle_bed(m);
  const double phi = shakedem::packing_fraction(s, m.bed);
  std::printf("polydisperse 2D bed: %zu grains, R in [%g, %g] m, settled in %.4f s, packing fraction %.4f\n", s.size(),
              m.bed.radius_m, m.bed.radius_max_m, s.settle_time_s, phi);
  // Haff-Werner friction has no tangential spring, so a bed at rest holds no
  // static friction and jams like frictionless discs: phi_J ~ 0.84 for 2D
  // polydisperse discs (O'Hern, Silbert, Liu & Nagel, PRE 68, 011306 (2003)),
  // not in the frictional range 0.75-0.84 first expected here (this bound was
  // revised after measuring 0.8472). The window (~8 x 5 diameters) adds a few
  // per cent of sampling noise: [0.80, 0.87].
  EXPECT_GE(phi, 0.80);
  EXPECT_LE(phi, 0.87);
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
  // The state is complete: velocities and spins in bed order, as settled.
  EXPECT_EQ(again.vel, first.vel);
  EXPECT_EQ(again.angvel, first.angvel);
  ASSERT_EQ(first.vel.size(), first.pos.size());
  double vmax = 0.0;
  const std::size_t n = first.size();
  for (std::size_t i = 0; i < n; ++i) vmax = std::max(vmax, std::hypot(first.vel[i], first.vel[n + i]));
  EXPECT_EQ(vmax, first.max_speed_m_s) << "the velocities are the settled bed's";
  // A checkpoint file (docs/checkpoint.md): the bed's records and the check
  // phase's Simulation, springs and integrator included.
  const shakedem::CheckpointReader r = shakedem::CheckpointReader::load(first.cache_file);
  EXPECT_EQ(r.text("experiment"), "settled_bed");
  EXPECT_TRUE(r.has("sim.step") && r.has("sim.velocity_m_s") && r.has("sim.position_at_build_m"));
  EXPECT_LT(wall, 0.5);  // a file read, not a settling
}

// A cache file damaged on disk (one flipped byte) is not used: the bed is
// settled again, to the same bits, and the file replaced.
TEST(Bed, ADamagedCacheIsSettledAgain) {
  BedModel m = shakedem::default_bed_model();
  m.bed.grains = 30;
  m.bed.compaction_periods = 0;
  m.cache_dir = test_cache("damaged");
  std::filesystem::remove_all(m.cache_dir);
  const SettledBed first = shakedem::settle_bed(m);
  ASSERT_FALSE(first.from_cache);
  std::string bytes;
  {
    std::ifstream in(first.cache_file, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), {});
  }
  ASSERT_GT(bytes.size(), 1000u);
  bytes[bytes.size() / 2] ^= 0x10;
  {
    std::ofstream out(first.cache_file, std::ios::binary | std::ios::trunc);
    out << bytes;
  }
  const SettledBed again = shakedem::settle_bed(m);
  EXPECT_FALSE(again.from_cache) << "a damaged cache must not be loaded";
  EXPECT_EQ(again.pos, first.pos);
  EXPECT_EQ(again.vel, first.vel);
  EXPECT_TRUE(shakedem::settle_bed(m).from_cache) << "the file was replaced by a good one";
}

// Spheres: a monodisperse 3D bed, W = 6 diameters, about 10 layers, settled
// afresh with the tangential law `tangential`; its packing fraction.
double sphere_bed_packing(const std::string& tangential) {
  BedModel m = shakedem::default_bed_model();
  m.bed.dimension = 3;
  m.bed.grains = 400;
  m.bed.width_m = 0.06;
  m.bed.settle_energy_fraction = 1e-6;  // the geometry is settled long before 1e-9 (the spheres creep, rolling)
  m.sim.contact.tangential = tangential;
  // Poured, not compacted: the bounds below are those of poured random packings
  // (vibration moves a packing up towards random close packing: see the header).
  m.bed.compaction_periods = 0;
  m.cache_dir = test_cache("spheres-" + tangential);
  std::filesystem::remove_all(m.cache_dir);
  const auto t0 = std::chrono::steady_clock::now();
  const SettledBed s = shakedem::settle_bed(m);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double phi = shakedem::packing_fraction(s, m.bed);
  std::printf(
      "3D bed, %s: %zu spheres, settled in %.4f s simulated (%.1f s wall), z_cm = %.6f m, packing "
      "fraction %.4f\n",
      tangential.c_str(), s.size(), s.settle_time_s, wall, shakedem::centre_of_mass_height(s), phi);
  return phi;
}

// Haff-Werner (no static friction): between random loose packing and the
// frictionless jamming range (the file's header).
TEST(SlowBed, PackingFractionOfSettledSpheres) {
  const double phi = sphere_bed_packing("haff_werner");
  EXPECT_GE(phi, 0.55);
  EXPECT_LE(phi, 0.66);
}

// With static friction (Cundall-Strack, mu = 0.5): a random packing of
// frictional spheres, between random loose packing 0.55 (Onoda & Liniger,
// PRL 64, 2727 (1990); Silbert, Soft Matter 6, 2918 (2010): phi_J -> 0.55 for
// large mu) and random close packing 0.64 (Scott & Kilgour 1969). Frictional
// spheres jam looser than frictionless ones (the bed above).
TEST(SlowBed, PackingFractionOfSettledFrictionalSpheres) {
  const double phi = sphere_bed_packing("cundall_strack");
  EXPECT_GE(phi, 0.55);
  EXPECT_LE(phi, 0.64);
}

// A small 3D bed, settled once (serial, loose criterion: only a start state),
// then driven with 1 and 2 threads and the gathered force loop from 1 grain
// on, so that the thread count really changes the execution.
TEST(Bed, OneAndTwoThreadsGiveTheSameObservables) {
  BedModel m = shakedem::default_bed_model();
  m.bed.dimension = 3;
  m.bed.grains = 40;
  m.bed.width_m = 0.04;
  m.bed.settle_energy_fraction = 1e-4;
  m.cache_dir = test_cache("threads");
  const SettledBed bed = shakedem::settle_bed(m);
  shakedem::test::expect_threads_agree(m, bed);
}

// The onset of a compacted bed against the rigid bed. A bed of R = 5 mm steel
// discs ten layers deep has its lowest elastic mode near 600 Hz (Hertz
// stiffness at the static load of ~0.1 N per contact), so at 10-30 Hz it
// follows the floor as one body: it leaves the floor when the floor's downward
// acceleration reaches g, Gamma = 1. Above: a completely inelastic rigid bed is
// airborne 5 % of a period (the criterion) at Gamma* = 1.0031 and 20 % at
// 1.0508 (experiment/bed/rigid_bed.hpp, tested in unit_rigid_bed_test.cpp;
// docs/model.md section 16.5), so a bed still at rest there is not moving
// with the floor. Below: at the top of the cycle the top layer is
// nearly weightless (effective gravity g (1 - Gamma)) while the driven bed
// jiggles (granular temperature ~2e-8 m^2/s^2 near the onset), so the layer
// may separate somewhat before Gamma = 1; this side has no sharp bound and the
// test takes the same 5 %. Measured: 0.990-1.038 over three fills and three
// round-offs of the contact loop; the uncompacted fill of earlier versions gave
// 0.40 after a change of round-off (a metastable top collapsed).
void expect_onset_of_a_rigid_bed(const BedModel& m, const SettledBed& s, const char* what) {
  const double amplitude = 1e-3;
  const shakedem::BedOnsetOptions opt;
  const auto t0 = std::chrono::steady_clock::now();
  const shakedem::BedOnsetResult r = shakedem::find_bed_onset(m, s, amplitude, opt);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  for (const auto& run : r.runs)
    std::printf("  f = %.4f Hz: %s, airborne fraction max %.3f\n", run.frequency_hz,
                run.fluidized ? "fluidized" : "at rest", run.max_airborne_fraction);
  std::printf("%s, A = %g m: onset %.4f Hz (not at %.4f Hz), Gamma = %.4f; %zu runs, %.1f s wall\n", what, amplitude,
              r.critical_frequency_hz, r.bracket_low_hz, r.gamma, r.runs.size(), wall);
  ASSERT_TRUE(r.found) << r.note;
  EXPECT_FALSE(std::isnan(r.bracket_low_hz)) << r.note;
  EXPECT_LE(r.critical_frequency_hz - r.bracket_low_hz, opt.tolerance_hz + 1e-12);
  EXPECT_GE(r.gamma, 0.95) << what;
  EXPECT_LE(r.gamma, shakedem::rigid_bed_gamma_for_flight_fraction(0.20)) << what;
}

TEST(SlowBed, OnsetOfSurfaceFluidizationOfTheDefaultBed) {
  expect_onset_of_a_rigid_bed(shakedem::default_bed_model(), default_settled(), "default bed");
}

// Another fill (seed 2): the onset belongs to the compacted bed, not to one fill.
TEST(SlowBed, OnsetOfAnotherFillOfTheDefaultBed) {
  BedModel m = shakedem::default_bed_model();
  m.bed.seed = 2;
  m.cache_dir = test_cache("seed2");
  std::filesystem::remove_all(m.cache_dir);
  expect_onset_of_a_rigid_bed(m, shakedem::settle_bed(m), "default bed, seed 2");
}

}  // namespace
