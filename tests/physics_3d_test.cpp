// Spheres in 3D (Simulation<3>, z up): the same engine code as the 2D discs,
// instantiated with D = 3 (three angular components, the tangential direction
// from the contact-point velocity itself, torque r x F on both grains).
//
//  1. an elastic frictionless gas of 60 spheres in a box conserves energy
//     within the step-size budget of physics_energy_test.cpp (same reasoning);
//  2. a sphere launched sliding on a floor in an arbitrary horizontal
//     direction ends rolling at 5/7 v0 (2/3 with a disc's inertia), along the
//     launch direction, with w = z x v / R (contact point at rest);
//  3. an oblique frictional collision lying in the x-y plane gives the 2D
//     engine's numbers, and the same collision rotated by a 3D rotation gives
//     the rotated results (restitutions invariant);
//  4. the aligned 3D column (the paper's, in a four-wall tube) has the 2D
//     column's onset frequency within the search tolerance.
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

#include "onset_test_support.hpp"
#include "shakedem/engine/simulation.hpp"

namespace {

using shakedem::InertiaShape;
using shakedem::Simulation;
using shakedem::Vec;
using V3 = Vec<3>;

constexpr double kRadius = 12.5e-3;
constexpr double kG = 9.81;
constexpr double kEps = std::numeric_limits<double>::epsilon();

// Steel (the default material): E* of two equal grains, Y / (2 (1 - nu^2)) [Pa].
const double kEstar = 210e9 / (2.0 * (1.0 - 0.29 * 0.29));
double sphere_mass(double r) { return 4.0 / 3.0 * std::numbers::pi * r * r * r * 7700.0; }

// Elastic Hertz contact time 3.2180655 (m_eff / rho)^(2/5) v^(-1/5) [s].
double hertz_contact_time(double rho, double m_eff, double v) {
  return 3.2180655 * std::pow(m_eff / rho, 0.4) * std::pow(v, -0.2);
}

// --- 1. energy of an elastic gas ----------------------------------------------

// The budget is the one of physics_energy_test.cpp: for each collision that
// begins, (dt / t_c(v_n))^(5/2) of the colliding grains' kinetic energy, t_c
// the elastic contact time at that collision's normal speed. The spheres also
// spin (up to 50 rad/s per component): without friction that energy must stay
// exactly where it is, which checks the three angular components of Gear-5.
TEST(Spheres3D, ElasticFrictionlessGasConservesEnergy) {
  constexpr double kBox = 0.2;  // m, side of the cube [0, L]^3
  constexpr int kNx = 5, kNy = 4, kNz = 3;
  shakedem::SimulationOptions opt;
  opt.dt_s = 1e-6;
  opt.gravity_m_s2 = 0.0;
  opt.contact.dissipation_s = 0.0;
  opt.contact.tangential = "frictionless";
  opt.typical_speed_m_s = 3.0;  // largest possible relative speed 2 x 1.5 m/s
  Simulation<3> sim(opt);
  for (int axis = 0; axis < 3; ++axis) {
    sim.add_wall(shakedem::side_wall<3>("low", axis, 0.0, +1.0));
    sim.add_wall(shakedem::side_wall<3>("high", axis, kBox, -1.0));
  }
  std::uint32_t seed = 2024u;  // fixed LCG: the same run everywhere
  const auto uniform = [&seed] {
    seed = seed * 1664525u + 1013904223u;
    return static_cast<double>(seed >> 8) / 16777216.0;
  };
  for (int i = 0; i < kNx; ++i)
    for (int j = 0; j < kNy; ++j)
      for (int k = 0; k < kNz; ++k) {
        // Direction uniform on the sphere, speed 0.5 .. 1.5 m/s.
        const double cz = 2.0 * uniform() - 1.0, phi = 2.0 * std::numbers::pi * uniform();
        const double sz = std::sqrt(1.0 - cz * cz), speed = 0.5 + uniform();
        const V3 v{{speed * sz * std::cos(phi), speed * sz * std::sin(phi), speed * cz}};
        const V3 w{{100.0 * uniform() - 50.0, 100.0 * uniform() - 50.0, 100.0 * uniform() - 50.0}};
        sim.add_particle(V3{{kBox * (i + 0.5) / kNx, kBox * (j + 0.5) / kNy, kBox * (k + 0.5) / kNz}}, kRadius, 0,
                         v, w);
      }
  const shakedem::StartupReport report = sim.initialize();
  const std::size_t n = sim.size();
  const std::size_t nw = sim.walls().size();
  ASSERT_EQ(sim.elastic_energy(), 0.0);  // no contact at the start
  const double e0 = sim.kinetic_energy();
  double e_rot0 = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const V3 w = sim.state().angular_velocity(i);
    e_rot0 += 0.5 * sim.state().inertia[i] * dot(w, w);
  }

  const double m = sim.state().mass[0];
  const double rho_pair = 4.0 / 3.0 * kEstar * std::sqrt(0.5 * kRadius);
  const double rho_wall = 4.0 / 3.0 * kEstar * std::sqrt(kRadius);
  std::vector<char> in_pair(n * n, 0), in_wall(n * nw, 0);
  long pair_collisions = 0, wall_collisions = 0;
  double budget = 0.0, worst = 0.0;
  const auto grain_energy = [](const Simulation<3>& s, std::size_t i) {
    const V3 v = s.state().velocity(i);
    return 0.5 * s.state().mass[i] * dot(v, v);
  };
  const std::int64_t steps = 500'000;  // 0.5 s
  sim.run(steps, [&](const Simulation<3>& s) {
    if (s.step_count() % 10 != 0) return true;
    worst = std::max(worst, std::abs((s.kinetic_energy() + s.elastic_energy()) / e0 - 1.0));
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t j = i + 1; j < n; ++j) {
        const bool touching = s.overlap(i, j) > 0.0;
        if (touching && !in_pair[i * n + j]) {
          ++pair_collisions;
          const V3 d = s.state().position(j) - s.state().position(i);
          const double vn = std::abs(dot(s.state().velocity(i) - s.state().velocity(j), d)) / shakedem::norm(d);
          const double tc = hertz_contact_time(rho_pair, 0.5 * m, std::max(vn, 1e-3));
          budget += std::pow(opt.dt_s / tc, 2.5) * (grain_energy(s, i) + grain_energy(s, j)) / e0;
        }
        in_pair[i * n + j] = touching;
      }
      for (std::size_t w = 0; w < nw; ++w) {
        const bool touching = s.wall_overlap(i, w) > 0.0;
        if (touching && !in_wall[i * nw + w]) {
          ++wall_collisions;
          const double vn = std::abs(dot(s.state().velocity(i), s.walls()[w].plane()->normal));
          const double tc = hertz_contact_time(rho_wall, m, std::max(vn, 1e-3));
          budget += std::pow(opt.dt_s / tc, 2.5) * grain_energy(s, i) / e0;
        }
        in_wall[i * nw + w] = touching;
      }
    }
    return true;
  });
  const double e1 = sim.kinetic_energy() + sim.elastic_energy();
  double e_rot1 = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const V3 w = sim.state().angular_velocity(i);
    e_rot1 += 0.5 * sim.state().inertia[i] * dot(w, w);
  }
  // Kinetic theory: mean free path 1 / (sqrt 2 n_v pi (2R)^2) = 48 mm at this
  // density, so about 300 grain-grain collisions are expected in 0.5 s.
  std::printf("gas of %zu spheres, dt / t_c = %.3g at %.3g m/s: %ld grain-grain and %ld wall collisions in %.2f s; "
              "final energy error %.3g, worst sampled %.3g, budget %.3g; rotational energy change %.3g\n",
              n, report.dt_over_contact_time, opt.typical_speed_m_s, pair_collisions, wall_collisions, sim.time(),
              e1 / e0 - 1.0, worst, budget, e_rot1 / e_rot0 - 1.0);
  EXPECT_GT(pair_collisions, 150);
  EXPECT_GT(wall_collisions, 100);
  EXPECT_LT(worst, budget);
  EXPECT_LT(std::abs(e1 / e0 - 1.0), budget);
  // Frictionless: no torque ever, so w is constant (Gear-5 keeps a constant
  // exactly: the corrector's Delta is 0) and the spin energy with it.
  EXPECT_NEAR(e_rot1 / e_rot0, 1.0, 1e-14);
  for (std::size_t i = 0; i < n; ++i)
    for (int d = 0; d < 3; ++d) {
      EXPECT_GT(sim.state().pos[d * n + i], 0.0);
      EXPECT_LT(sim.state().pos[d * n + i], kBox);
    }
}

// --- 2. sliding to rolling -------------------------------------------------------

// The 3D version of physics_rolling_test.cpp (same reasoning, same tolerances).
// Friction F_t acts at the contact point -R z, so dv/dt = F_t / m and
// dw/dt = (-R z) x F_t / I, hence m v - (I / R) z x w = m v0 is conserved (a
// linear invariant, kept exactly by a linear integrator) and the slip
// s = v + w x (-R z) is antiparallel to F_t and decays to zero: rolling,
// w = z x v / R, at v = v0 / (1 + k), k = I / (m R^2).
void slide_to_roll(InertiaShape shape, double expected_ratio, double direction_rad, const char* name) {
  constexpr double kGammaT = 0.3, kMu = 0.5;
  const double v0 = 2.0, duration = 1.2;
  shakedem::SimulationOptions opt;
  opt.dt_s = 1e-6;
  opt.gravity_m_s2 = kG;
  opt.contact.tangential_damping_kg_s = kGammaT;
  opt.contact.friction = kMu;
  opt.typical_speed_m_s = v0;
  Simulation<3> sim(opt);
  sim.add_wall(shakedem::horizontal_plate<3>("floor", 0.0));
  const double m = sphere_mass(kRadius);
  const double xi = std::pow(m * kG / (4.0 / 3.0 * kEstar * std::sqrt(kRadius)), 2.0 / 3.0);
  const V3 u{{std::cos(direction_rad), std::sin(direction_rad), 0.0}};
  sim.add_particle(V3{{0.0, 0.0, kRadius - xi}}, kRadius, 0, v0 * u, {}, shape);
  sim.initialize();

  const double k = shakedem::inertia_factor(shape);
  const double s_c = kMu * m * kG / kGammaT;
  const double lambda = kGammaT * (1.0 + 1.0 / k) / m;
  const double t1 = std::max(0.0, (v0 - s_c) / (lambda * s_c));
  const double slip_predicted = std::min(v0, s_c) * std::exp(-lambda * (duration - t1));
  sim.run(static_cast<std::int64_t>(std::llround(0.5 * t1 / opt.dt_s)));
  const double t_half = sim.time();
  const double v_half = dot(sim.state().velocity(0), u);
  sim.run(static_cast<std::int64_t>(std::llround(duration / opt.dt_s)) - sim.step_count());

  const V3 v = sim.state().velocity(0), w = sim.state().angular_velocity(0);
  const V3 z{{0.0, 0.0, 1.0}};
  const V3 slip = v + cross(w, -kRadius * z);  // contact point velocity
  const V3 invariant = m * v - (k * m * kRadius) * cross(z, w);
  const double along = dot(v, u);
  std::printf("%s, direction %.3f rad: v/v0 = %.9f (expected %.9f, error %.2e), |v_perp|/v0 = %.2e, "
              "|slip|/v0 = %.4e (predicted %.4e), w_z = %.2e rad/s\n",
              name, direction_rad, along / v0, expected_ratio, along / v0 - expected_ratio,
              norm(v - along * u) / v0, norm(slip) / v0, slip_predicted / v0, w[2]);
  // Tolerances as in physics_rolling_test.cpp: 1e-5 of v0, the predicted
  // residual slip 10x below it.
  const double tol = 1e-5;
  ASSERT_LT(slip_predicted / v0, 0.1 * tol);
  EXPECT_NEAR(along / v0, expected_ratio, tol) << name;
  EXPECT_NEAR(norm(slip) / v0, 0.0, tol) << name;
  // Slip follows the exact two-phase solution (relative 1e-3, see the 2D test).
  EXPECT_NEAR(norm(slip), slip_predicted, 1e-3 * slip_predicted) << name;
  // Rolling: w = z x v / R (so w_z = 0, w horizontal, perpendicular to v).
  const V3 w_roll = (1.0 / kRadius) * cross(z, v);
  for (int d = 0; d < 3; ++d) EXPECT_NEAR(w[d] * kRadius / v0, w_roll[d] * kRadius / v0, tol) << name;
  // Nothing turns the motion sideways or about the vertical: every force is in
  // the plane of u and z, so these stay at round-off, which grows at most
  // linearly over the N steps: N eps v0.
  const double steps = duration / opt.dt_s;
  EXPECT_LT(norm(v - along * u), steps * kEps * v0) << name;
  EXPECT_LT(std::abs(w[2]) * kRadius, steps * kEps * v0) << name;
  EXPECT_NEAR(v[2], 0.0, 1e-9) << name;  // still resting on the floor
  for (int d = 0; d < 3; ++d) EXPECT_NEAR(invariant[d] / (m * v0), v0 * u[d] / v0, 1e-9) << name;
  // Coulomb phase: constant deceleration mu g.
  EXPECT_NEAR(v_half, v0 - kMu * kG * t_half, 1e-8 * v0) << name;
}

TEST(Spheres3D, SlidingSphereEndsRollingAtFiveSevenths) {
  slide_to_roll(InertiaShape::sphere, 5.0 / 7.0, std::numbers::pi / 4.0, "sphere, along (1,1,0)/sqrt2");
  slide_to_roll(InertiaShape::sphere, 5.0 / 7.0, 2.0, "sphere, along (cos 2, sin 2, 0)");
}
TEST(Spheres3D, SlidingDiscInertiaEndsRollingAtTwoThirds) {
  slide_to_roll(InertiaShape::disc, 2.0 / 3.0, 0.7, "disc inertia, along (cos 0.7, sin 0.7, 0)");
}

// --- 3. oblique frictional collision: 2D = 3D, and rotation covariance ----------

// Two grains of different radii, relative speed 1 m/s at an impact angle of
// 35 degrees, spinning, with strong Haff-Werner friction (gamma_t = 100 kg/s,
// mu = 0.3: the tangential impulse changes the velocities by ~10 %, with both
// the Coulomb and the viscous branch visited) and the default Hertz-
// Brilliantov damping. No gravity, no walls.
struct Body {
  V3 x, v, w;
};
struct Collision {
  std::array<Body, 2> before, after;
  V3 normal_at_max_overlap;
  double max_overlap;
};

shakedem::SimulationOptions collision_options() {
  shakedem::SimulationOptions opt;
  opt.dt_s = 1e-6;
  opt.gravity_m_s2 = 0.0;
  opt.contact.tangential_damping_kg_s = 100.0;
  opt.contact.friction = 0.3;
  opt.axial_fast_path = false;
  return opt;
}
constexpr double kRa = kRadius, kRb = 0.8 * kRadius;
constexpr std::int64_t kCollisionSteps = 2500;  // contact at ~0.9 ms, lasting ~0.1 ms

std::array<Body, 2> collision_start() {
  const double theta = 35.0 * std::numbers::pi / 180.0, gap = 0.9e-3;
  const double reach = kRa + kRb + gap;
  return {Body{V3{{0.0, 0.0, 0.0}}, V3{{0.6, 0.05, 0.0}}, V3{{0.0, 0.0, 30.0}}},
          Body{V3{{reach * std::cos(theta), reach * std::sin(theta), 0.0}}, V3{{-0.4, 0.05, 0.0}},
               V3{{0.0, 0.0, -10.0}}}};
}

template <int D>
Vec<D> cut(const V3& a) {
  Vec<D> r;
  for (int d = 0; d < D; ++d) r[d] = a[d];
  return r;
}

// The same collision in 2D (discs; w is the z component).
std::array<Body, 2> collide_2d(const std::array<Body, 2>& b) {
  Simulation<2> sim(collision_options());
  const double radius[2] = {kRa, kRb};
  for (int g = 0; g < 2; ++g)
    sim.add_particle(cut<2>(b[g].x), radius[g], 0, cut<2>(b[g].v), Vec<1>{{b[g].w[2]}});
  sim.initialize();
  sim.run(kCollisionSteps);
  std::array<Body, 2> out{};
  for (std::size_t g = 0; g < 2; ++g)
    for (int d = 0; d < 2; ++d) {
      out[g].x[d] = sim.state().position(g)[d];
      out[g].v[d] = sim.state().velocity(g)[d];
      out[g].w[2] = sim.state().angular_velocity(g)[0];
    }
  return out;
}

Collision collide_3d(const std::array<Body, 2>& b) {
  Simulation<3> sim(collision_options());
  const double radius[2] = {kRa, kRb};
  for (int g = 0; g < 2; ++g) sim.add_particle(b[g].x, radius[g], 0, b[g].v, b[g].w);
  sim.initialize();
  Collision c{b, {}, {}, 0.0};
  sim.run(kCollisionSteps, [&](const Simulation<3>& s) {
    const double xi = s.overlap(0, 1);
    if (xi > c.max_overlap) {
      c.max_overlap = xi;
      const V3 d = s.state().position(1) - s.state().position(0);
      c.normal_at_max_overlap = (1.0 / norm(d)) * d;
    }
    return true;
  });
  for (std::size_t g = 0; g < 2; ++g)
    c.after[g] = Body{sim.state().position(g), sim.state().velocity(g), sim.state().angular_velocity(g)};
  return c;
}

// Rotation-invariant outcome: normal restitution -(v_rel' . n)/(v_rel . n) and
// tangential restitution (v_c' . t)/(v_c . t), with n the normal at the
// largest overlap, v_c the contact-point velocity of a relative to b (lever
// R_a n on a, -R_b n on b) and t the unit tangential direction of v_c before.
struct Restitution {
  double normal, tangential, energy_ratio;
};
Restitution restitution(const Collision& c) {
  const V3 n = c.normal_at_max_overlap;
  auto vc = [&](const std::array<Body, 2>& s) {
    return (s[0].v - s[1].v) + cross(s[0].w, kRa * n) + cross(s[1].w, kRb * n);
  };
  const V3 vc0 = vc(c.before), vc1 = vc(c.after);
  const V3 t0 = vc0 - dot(vc0, n) * n;
  const V3 t = (1.0 / norm(t0)) * t0;
  const double ma = sphere_mass(kRa), mb = sphere_mass(kRb);
  auto energy = [&](const std::array<Body, 2>& s) {
    return 0.5 * ma * dot(s[0].v, s[0].v) + 0.5 * mb * dot(s[1].v, s[1].v) +
           0.2 * ma * kRa * kRa * dot(s[0].w, s[0].w) + 0.2 * mb * kRb * kRb * dot(s[1].w, s[1].w);
  };
  return {-dot(c.after[0].v - c.after[1].v, n) / dot(c.before[0].v - c.before[1].v, n),
          dot(vc1, t) / dot(vc0, t), energy(c.after) / energy(c.before)};
}

// A proper rotation (Euler z-x-z angles); w is a pseudovector, and for a
// proper rotation it transforms like a vector.
struct Rotation {
  std::array<V3, 3> row;
  V3 operator()(const V3& a) const { return V3{{dot(row[0], a), dot(row[1], a), dot(row[2], a)}}; }
};
Rotation euler_zxz(double a, double b, double c) {
  const double ca = std::cos(a), sa = std::sin(a), cb = std::cos(b), sb = std::sin(b), cc = std::cos(c),
               sc = std::sin(c);
  return {{V3{{ca * cc - sa * cb * sc, -ca * sc - sa * cb * cc, sa * sb}},
           V3{{sa * cc + ca * cb * sc, -sa * sc + ca * cb * cc, -ca * sb}}, V3{{sb * sc, sb * cc, cb}}}};
}

TEST(Spheres3D, ObliqueFrictionalCollisionMatches2DAndRotates) {
  const std::array<Body, 2> start = collision_start();
  const Collision in_plane = collide_3d(start);
  const std::array<Body, 2> flat = collide_2d(start);
  ASSERT_GT(in_plane.max_overlap, 0.0) << "the grains must collide";
  for (std::size_t g = 0; g < 2; ++g) {
    ASSERT_GT(norm(in_plane.after[g].v - start[g].v), 0.1) << "the collision must change grain " << g;
  }
  // In the plane z = 0 with w along z, every 3D operation reduces to the 2D one
  // with exact zeros added (dot products gain + 0 * 0, w x r's z component is
  // 0, r x F's z component is r_x F_y - r_y F_x): the same bits.
  for (std::size_t g = 0; g < 2; ++g)
    for (int d = 0; d < 3; ++d) {
      EXPECT_EQ(in_plane.after[g].x[d], flat[g].x[d]) << "grain " << g << " x[" << d << "]";
      EXPECT_EQ(in_plane.after[g].v[d], flat[g].v[d]) << "grain " << g << " v[" << d << "]";
      EXPECT_EQ(in_plane.after[g].w[d], flat[g].w[d]) << "grain " << g << " w[" << d << "]";
    }

  const Rotation q = euler_zxz(0.7, 1.1, -0.4);
  std::array<Body, 2> turned = start;
  for (Body& b : turned) b = Body{q(b.x), q(b.v), q(b.w)};
  const Collision rotated = collide_3d(turned);
  // Round-off bound: the rotated run rounds differently at every operation, a
  // few ulps per step on O(1) quantities; over N steps of a stable
  // integration the differences grow at most linearly: 64 N eps relative to
  // the scales 1 m/s, 30 rad/s and (for positions) 1 m/s x 2.5 ms.
  const double rel = 64.0 * kCollisionSteps * kEps;
  double worst_v = 0.0, worst_w = 0.0, worst_x = 0.0;
  for (std::size_t g = 0; g < 2; ++g) {
    worst_x = std::max(worst_x, norm(rotated.after[g].x - q(in_plane.after[g].x)));
    worst_v = std::max(worst_v, norm(rotated.after[g].v - q(in_plane.after[g].v)));
    worst_w = std::max(worst_w, norm(rotated.after[g].w - q(in_plane.after[g].w)));
  }
  const Restitution r0 = restitution(in_plane), r1 = restitution(rotated);
  std::printf("oblique collision: e_n = %.12f (rotated %.12f), e_t = %.12f (rotated %.12f), energy ratio %.9f; "
              "rotated vs rotated-back differences: x %.2e m, v %.2e m/s, w %.2e rad/s (bound %.2e relative)\n",
              r0.normal, r1.normal, r0.tangential, r1.tangential, r0.energy_ratio, worst_x, worst_v, worst_w, rel);
  EXPECT_LT(worst_x, rel * 1.0 * kCollisionSteps * 1e-6);
  EXPECT_LT(worst_v, rel * 1.0);
  EXPECT_LT(worst_w, rel * 30.0);
  EXPECT_NEAR(r1.normal, r0.normal, rel);
  EXPECT_NEAR(r1.tangential, r0.tangential, rel);
  EXPECT_NEAR(r1.energy_ratio, r0.energy_ratio, rel);
  // Physics: dissipative in both directions, energy lost.
  EXPECT_GT(r0.normal, 0.5);
  EXPECT_LT(r0.normal, 1.0);
  EXPECT_LT(std::abs(r0.tangential), 1.0);
  EXPECT_LT(r0.energy_ratio, 1.0);
  // Momentum is conserved exactly by equal and opposite forces (to round-off).
  const double ma = sphere_mass(kRa), mb = sphere_mass(kRb);
  const V3 p0 = ma * turned[0].v + mb * turned[1].v, p1 = ma * rotated.after[0].v + mb * rotated.after[1].v;
  EXPECT_LT(norm(p1 - p0), rel * ma);
}

// --- 4. the aligned column in 3D ----------------------------------------------------

// A column on one vertical line in a tube of four walls: its contacts are met
// exactly along z, so the lateral directions, the rotation and the tube carry
// exactly zero force, and the 3D column is the 2D one. The onset search in 3D
// (axial fast path, as for 2D) must give the same bracket; then the general
// 3D contact loop (fast path off), at the two ends of the 2D bracket, must not
// separate at the low end and must separate at the high end.
TEST(Spheres3D, AlignedColumnHasThe2DOnset) {
  using onset_test::paper_column;
  shakedem::ColumnModel flat = paper_column(2);
  shakedem::ColumnModel tall = flat;
  tall.dimension = 3;
  const double a = 1e-3;
  shakedem::OnsetOptions opt;  // ramp, 10 + 10 periods, tolerance 0.01 Hz
  const shakedem::OnsetResult r2 = shakedem::find_onset(flat, a, opt);
  const shakedem::OnsetResult r3 = shakedem::find_onset(tall, a, opt);
  ASSERT_TRUE(r2.detached) << r2.note;
  ASSERT_TRUE(r3.detached) << r3.note;
  std::printf("N = 2, A = 1 mm: 2D onset %.6f Hz (bracket low %.6f), 3D %.6f Hz (bracket low %.6f)\n",
              r2.critical_frequency_hz, r2.bracket_low_hz, r3.critical_frequency_hz, r3.bracket_low_hz);
  EXPECT_NEAR(r3.critical_frequency_hz, r2.critical_frequency_hz, opt.tolerance_hz);
  EXPECT_NEAR(r3.at_onset.time_s, r2.at_onset.time_s, 1e-9);

  shakedem::ColumnModel general = tall;
  general.sim.axial_fast_path = false;
  const auto low = shakedem::protocol_run(opt, a, r2.bracket_low_hz);
  const auto high = shakedem::protocol_run(opt, a, r2.critical_frequency_hz);
  const shakedem::Separation s_low = shakedem::observe_run(general, low.drive, low.duration_s, opt);
  const shakedem::Separation s_high = shakedem::observe_run(general, high.drive, high.duration_s, opt);
  std::printf("general 3D loop: at %.6f Hz detached = %d, at %.6f Hz detached = %d at t = %.6f s (2D: %.6f s)\n",
              r2.bracket_low_hz, s_low.detached, r2.critical_frequency_hz, s_high.detached, s_high.time_s,
              r2.at_onset.time_s);
  EXPECT_FALSE(s_low.detached);
  ASSERT_TRUE(s_high.detached);
  // Same separation step: the general loop differs from the axial one by round-off.
  EXPECT_NEAR(s_high.time_s, r2.at_onset.time_s, 1.5e-6);
}

}  // namespace
