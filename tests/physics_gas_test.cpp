// A driven granular gas (2D) against the energy balance of a Maxwellian gas of
// one temperature (experiment/states/driven_gas.hpp, docs/model.md section
// 18.6): 40 frictionless discs of d = 2 mm, restitution 0.98 (linear_dashpot,
// unclamped, the same against the walls), in a box 4 cm wide (2 layers), on a
// floor at 100 Hz with A = 0.3 and 0.6 mm (A w = 0.19 and 0.38 m/s).
//
// The closed form assumes one temperature throughout; the gas's own rows differ
// from their mean, and that spread (the mass-weighted rms of the rows'
// temperatures about the gas's, measured here) is the order of what the
// assumption leaves out: the measured temperature must agree with the closed
// form within it (10 and 15 %). A restitution of 0.97 instead of 0.98 lowers the
// closed form by 30 %, a floor 10 % faster raises it by 17 %.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>

#include "shakedem/experiment/bed/bed.hpp"
#include "shakedem/experiment/states/driven_gas.hpp"
#include "shakedem/experiment/states/states.hpp"

namespace {

using namespace shakedem;

struct GasTemperature {
  double mean = 0;    // mass-weighted over the section [m^2/s^2]
  double spread = 0;  // the rows' mass-weighted rms about it, relative [-]
};

// From 4 kernel widths above the floor up (below, the floor cuts the kernels).
GasTemperature gas_temperature(const Fields& f) {
  const FieldGrid& g = f.grid;
  std::vector<double> row_mass(g.nz, 0.0), row_t(g.nz, 0.0);
  double mass = 0, mt = 0;
  for (std::size_t iz = 0; iz < g.nz; ++iz) {
    if (static_cast<double>(iz) * g.h < 4 * g.width) continue;
    double r = 0, rt = 0;
    for (std::size_t ix = 0; ix < g.nx; ++ix) {
      const std::size_t k = iz * g.nx + ix;
      if (!std::isfinite(f.temperature[k])) continue;
      r += f.rho[k], rt += f.rho[k] * f.temperature[k];
    }
    row_mass[iz] = r, row_t[iz] = r > 0 ? rt / r : 0.0;
    mass += r, mt += rt;
  }
  GasTemperature t;
  t.mean = mt / mass;
  double var = 0;
  for (std::size_t iz = 0; iz < g.nz; ++iz) var += row_mass[iz] * std::pow(row_t[iz] - t.mean, 2);
  t.spread = std::sqrt(var / mass) / t.mean;
  return t;
}

TEST(SlowPhysicsGas, ItsTemperatureIsTheEnergyBalancesOfAMaxwellianGas) {
  BedModel m = default_bed_model();
  m.cache_dir = std::filesystem::path(::testing::TempDir()) / "shakedem_gas";
  m.bed.grains = 40, m.bed.width_m = 0.04;
  m.bed.radius_m = m.bed.radius_max_m = 1e-3;
  m.bed.settle_energy_fraction = 1e-6;  // frictionless discs of e = 0.98 creep
  m.sim.contact.normal = "linear_dashpot";
  m.sim.contact.tangential = "frictionless";
  m.sim.contact.clamp_attractive = false;  // the restitution is then e at every speed
  m.sim.contact.restitution = 0.98;
  m.sim.contact.stiffness_n_m = 1e5;  // contact time 40 us at the walls
  m.sim.dt_s = 2e-6;
  const SettledBed b = settle_bed(m);
  StatesOptions o;
  o.ramp_periods = 20, o.transient_periods = 200, o.observe_periods = 400;
  o.stress_samples_per_period = 0;
  const double f = 100;
  DrivenGasSpec s;
  s.grains = m.bed.grains, s.width_m = m.bed.width_m, s.radius_m = m.bed.radius_m;
  s.restitution = m.sim.contact.restitution, s.omega_rad_s = 2 * std::numbers::pi * f;
  s.gravity_m_s2 = m.sim.gravity_m_s2;
  double measured[2], theory[2], spread[2];
  const double amplitudes[2] = {3e-4, 6e-4};
  for (int k = 0; k < 2; ++k) {
    s.amplitude_m = amplitudes[k];
    const GasTemperature t = gas_temperature(bed_state(m, b, s.amplitude_m, f, o).fields);
    const DrivenGasTheory c = driven_gas_temperature(s);
    measured[k] = t.mean, theory[k] = c.temperature_m2_s2, spread[k] = t.spread;
    std::printf("A = %.1e m: theta = %.4g m^2/s^2, closed form %.4g (%+.1f %%), rows' spread %.1f %%; "
                "h = %.3g m, floor nu = %.3f; per kg: floor %.3g W, grains %.3g W, walls %.3g W\n",
                s.amplitude_m, t.mean, c.temperature_m2_s2, 100 * (t.mean / c.temperature_m2_s2 - 1),
                100 * t.spread, c.scale_height_m, c.floor_packing, c.floor_power_w_kg, c.grain_loss_w_kg,
                c.wall_loss_w_kg);
    EXPECT_NEAR(t.mean, c.temperature_m2_s2, t.spread * c.temperature_m2_s2) << "A = " << s.amplitude_m;
  }
  // The exponent of theta against A w between the two: the dilute limit's 2, less at finite density.
  const double slope = std::log(measured[1] / measured[0]) / std::log(2.0);
  const double slope_theory = std::log(theory[1] / theory[0]) / std::log(2.0);
  std::printf("d ln theta / d ln (A w): %.3f, closed form %.3f\n", slope, slope_theory);
  EXPECT_NEAR(slope, slope_theory, (spread[0] + spread[1]) / std::log(2.0));
}

}  // namespace
