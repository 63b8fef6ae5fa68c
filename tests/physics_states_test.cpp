// A single, nearly inelastic grain on the vibrating plate (restitution 0.05)
// against the completely inelastic ball (experiment/states/): the same take-off
// period, and a take-off from rest at the ball's phase -arccos(1/Gamma) within
// the phase w t_c the grain's elastic contact time t_c lets the force lag (the
// compliance the rigid ball lacks). A deep, dissipative bed (10 layers,
// restitution 0.2) doubles its centre of mass's period where the ball does.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "shakedem/experiment/states/states.hpp"
#include "shakedem/experiment/bed/bed.hpp"
#include "shakedem/io/scenario.hpp"
#include <filesystem>

namespace {

using namespace shakedem;

Scenario nearly_inelastic_grain() {
  Scenario s = default_scenario();
  s.model.column.balls = 1;
  s.restitution = 0.05;  // at 0.1 m/s: converted to A_d by finalize
  s.restitution_speed_m_s = 0.1;
  s.model.sim.dt_s = 1e-7;  // below 0.1 x the damping time of so strong a dissipation
  finalize(s);
  return s;
}

// Hertz's elastic contact time of a sphere (m, R) on a flat of the same steel at speed v:
// t_c = 2.868 (m^2 / (R E*^2 v))^(1/5), E* = Y / (2 (1 - nu^2)) [s].
double contact_time(const Scenario& s, double v) {
  const Material& mat = s.model.column.material;
  const double r = s.model.column.radius_m;
  const double m = 4.0 / 3.0 * std::numbers::pi * r * r * r * mat.density_kg_m3;
  const double estar = mat.young_pa / (2.0 * (1.0 - mat.poisson * mat.poisson));
  return 2.868 * std::pow(m * m / (r * estar * estar * v), 0.2);
}

TEST(PhysicsStates, ANearlyInelasticGrainBouncesAsTheInelasticBall) {
  const Scenario s = nearly_inelastic_grain();
  StatesOptions o;
  o.ramp_periods = 5;
  o.transient_periods = 20;
  o.observe_periods = 16;
  const double f = 50.0, w = 2.0 * std::numbers::pi * f, g = s.model.sim.gravity_m_s2;
  for (double gamma : {2.0, 4.5}) {
    const double a = gamma * g / (w * w);
    StatePoint p = column_state(s, a, f, o);
    add_inelastic_ball(p, o);
    const double lag = w * contact_time(s, a * w);
    std::printf("Gamma %.2f: column %s %d (mean phase %.4f rad), ball %s %d; w t_c = %.3f rad, f/2 ratio %.3g\n", gamma,
                p.verdict.state.c_str(), p.verdict.period, p.verdict.takeoff.mean_phase_rad, p.ball.state.c_str(),
                p.ball.period, lag, p.com_amplitude_f2_m / p.com_amplitude_f_m);
    EXPECT_EQ(p.verdict.state, "bouncing") << gamma;
    EXPECT_EQ(p.verdict.period, p.ball.period) << gamma;
    // The take-off from rest: the grain's phase closest to -arccos(1/Gamma).
    const double phi0 = -std::acos(1.0 / gamma);
    double closest = INFINITY;
    for (double ph : p.takeoff_phase_rad)
      if (std::isfinite(ph)) closest = std::min(closest, std::abs(ph - phi0));
    EXPECT_LE(closest, lag) << gamma;
  }
  // Period 1 at Gamma = 2 (no f/2 in the centre of mass), period 2 at 4.5 (f/2 dominates).
  const double a2 = 2.0 * g / (w * w), a45 = 4.5 * g / (w * w);
  const StatePoint p2 = column_state(s, a2, f, o), p45 = column_state(s, a45, f, o);
  EXPECT_LT(p2.com_amplitude_f2_m, 0.01 * p2.com_amplitude_f_m);
  EXPECT_GT(p45.com_amplitude_f2_m, p45.com_amplitude_f_m);
}

// 50 discs of R = 5 mm in a box 5 cm wide (10 layers), restitution 0.2 at 0.1 m/s, at 25 Hz:
// at Gamma = 3 the inelastic ball is period 1 and the bed's centre of mass has no f/2 line
// (below a tenth of its f line: measured 0.035); at Gamma = 5 the ball is period 2 and the
// bed's f/2 line dominates its f line (measured 4.5). docs/model.md section 18.4 has the
// scan: the f/2 line passes the f line between Gamma = 3.9 and 4, the ball doubles at 3.73.
TEST(SlowPhysicsStates, ADeepDissipativeBedDoublesItsPeriodAsTheInelasticBall) {
  Scenario s = default_scenario();
  s.experiment = kExperimentBed;
  s.bed.grains = 50;
  s.bed.width_m = 0.05;
  s.restitution = 0.2;
  s.restitution_speed_m_s = 0.1;
  s.model.sim.dt_s = 2e-7;  // below 0.1 x the damping time of so strong a dissipation
  s.dt_given = true;
  finalize(s);
  BedModel m = default_bed_model();
  m.bed = s.bed;
  m.bed.material = s.model.column.material;
  m.sim = s.model.sim;
  m.cache_dir = std::filesystem::path(::testing::TempDir()) / "shakedem_states_deep_bed";
  const SettledBed b = settle_bed(m);
  StatesOptions o;
  o.stress_samples_per_period = 0;
  const double f = 25.0, w = 2.0 * std::numbers::pi * f, g = m.sim.gravity_m_s2;
  for (double gamma : {3.0, 5.0}) {
    StatePoint p = bed_state(m, b, gamma * g / (w * w), f, o);
    add_inelastic_ball(p, o);
    const double ratio = p.com_amplitude_f2_m / p.com_amplitude_f_m;
    std::printf("deep bed, Gamma %.1f: |c(f/2)| / |c(f)| = %.3g; inelastic ball period %d\n", gamma, ratio,
                p.ball.period);
    if (gamma == 3.0) {
      EXPECT_EQ(p.ball.period, 1);
      EXPECT_LT(ratio, 0.1);
    } else {
      EXPECT_EQ(p.ball.period, 2);
      EXPECT_GT(ratio, 1.0);
    }
  }
}

}  // namespace
