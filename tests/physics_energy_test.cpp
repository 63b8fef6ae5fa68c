// Energy conservation: an elastic (A_d = 0), frictionless gas of 30 steel discs
// in a 2D box of four fixed walls, without gravity, over ~500 collisions.
// Total energy = kinetic + elastic_energy() (the Hertz energy (2/5) rho xi^(5/2)
// of every contact, grain-grain and grain-wall).
//
// Tolerance from the step size. Between contacts the motion is uniform, which
// Gear-5 integrates exactly. A Hertz contact is not smooth where it starts and
// ends (F ~ xi^(3/2) ~ t^(3/2)), which limits the per-collision error of a
// polynomial integrator to order (dt/t_c)^(5/2) of the colliding pair's energy
// (t_c the contact time at that collision's normal speed; the head-on test in
// physics_restitution_test.cpp measures 0.05 (dt/t0)^(5/2) = (dt/t_c)^(5/2)
// with t_c = 3.218 t0). The test adds, for each collision it sees begin,
//   (dt / t_c(v_n))^(5/2) x (energy of the grains involved) / (total energy)
// and requires the energy deviation, sampled every 10 steps (several times per
// contact, so mid-contact energies are checked too), to stay inside that
// budget. Errors of different collisions partly cancel, so the measured drift
// is well inside it (see the printed numbers).
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

#include "shakedem/engine/simulation.hpp"

namespace {

using shakedem::Simulation;
using shakedem::Vec;

constexpr double kRadius = 12.5e-3;
constexpr double kBox = 0.25;  // m, side of the square box [0, L]^2
constexpr int kCols = 6, kRows = 5;

// Elastic Hertz contact time 3.2180655 (m_eff / rho)^(2/5) v^(-1/5).
double hertz_contact_time(double rho, double m_eff, double v) {
  return 3.2180655 * std::pow(m_eff / rho, 0.4) * std::pow(v, -0.2);
}

TEST(Energy, ElasticFrictionlessGasConservesEnergy) {
  shakedem::SimulationOptions opt;
  opt.dt_s = 1e-6;
  opt.gravity_m_s2 = 0.0;
  opt.contact.normal = "hertz_brilliantov";
  opt.contact.dissipation_s = 0.0;
  opt.contact.tangential = "frictionless";
  opt.integrator = "gear5";
  opt.typical_speed_m_s = 3.0;  // largest possible relative speed 2 x 1.5 m/s
  Simulation<2> sim(opt);

  sim.add_wall(shakedem::horizontal_plate<2>("floor", 0.0));
  sim.add_wall(shakedem::plane_wall<2>("ceiling", shakedem::Vec<2>{{0.0, -1.0}}, -kBox));
  sim.add_wall(shakedem::side_wall<2>("left", 0, 0.0, +1.0));
  sim.add_wall(shakedem::side_wall<2>("right", 0, kBox, -1.0));

  // Grid of discs, speeds 0.5 .. 1.5 m/s in random directions (fixed LCG, so
  // the run is the same everywhere).
  std::uint32_t seed = 12345u;
  const auto uniform = [&seed] {
    seed = seed * 1664525u + 1013904223u;
    return static_cast<double>(seed >> 8) / 16777216.0;
  };
  for (int i = 0; i < kCols; ++i) {
    for (int j = 0; j < kRows; ++j) {
      const double angle = 2.0 * std::numbers::pi * uniform();
      const double speed = 0.5 + uniform();
      sim.add_particle(Vec<2>{{kBox * (i + 0.5) / kCols, kBox * (j + 0.5) / kRows}}, kRadius, 0,
                       Vec<2>{{speed * std::cos(angle), speed * std::sin(angle)}}, {},
                       shakedem::InertiaShape::disc);
    }
  }
  const shakedem::StartupReport report = sim.initialize();
  const std::size_t n = sim.size();

  const double e0 = sim.kinetic_energy() + sim.elastic_energy();
  ASSERT_EQ(sim.elastic_energy(), 0.0);  // no contact at the start

  const double m = sim.state().mass[0];
  const double estar = 210e9 / (2.0 * (1.0 - 0.29 * 0.29));
  const double rho_pair = 4.0 / 3.0 * estar * std::sqrt(0.5 * kRadius), rho_wall = 4.0 / 3.0 * estar * std::sqrt(kRadius);

  std::vector<char> in_pair(n * n, 0), in_wall(n * 4, 0);
  long pair_collisions = 0, wall_collisions = 0;
  double budget = 0.0, worst = 0.0;
  const auto grain_energy = [](const Simulation<2>& s, std::size_t i) {
    const Vec<2> v = s.state().velocity(i);
    return 0.5 * s.state().mass[i] * dot(v, v);
  };

  const std::int64_t steps = 400'000;  // 0.4 s
  sim.run(steps, [&](const Simulation<2>& s) {
    if (s.step_count() % 10 != 0) return true;
    const double e = s.kinetic_energy() + s.elastic_energy();
    worst = std::max(worst, std::abs(e / e0 - 1.0));
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t j = i + 1; j < n; ++j) {
        const bool touching = s.overlap(i, j) > 0.0;
        if (touching && !in_pair[i * n + j]) {
          ++pair_collisions;
          const Vec<2> d = s.state().position(j) - s.state().position(i);
          const double vn = std::abs(dot(s.state().velocity(i) - s.state().velocity(j), d)) / shakedem::norm(d);
          const double tc = hertz_contact_time(rho_pair, 0.5 * m, std::max(vn, 1e-3));
          budget += std::pow(opt.dt_s / tc, 2.5) * (grain_energy(s, i) + grain_energy(s, j)) / e0;
        }
        in_pair[i * n + j] = touching;
      }
      for (std::size_t w = 0; w < 4; ++w) {
        const bool touching = s.wall_overlap(i, w) > 0.0;
        if (touching && !in_wall[i * 4 + w]) {
          ++wall_collisions;
          const double vn = std::abs(dot(s.state().velocity(i), s.walls()[w].plane()->normal));
          const double tc = hertz_contact_time(rho_wall, m, std::max(vn, 1e-3));
          budget += std::pow(opt.dt_s / tc, 2.5) * grain_energy(s, i) / e0;
        }
        in_wall[i * 4 + w] = touching;
      }
    }
    return true;
  });
  const double e1 = sim.kinetic_energy() + sim.elastic_energy();
  std::printf("gas of %zu discs, dt / t_c = %.3g at %.3g m/s: %ld grain-grain and %ld wall collisions in %.2f s; "
              "final energy error %.3g, worst sampled %.3g, budget %.3g\n",
              n, report.dt_over_contact_time, opt.typical_speed_m_s, pair_collisions, wall_collisions, sim.time(),
              e1 / e0 - 1.0, worst, budget);

  EXPECT_GT(pair_collisions, 200);  // "many collisions"
  EXPECT_GT(wall_collisions, 50);
  EXPECT_LT(worst, budget);
  EXPECT_LT(std::abs(e1 / e0 - 1.0), budget);
  // Every grain still inside the box (no tunnelling through a wall).
  for (std::size_t i = 0; i < n; ++i) {
    const Vec<2> x = sim.state().position(i);
    EXPECT_GT(x[0], 0.0);
    EXPECT_LT(x[0], kBox);
    EXPECT_GT(x[1], 0.0);
    EXPECT_LT(x[1], kBox);
  }
}

}  // namespace
