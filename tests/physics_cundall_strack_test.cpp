// The Cundall-Strack tangential law (model/tangential_force.hpp): static
// friction from a tangential spring, against closed forms.
//
//  1. A sphere on an incline with tan(theta) < (7/2) mu rolls without slipping:
//     its centre accelerates at (5/7) g sin(theta) (solid sphere, I = 2/5 m R^2)
//     and the contact point does not slip. Haff-Werner, which has no static
//     friction, slips at the speed where gamma_t v_slip carries the rolling
//     friction (2/7) m g sin(theta): the contrast the law exists for.
//  2. Steeper than tan(theta) = (7/2) mu the sphere slides: the centre
//     accelerates at g (sin(theta) - mu cos(theta)), the spin at
//     mu m g cos(theta) R / I.
//  3. A sphere at rest on a floor, pushed sideways gently enough that the
//     spring holds (|F_t| < mu F_n), oscillates about rolling: the slip obeys
//     d2(delta)/dt2 = -k_t (1/m + R^2/I) delta, so omega_t^2 = (7/2) k_t / m,
//     with k_t = kappa (3/2) rho sqrt(xi0) at the resting overlap xi0.
//  4. The displacements are carried over when the pair list is rebuilt: a
//     small pile falling and bouncing gives the same bits with a skin that
//     forces frequent rebuilds and with one so large that the lists never change.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "shakedem/engine/simulation.hpp"

namespace {

using shakedem::Simulation;
using V3 = shakedem::Vec<3>;

constexpr double kRadius = 12.5e-3;  // the paper's balls [m]
constexpr double kG = 9.81;          // [m/s^2]
const double kEstar = 210e9 / (2.0 * (1.0 - 0.29 * 0.29));  // steel on steel [Pa]
const double kMass = 4.0 / 3.0 * std::numbers::pi * kRadius * kRadius * kRadius * 7700.0;  // [kg]
const double kRhoWall = 4.0 / 3.0 * kEstar * std::sqrt(kRadius);  // grain-wall Hertz prefactor [N/m^1.5]

shakedem::SimulationOptions options(const std::string& tangential, double mu, double gamma_t) {
  shakedem::SimulationOptions opt;
  opt.dt_s = 1e-6;
  opt.gravity_m_s2 = kG;
  opt.typical_speed_m_s = 1.0;
  opt.contact.tangential = tangential;
  opt.contact.friction = mu;
  opt.contact.tangential_damping_kg_s = gamma_t;
  return opt;
}

// The resting overlap on a plane carrying the normal load F [N].
double resting_overlap(double load_n) { return std::pow(load_n / kRhoWall, 2.0 / 3.0); }

struct Incline {
  double theta;  // slope [rad]
  V3 normal, downhill;
};
Incline incline(double theta) {
  return {theta, V3{{-std::sin(theta), 0.0, std::cos(theta)}}, V3{{-std::cos(theta), 0.0, -std::sin(theta)}}};
}

struct Descent {
  double accel;      // centre, along the slope [m/s^2]
  double spin_rate;  // d(omega_y)/dt [rad/s^2]
  double slip;       // mean contact-point speed along the slope in the last window [m/s]
  double speed;      // mean centre speed in the last window [m/s]
};

// A sphere released at rest on the incline at its resting overlap; the
// accelerations from the means over two windows of 10 ms (about 100 periods
// of the contact's own oscillations, which the means average out) 50 ms apart.
Descent descend(const std::string& tangential, double theta, double mu, double gamma_t) {
  const Incline in = incline(theta);
  Simulation<3> sim(options(tangential, mu, gamma_t));
  sim.add_wall(shakedem::plane_wall<3>("incline", in.normal, 0.0));
  const double xi0 = resting_overlap(kMass * kG * std::cos(theta));
  sim.add_particle(in.normal * (kRadius - xi0), kRadius);
  sim.initialize();
  const auto along = [&](const Simulation<3>& s) { return dot(s.state().velocity(0), in.downhill); };
  const auto spin = [&](const Simulation<3>& s) { return s.state().angular_velocity(0)[1]; };
  const auto slip = [&](const Simulation<3>& s) {
    const V3 contact_velocity = s.state().velocity(0) + cross(s.state().angular_velocity(0), in.normal * -kRadius);
    return dot(contact_velocity, in.downhill);
  };
  const std::int64_t window = 10000, gap = 50000;
  sim.run(20000);
  const double t1 = sim.time() + 0.5 * window * 1e-6;
  double v1 = 0, w1 = 0;
  {
    double sv = 0, sw = 0;
    for (std::int64_t k = 0; k < window; ++k) sim.run(1), sv += along(sim), sw += spin(sim);
    v1 = sv / window, w1 = sw / window;
  }
  sim.run(gap - window);
  const double t2 = sim.time() + 0.5 * window * 1e-6;
  double v2 = 0, w2 = 0, sl = 0;
  for (std::int64_t k = 0; k < window; ++k) sim.run(1), v2 += along(sim), w2 += spin(sim), sl += slip(sim);
  v2 /= window, w2 /= window, sl /= window;
  return {(v2 - v1) / (t2 - t1), (w2 - w1) / (t2 - t1), sl, v2};
}

TEST(CundallStrack, SphereRollsDownAnInclineWithoutSlipping) {
  const double theta = 20.0 * std::numbers::pi / 180.0, mu = 0.5;
  ASSERT_LT(std::tan(theta), 3.5 * mu) << "the rolling condition";
  const Descent cs = descend("cundall_strack", theta, mu, 0.3);
  const Descent hw = descend("haff_werner", theta, mu, 0.3);
  const double a_roll = 5.0 / 7.0 * kG * std::sin(theta);
  const double hw_slip = 2.0 / 7.0 * kMass * kG * std::sin(theta) / 0.3;  // gamma_t v_slip = rolling friction
  std::printf("incline %.0f deg, mu %.2f: cundall_strack a = %.9f m/s^2 (rolling %.9f, rel. error %.2e), "
              "mean slip %.3e m/s at %.4f m/s; haff_werner a = %.6f m/s^2\n",
              theta * 180 / std::numbers::pi, mu, cs.accel, a_roll, cs.accel / a_roll - 1.0, cs.slip, cs.speed,
              hw.accel);
  // Rolling exactly: the window means leave a residue of the contact's
  // oscillation of order (g sin theta / omega) / (omega T_window) ~ 1e-7 m/s
  // against a velocity change of a 50 ms ~ 0.1 m/s, so 1e-5 is a wide bound.
  EXPECT_NEAR(cs.accel / a_roll, 1.0, 1e-5);
  EXPECT_NEAR(cs.spin_rate * kRadius / a_roll, -1.0, 1e-5) << "omega_y = -v / R while rolling";
  EXPECT_LT(std::abs(cs.slip), 1e-6 * cs.speed) << "static friction: the contact point does not slip";
  // Haff-Werner creeps: the slip s obeys ds/dt = g sin(theta) - gamma_t s (1/m + R^2/I)
  // from s = 0, so s = s_inf (1 - exp(-t / tau)), s_inf = (2/7) m g sin(theta) / gamma_t
  // (viscous sliding carries the rolling friction), tau = m / (3.5 gamma_t);
  // its mean over the last window [0.07, 0.08] s:
  const double tau = kMass / (3.5 * 0.3), ta = 0.07, tb = 0.08;
  const double hw_mean = hw_slip * (1.0 - tau / (tb - ta) * (std::exp(-ta / tau) - std::exp(-tb / tau)));
  std::printf("haff_werner mean slip in [%.2f, %.2f] s: %.6f m/s, closed form %.6f m/s (tau = %.4f s)\n", ta, tb,
              hw.slip, hw_mean, tau);
  EXPECT_NEAR(hw.slip / hw_mean, 1.0, 1e-4);  // the window mean of samples 1 us apart: ~1e-5
  EXPECT_GT(hw.slip, 1e5 * std::abs(cs.slip));
}

TEST(CundallStrack, SphereSlidesWhenTheInclineIsSteeperThanFrictionAllows) {
  const double theta = 30.0 * std::numbers::pi / 180.0, mu = 0.1;
  ASSERT_GT(std::tan(theta), 3.5 * mu) << "the sliding condition";
  const Descent cs = descend("cundall_strack", theta, mu, 0.3);
  const double a_slide = kG * (std::sin(theta) - mu * std::cos(theta));
  const double spin_rate = mu * kMass * kG * std::cos(theta) * kRadius / (0.4 * kMass * kRadius * kRadius);
  std::printf("incline %.0f deg, mu %.2f: a = %.9f m/s^2 (sliding %.9f, rel. error %.2e), spin rate %.6f rad/s^2 "
              "(%.6f), mean slip %.5f m/s\n",
              theta * 180 / std::numbers::pi, mu, cs.accel, a_slide, cs.accel / a_slide - 1.0, -cs.spin_rate,
              spin_rate, cs.slip);
  // Sliding: |F_t| = mu F_n exactly (the cap), F_n = m g cos(theta) at rest
  // normally; the same window argument as above.
  EXPECT_NEAR(cs.accel / a_slide, 1.0, 1e-5);
  EXPECT_NEAR(-cs.spin_rate / spin_rate, 1.0, 1e-5);
  EXPECT_GT(cs.slip, 0.0);
}

TEST(CundallStrack, StuckContactOscillatesAtTheSpringFrequency) {
  const double mu = 0.5, kappa = 2.0 / 7.0;
  shakedem::SimulationOptions opt = options("cundall_strack", mu, 0.0);  // undamped spring
  opt.contact.tangential_stiffness_ratio = kappa;
  Simulation<3> sim(opt);
  sim.add_wall(shakedem::horizontal_plate<3>("floor", 0.0));
  const double xi0 = resting_overlap(kMass * kG);
  const double kt = kappa * 1.5 * kRhoWall * std::sqrt(xi0);
  const double omega = std::sqrt(3.5 * kt / kMass);
  // Stuck while k_t |delta| = k_t u0 / omega < mu m g: a tenth of that.
  const double u0 = 0.1 * mu * kMass * kG * omega / kt;
  sim.add_particle(V3{{0.0, 0.0, kRadius - xi0}}, kRadius, 0, V3{{u0, 0.0, 0.0}});
  sim.initialize();
  // Zero crossings of the slip (contact-point velocity) over ~20 periods,
  // interpolated linearly between steps.
  const auto slip = [&] {
    return sim.state().velocity(0)[0] + cross(sim.state().angular_velocity(0), V3{{0.0, 0.0, -kRadius}})[0];
  };
  std::vector<double> crossings;
  double prev = slip(), t_prev = sim.time();
  const double period = 2.0 * std::numbers::pi / omega;
  while (sim.time() < 20.5 * period) {
    sim.run(1);
    const double now = slip();
    if ((prev > 0.0) != (now > 0.0)) crossings.push_back(t_prev + (sim.time() - t_prev) * prev / (prev - now));
    prev = now, t_prev = sim.time();
  }
  ASSERT_GE(crossings.size(), 40u);
  const double measured = 2.0 * (crossings.back() - crossings.front()) / static_cast<double>(crossings.size() - 1);
  std::printf("stuck contact: k_t = %.6g N/m, period %.9g s (closed form %.9g s, rel. error %.2e), "
              "%zu crossings, %.0f steps per period\n",
              kt, measured, period, measured / period - 1.0, crossings.size(), period / opt.dt_s);
  // The spring is linear at fixed overlap; Gear-5 at ~130 steps per period and
  // the linear interpolation of the crossings are far below 1e-4.
  EXPECT_NEAR(measured / period, 1.0, 1e-4);
  EXPECT_NEAR(sim.state().position(0)[2], kRadius - xi0, 1e-3 * xi0) << "the normal contact stays at rest";
}

// A 2 x 2 x 2 block of spheres with small gaps and spins drops onto a vibrating
// floor inside four side walls; Cundall-Strack on every contact.
std::vector<double> pile(double skin_fraction, std::int64_t steps, std::size_t& contacts) {
  shakedem::SimulationOptions opt = options("cundall_strack", 0.5, 0.3);
  opt.skin_fraction = skin_fraction;
  opt.typical_speed_m_s = 2.0;
  opt.contact.dissipation_s = 3e-5;  // restitution ~0.6: the bouncing ends within the run
  Simulation<3> sim(opt);
  shakedem::DriveSpec drive;
  drive.amplitude_m = 0.2e-3;
  drive.frequency_hz = 30.0;
  sim.add_wall(shakedem::horizontal_plate<3>("floor", 0.0, shakedem::Drive(drive)));
  for (int d = 0; d < 2; ++d)
    for (double side : {1.0, -1.0}) {
      shakedem::Vec<3> n{};
      n[d] = side;
      sim.add_wall(shakedem::plane_wall<3>("side", n, -2.2 * kRadius));  // the walls at x, y = -2.2 R and +2.2 R
    }
  int k = 0;
  for (int z = 0; z < 2; ++z)
    for (int y = 0; y < 2; ++y)
      for (int x = 0; x < 2; ++x, ++k) {
        const V3 p{{(x - 0.5) * 2.05 * kRadius, (y - 0.5) * 2.05 * kRadius, (1.03 + 2.05 * z) * kRadius}};  // above the plate at its top, z = A
        const V3 w{{10.0 * (k % 3 - 1), 5.0 * (k % 2), -8.0 * (k % 5 - 2)}};
        sim.add_particle(p, kRadius, 0, V3{{0.01 * (k % 3), -0.02 * (k % 2), 0.0}}, w);
      }
  sim.initialize();
  sim.run(steps);
  contacts = sim.contact_count();
  std::vector<double> out = sim.state().pos;
  out.insert(out.end(), sim.state().vel.begin(), sim.state().vel.end());
  out.insert(out.end(), sim.state().angvel.begin(), sim.state().angvel.end());
  return out;
}

TEST(CundallStrack, DisplacementsSurviveRebuildsBitForBit) {
  // 0.2 s: the block falls 0.2 mm onto the floor, bounces and comes to
  // rest in contact on the floor, which shakes at 30 Hz by 0.2 mm (Gamma
  // 0.72). Skin 0.02 R = 0.25 mm: rebuilt whenever a grain or the floor moved
  // 0.125 mm, also while contacts carry displacements; skin 100 R: every pair
  // and every wall candidate always listed, nothing ever rebuilt.
  std::size_t c_small = 0, c_large = 0;
  const std::vector<double> small = pile(0.02, 200000, c_small), large = pile(100.0, 200000, c_large);
  long differ = 0;
  for (std::size_t i = 0; i < small.size(); ++i) differ += small[i] != large[i];
  std::printf("pile of 8 spheres, 0.2 s: %zu contacts at the end; %ld of %zu values differ between skins\n", c_small,
              differ, small.size());
  EXPECT_EQ(differ, 0);
  EXPECT_EQ(c_small, c_large);
  EXPECT_GT(c_small, 4u) << "the pile must be in contact";
}

TEST(CundallStrack, StiffnessRatioAbove2Over7IsRefused) {
  shakedem::SimulationOptions opt = options("cundall_strack", 0.5, 0.3);
  opt.contact.tangential_stiffness_ratio = 0.5;
  try {
    Simulation<3> sim(opt);
    FAIL() << "kappa = 0.5 was accepted";
  } catch (const shakedem::ParameterError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("contact.tangential_stiffness_ratio"), std::string::npos) << msg;
    EXPECT_NE(msg.find("2/7"), std::string::npos) << msg;
  }
}

}  // namespace
