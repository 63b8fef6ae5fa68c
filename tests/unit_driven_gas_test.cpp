// The driven gas's closed form (experiment/states/driven_gas.hpp) in its limits.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "shakedem/experiment/states/driven_gas.hpp"

namespace {

using namespace shakedem;

// A floor slow against the gas (U = A w << sqrt(theta)): every phase meets every
// arrival, and the phase averages of (v + u)(v' + v) and (v + u)(v'^2 - v^2) / 2 over
// the half-Maxwellian give I_p = (1 + e)(theta + <u^2>) / 2 and
// I_E = (1 + e) sqrt(theta / (2 pi)) (4 <u^2> - (1 - e)(2 theta + 3 <u^2>)) / 2, <u^2> = U^2 / 2.
// The arrivals slower than U are left out of these: a share of order (U / sqrt(theta))^2 = 1e-4.
TEST(DrivenGas, TheFloorsMomentsInTheSlowFloorLimit) {
  const double theta = 0.5, u = 0.01 * std::sqrt(theta), u2 = 0.5 * u * u;
  for (double e : {1.0, 0.99, 0.9}) {
    const FloorMoments m = floor_moments(theta, e, u);
    EXPECT_NEAR(m.momentum, 0.5 * (1 + e) * (theta + u2), 1e-4 * m.momentum) << "e = " << e;
    const double energy =
        0.5 * (1 + e) * std::sqrt(theta / (2 * std::numbers::pi)) * (4 * u2 - (1 - e) * (2 * theta + 3 * u2));
    EXPECT_NEAR(m.energy, energy, 1e-3 * std::abs(energy) + 1e-4 * u2 * std::sqrt(theta)) << "e = " << e;
    // The floor's own terms, of order U^2, apart: the change from U to 2 U. Within 1e-2: the
    // speed grid's step, 12 sqrt(theta) / 1024, is as wide as U here, and the kink of (v + u)_+
    // falls between its nodes (2.5e-3 on the momentum).
    const FloorMoments m2 = floor_moments(theta, e, 2 * u);
    const double du2 = 3 * u2;  // <u^2> at 2 U less at U
    EXPECT_NEAR(m2.momentum - m.momentum, 0.5 * (1 + e) * du2, 1e-2 * 0.5 * (1 + e) * du2) << "e = " << e;
    const double slope = 0.5 * (1 + e) * std::sqrt(theta / (2 * std::numbers::pi)) * (4 - 3 * (1 - e)) * du2;
    EXPECT_NEAR(m2.energy - m.energy, slope, 1e-2 * slope) << "e = " << e;
  }
}

// Dilute (nu << 1): the barometric profile nu = nu0 exp(-z / h), nu0 = column / h, mean
// height h, int nu^2 dz = nu0^2 h / 2; Enskog's corrections are of order nu0 (here 1e-4).
TEST(DrivenGas, TheProfileIsBarometricWhenDilute) {
  const double h = 0.02, column = 2e-6;
  const GasProfile p = gas_profile(h, column, 0.9);
  const double nu0 = column / h;
  EXPECT_NEAR(p.floor_packing, nu0, 1e-3 * nu0);
  EXPECT_NEAR(p.mean_height_m, h, 1e-3 * h);
  EXPECT_NEAR(p.loss_integral_m, 0.5 * nu0 * nu0 * h, 1e-3 * 0.5 * nu0 * nu0 * h);
  // Denser: the pressure's excess lowers the floor's packing and lifts the mean height.
  const GasProfile d = gas_profile(h, 0.2 * h, 0.9);
  EXPECT_LT(d.floor_packing, 0.2);
  EXPECT_GT(d.mean_height_m, h);
}

// The temperature balances the floor's power against the losses, and grows as the
// restitution nears 1 (the losses vanish with 1 - e^2) and with the floor's speed.
TEST(DrivenGas, TheTemperatureBalancesGainAndLoss) {
  DrivenGasSpec s;
  s.grains = 40, s.width_m = 0.04, s.radius_m = 1e-3, s.restitution = 0.98, s.amplitude_m = 3e-4;
  s.omega_rad_s = 2 * std::numbers::pi * 100;
  const DrivenGasTheory t = driven_gas_temperature(s);
  EXPECT_NEAR(t.floor_power_w_kg, t.grain_loss_w_kg + t.wall_loss_w_kg, 1e-6 * t.floor_power_w_kg);
  EXPECT_NEAR(t.scale_height_m, t.temperature_m2_s2 / s.gravity_m_s2, 1e-12);
  DrivenGasSpec hotter = s;
  hotter.restitution = 0.99;
  EXPECT_GT(driven_gas_temperature(hotter).temperature_m2_s2, 1.5 * t.temperature_m2_s2);
  hotter = s;
  hotter.amplitude_m = 6e-4;
  EXPECT_GT(driven_gas_temperature(hotter).temperature_m2_s2, 2.0 * t.temperature_m2_s2);
  s.restitution = 1.0;
  EXPECT_THROW(driven_gas_temperature(s), ParameterError);
}

}  // namespace
