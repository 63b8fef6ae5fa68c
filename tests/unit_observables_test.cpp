// Observables and the Sampler (observe/observables.hpp, observe/sampler.hpp):
// the table's rows are well formed, com_height_m against closed forms, and
// the Sampler's header and rows equal the observables formatted directly.
#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>
#include <string_view>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "shakedem/experiment/column/column.hpp"
#include "shakedem/observe/sampler.hpp"

namespace {

using namespace shakedem;

constexpr double kEps = std::numeric_limits<double>::epsilon();

Drive sinusoid(double amplitude_m) {
  DriveSpec d;
  d.kind = "sinusoid";
  d.amplitude_m = amplitude_m;
  d.frequency_hz = 15.0;
  return Drive(d);
}

TEST(Observables, EveryRowIsOneFunctionWithItsUnitInItsName) {
  for (const Observable<2>& o : kObservables<2>) {
    EXPECT_NE(o.scalar == nullptr, o.per_grain == nullptr) << o.name << ": exactly one function";
    std::string suffix = "_";
    for (char c : o.unit) suffix += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    EXPECT_TRUE(o.name.ends_with(suffix)) << o.name << " unit " << o.unit;
    EXPECT_EQ(o.per_grain != nullptr, o.name.find("{}") != std::string_view::npos) << o.name;
    EXPECT_FALSE(o.help.empty()) << o.name;
    EXPECT_GE(o.digits, 6) << o.name;
  }
}

// Two grains of radii R and 2R (same density: masses m and 8 m), apart and
// above a plate at offset 0.1 m driven by A cos(w t): at t = 0 the plate is at
// 0.1 + A, and the centre of mass is at (1 y_a + 8 y_b) / 9.
TEST(Observables, ComHeightWeighsByMass) {
  const double a = 1e-3, ya = 0.3, yb = 0.6;
  Simulation<2> sim(SimulationOptions{}, {Material{}});
  sim.add_wall(horizontal_plate<2>("plate", 0.1, sinusoid(a)));
  sim.add_particle({0.0, ya}, 0.01);
  sim.add_particle({0.5, yb}, 0.02);
  sim.initialize();
  const double expected = (ya + 8.0 * yb) / 9.0 - (0.1 + a);
  EXPECT_NEAR(com_height_m(sim), expected, 8 * kEps * yb);
  EXPECT_EQ(plate_level_m(sim), 0.1 + a);
  EXPECT_EQ(grain_height_m(sim, 1), yb);
}

// A column of N equal balls (radius R) resting on the plate: contact k (k = 0
// the plate) carries (N - k) m g with the Hertz overlap xi_k = (W_k / rho_k)^(2/3),
// rho_k = (4/3) E* sqrt(R_eff), E* = Y / (2 (1 - nu^2)), R_eff = R at the plate
// and R / 2 between grains. Grain i sits at (2 i + 1) R - sum_{k <= i} xi_k
// above the plate, so the centre of mass is at
//   N R - (1 / N) sum_k (N - k) xi_k.
TEST(Observables, ComHeightOfARestingColumn) {
  const int n = 7;
  ColumnSpec spec;
  spec.balls = n;
  spec.plate_height_m = 0.05;
  spec.plate_drive = sinusoid(2e-3);
  SimulationOptions opt;
  Simulation<2> sim(opt, {spec.material});
  build_column(sim, spec, column_equilibrium_overlaps(spec, opt.gravity_m_s2));
  sim.initialize();

  const Material& mat = spec.material;
  const double r = spec.radius_m;
  const double m = 4.0 / 3.0 * std::numbers::pi * r * r * r * mat.density_kg_m3;
  const double estar = mat.young_pa / (2.0 * (1.0 - mat.poisson * mat.poisson));
  double sum = 0.0;
  for (int k = 0; k < n; ++k) {
    const double rho = 4.0 / 3.0 * estar * std::sqrt(k == 0 ? r : r / 2.0);
    const double xi = std::pow((n - k) * m * opt.gravity_m_s2 / rho, 2.0 / 3.0);
    sum += (n - k) * xi;
  }
  const double expected = n * r - sum / n;
  // The overlaps (~1e-6 m) agree to ~1e-15 relative; the heights (~0.2 m) carry
  // rounding of ~n eps 0.2 m each.
  EXPECT_NEAR(com_height_m(sim), expected, 4.0 * n * kEps * 0.25);
  EXPECT_GT(n * r - com_height_m(sim), 1e-6);  // the overlaps are seen
}

TEST(Sampler, HeaderAndRowsAreTheObservablesInOrder) {
  ColumnSpec spec;
  spec.balls = 3;
  spec.plate_drive = sinusoid(1e-3);
  Simulation<2> sim(SimulationOptions{}, {spec.material});
  build_column(sim, spec, column_equilibrium_overlaps(spec, 9.81));
  sim.initialize();
  const std::array<std::string_view, 4> names = {"time_s", "y{}_m", "top_force_n", "com_height_m"};
  const Sampler<2> sampler(sim, names, 10);
  EXPECT_EQ(sampler.header(), "time_s,y0_m,y1_m,y2_m,top_force_n,com_height_m\n");
  std::string out;
  sim.run(25, [&](const Simulation<2>& s) {
    if (sampler.due(s)) sampler.append_row(s, out);
    return true;
  });
  std::string expected;
  Simulation<2> again(SimulationOptions{}, {spec.material});
  build_column(again, spec, column_equilibrium_overlaps(spec, 9.81));
  again.initialize();
  again.run(25, [&](const Simulation<2>& s) {
    if (s.step_count() % 10 == 0) {
      const std::size_t n = s.size();
      expected += fmt::format("{:.9g},{:.12g},{:.12g},{:.12g},{:.9g},{:.12g}\n", s.time(), s.state().pos[n + 0],
                              s.state().pos[n + 1], s.state().pos[n + 2], s.normal_force(1, 2), com_height_m(s));
    }
    return true;
  });
  EXPECT_EQ(out, expected);
  EXPECT_EQ(std::count(out.begin(), out.end(), '\n'), 2);  // steps 10 and 20
}

TEST(Sampler, UnknownNameListsEveryObservable) {
  Simulation<2> sim(SimulationOptions{}, {Material{}});
  sim.add_particle({0.0, 0.1}, 0.01);
  sim.initialize();
  const std::array<std::string_view, 2> names = {"time_s", "temperature_k"};
  try {
    Sampler<2> s(sim, names);
    FAIL() << "no error for temperature_k";
  } catch (const ParameterError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("temperature_k"), std::string::npos) << msg;
    for (const Observable<2>& o : kObservables<2>)
      EXPECT_NE(msg.find(std::string(o.name)), std::string::npos) << o.name << " missing in: " << msg;
  }
  const std::array<std::string_view, 1> ok = {"time_s"};
  EXPECT_THROW(Sampler<2>(sim, ok, 0), ParameterError);
}

}  // namespace
