// Observables and the Sampler (observe/observables.hpp, observe/sampler.hpp):
// the table's rows are well formed, and the Sampler's header and rows equal
// the observables formatted directly.
#include <algorithm>
#include <array>
#include <cctype>
#include <string>
#include <string_view>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "shakedem/experiment/column/column.hpp"
#include "shakedem/observe/sampler.hpp"

namespace {

using namespace shakedem;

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

TEST(Sampler, HeaderAndRowsAreTheObservablesInOrder) {
  ColumnSpec spec;
  spec.balls = 3;
  spec.plate_drive = sinusoid(1e-3);
  Simulation<2> sim(SimulationOptions{}, {spec.material});
  build_column(sim, spec, column_equilibrium_overlaps(spec, 9.81));
  sim.initialize();
  const std::array<std::string_view, 4> names = {"time_s", "y{}_m", "top_force_n", "kinetic_energy_j"};
  const Sampler<2> sampler(sim, names, 10);
  EXPECT_EQ(sampler.header(), "time_s,y0_m,y1_m,y2_m,top_force_n,kinetic_energy_j\n");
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
      expected += fmt::format("{:.9g},{:.12g},{:.12g},{:.12g},{:.9g},{:.9g}\n", s.time(), s.state().pos[n + 0],
                              s.state().pos[n + 1], s.state().pos[n + 2], s.normal_force(1, 2), s.kinetic_energy());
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
