// Scenario TOML (issue 3): the built-in default is the paper's Table 1 and
// round-trips through to_toml/parse_scenario; typos (unknown keys or
// sections) are errors listing the valid ones; wrong types and broken TOML
// are errors naming the key or file:line; a restitution at a reference speed
// becomes the A_d that the restitution theory gives.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "shakedem/model/material.hpp"
#include "shakedem/model/restitution_theory.hpp"
#include "shakedem/io/scenario.hpp"
#include "scenario_test_support.hpp"

namespace {

using shakedem::ParameterError;
using shakedem::Scenario;

using scenario_test::body;
using scenario_test::contains;
using scenario_test::error_of_parse;

TEST(Scenario, DefaultIsThePapersTableOne) {
  const Scenario s = shakedem::default_scenario();
  const auto& c = s.model.column;
  const auto& sim = s.model.sim;
  EXPECT_EQ(c.radius_m, 12.5e-3);
  EXPECT_EQ(c.material.density_kg_m3, 7700.0);
  EXPECT_EQ(c.material.poisson, 0.29);
  EXPECT_EQ(c.material.young_pa, 210e9);
  EXPECT_EQ(sim.contact.friction, 0.5);
  EXPECT_EQ(sim.contact.tangential_damping_kg_s, 0.3);
  EXPECT_EQ(sim.dt_s, 1e-6);
  EXPECT_EQ(sim.integrator, "gear5");
  EXPECT_EQ(sim.gravity_m_s2, 9.81);
  EXPECT_EQ(sim.contact.normal, "hertz_brilliantov");
  EXPECT_EQ(sim.contact.tangential, "haff_werner");
  EXPECT_EQ(sim.contact.dissipation_s, 3e-6);  // the reading of the paper's "0.3" (docs/model.md)
  EXPECT_NEAR(sim.gear_c0, 19.0 / 90.0, 1e-16);
  EXPECT_EQ(s.onset.fmin_hz, 6.0);
  EXPECT_EQ(s.onset.fmax_hz, 22.0);
  EXPECT_EQ(s.onset.tolerance_hz, 0.01);
  EXPECT_EQ(s.onset.ramp_periods, 10.0);
  EXPECT_EQ(s.onset.hold_periods, 10.0);
  EXPECT_EQ(s.onset.protocol, shakedem::Protocol::ramp);
}

TEST(Scenario, DefaultRoundTrips) {
  const Scenario d = shakedem::default_scenario();
  const std::string text = shakedem::to_toml(d);
  Scenario back = shakedem::parse_scenario(text, "default.toml");
  shakedem::finalize(back);
  EXPECT_EQ(body(shakedem::to_toml(back)), body(text));
  EXPECT_EQ(back.model.sim.contact.dissipation_s, d.model.sim.contact.dissipation_s);
  EXPECT_EQ(back.model.sim.gear_c0, d.model.sim.gear_c0);  // 19/90 to the last bit
  EXPECT_EQ(back.source, "default.toml");
  // The speed-only simulation options are written with their defaults and read back.
  EXPECT_TRUE(contains(text, "\n[integrator]\n")) << text;
  EXPECT_TRUE(contains(text, "\nthreads = 1  # ")) << text;
  EXPECT_TRUE(contains(text, "\npair_search = \"auto\"  # ")) << text;
  EXPECT_EQ(back.model.sim.threads, shakedem::SimulationOptions{}.threads);
  EXPECT_EQ(back.model.sim.pair_search, shakedem::SimulationOptions{}.pair_search);
}

TEST(Scenario, ThreadsAndPairSearchAreRead) {
  Scenario s = shakedem::parse_scenario("[integrator]\nthreads = 3\npair_search = \"cell_list\"\n", "t.toml");
  shakedem::finalize(s);
  EXPECT_EQ(s.model.sim.threads, 3);
  EXPECT_EQ(s.model.sim.pair_search, "cell_list");
  EXPECT_TRUE(contains(shakedem::to_toml(s), "\nthreads = 3  # "));
  EXPECT_TRUE(contains(shakedem::to_toml(s), "\npair_search = \"cell_list\"  # "));
  Scenario all = shakedem::parse_scenario("[integrator]\nthreads = 0\npair_search = \"all_pairs\"\n", "a.toml");
  EXPECT_EQ(all.model.sim.threads, 0);  // 0: all cores
  EXPECT_EQ(all.model.sim.pair_search, "all_pairs");
  // Only these two keys: the rest of the simulation options keep the defaults.
  EXPECT_EQ(all.model.sim.dt_s, 1e-6);
  EXPECT_EQ(all.model.sim.integrator, "gear5");
}

TEST(Scenario, EveryKeyRoundTripsBitForBit) {
  Scenario s = shakedem::default_scenario();
  s.model.column.balls = 7;
  s.model.column.radius_m = 0.1 + 0.2;  // 0.30000000000000004: needs all 17 digits
  s.model.column.material.density_kg_m3 = 7812.345678901234;
  s.model.column.material.young_pa = 2.0e11 / 3.0;
  s.model.column.material.poisson = 1.0 / 3.0;
  s.model.column.inertia = shakedem::InertiaShape::disc;
  s.model.column.tube = false;
  s.model.column.tube_clearance_m = 1e-4 / 3.0;
  s.model.sim.contact.dissipation_s = std::nextafter(3e-6, 1.0);
  s.model.sim.contact.clamp_attractive = false;
  s.model.sim.contact.friction = 0.25;
  s.model.sim.integrator = "velocity_verlet";
  s.model.sim.gear_c0 = 19.0 / 120.0;
  s.model.sim.gravity_m_s2 = 9.80665;
  s.model.sim.threads = 0;
  s.model.sim.pair_search = "cell_list";
  s.amplitude_m = 1.5e-3;
  s.onset.protocol = shakedem::Protocol::chirp;
  s.onset.fmin_hz = 5.5;
  s.onset.tolerance_hz = 1e-3 / 7.0;
  s.onset.chirp_rate_hz_s = 0.05;
  s.output_interval_s = 2.5e-5;
  const std::string text = shakedem::to_toml(s);
  const Scenario b = shakedem::parse_scenario(text, "x.toml");
  EXPECT_EQ(body(shakedem::to_toml(b)), body(text));
  EXPECT_EQ(b.model.column.balls, 7);
  EXPECT_EQ(b.model.column.radius_m, 0.1 + 0.2);
  EXPECT_EQ(b.model.column.material.young_pa, 2.0e11 / 3.0);
  EXPECT_EQ(b.model.column.material.poisson, 1.0 / 3.0);
  EXPECT_EQ(b.model.column.inertia, shakedem::InertiaShape::disc);
  EXPECT_FALSE(b.model.column.tube);
  EXPECT_EQ(b.model.column.tube_clearance_m, 1e-4 / 3.0);
  EXPECT_EQ(b.model.sim.contact.dissipation_s, std::nextafter(3e-6, 1.0));
  EXPECT_FALSE(b.model.sim.contact.clamp_attractive);
  EXPECT_EQ(b.model.sim.integrator, "velocity_verlet");
  EXPECT_EQ(b.model.sim.gear_c0, 19.0 / 120.0);
  EXPECT_EQ(b.model.sim.gravity_m_s2, 9.80665);
  EXPECT_EQ(b.model.sim.threads, 0);
  EXPECT_EQ(b.model.sim.pair_search, "cell_list");
  EXPECT_EQ(b.amplitude_m, 1.5e-3);
  EXPECT_EQ(b.onset.protocol, shakedem::Protocol::chirp);
  EXPECT_EQ(b.onset.tolerance_hz, 1e-3 / 7.0);
  EXPECT_EQ(b.output_interval_s, 2.5e-5);
}

TEST(Scenario, PartialFileKeepsTheDefaults) {
  Scenario s = shakedem::parse_scenario("[grains]\ncount = 2\n[plate]\namplitude_m = 2e-3\n", "p.toml");
  shakedem::finalize(s);
  EXPECT_EQ(s.model.column.balls, 2);
  EXPECT_EQ(s.amplitude_m, 2e-3);
  EXPECT_EQ(s.model.column.radius_m, 12.5e-3);
  EXPECT_EQ(s.model.sim.contact.dissipation_s, 3e-6);
  // Integers are accepted for real-valued keys.
  Scenario t = shakedem::parse_scenario("[onset]\nfmax_hz = 20\n", "t.toml");
  EXPECT_EQ(t.onset.fmax_hz, 20.0);
}

TEST(Scenario, UnknownKeyListsTheValidOnes) {
  const std::string msg = error_of_parse("[grains]\ncount = 2\nradus_m = 0.01\n");
  EXPECT_TRUE(contains(msg, "grains.radus_m")) << msg;
  EXPECT_TRUE(contains(msg, "valid keys: count, radius_m, density_kg_m3, young_pa, poisson, inertia")) << msg;
  const std::string msg2 = error_of_parse("[onset]\nfmax = 20\n");
  EXPECT_TRUE(contains(msg2, "onset.fmax")) << msg2;
  EXPECT_TRUE(contains(msg2, "fmin_hz")) << msg2;
  EXPECT_TRUE(contains(msg2, "chirp_rate_hz_s")) << msg2;
  const std::string msg3 = error_of_parse("[integrator]\nthread = 2\n");
  EXPECT_TRUE(contains(msg3, "valid keys: kind, dt_s, gear_c0, typical_speed_m_s, threads, pair_search")) << msg3;
}

TEST(Scenario, UnknownSectionListsTheValidOnes) {
  const std::string msg = error_of_parse("[grain]\ncount = 2\n");
  EXPECT_TRUE(contains(msg, "[grain]")) << msg;
  EXPECT_TRUE(contains(msg, "valid sections: experiment, grains, contact, integrator, gravity, tube, plate, bed, bed_onset, bed_run, onset, output"))
      << msg;
  // A top-level key is not a section either.
  const std::string msg2 = error_of_parse("count = 2\n");
  EXPECT_TRUE(contains(msg2, "count")) << msg2;
  EXPECT_TRUE(contains(msg2, "valid sections")) << msg2;
  // A known section's name used as a key.
  const std::string msg3 = error_of_parse("grains = 2\n");
  EXPECT_TRUE(contains(msg3, "grains = 2")) << msg3;
  EXPECT_TRUE(contains(msg3, "section")) << msg3;
}

TEST(Scenario, WrongTypesNameTheKey) {
  struct Case {
    const char* toml;
    const char* key;
    const char* allowed;
  };
  for (const Case& c : {
           Case{"[grains]\ncount = \"two\"\n", "grains.count = \"two\"", "integer"},
           Case{"[grains]\ncount = 2.5\n", "grains.count = 2.5", "integer"},
           Case{"[grains]\ncount = 0\n", "grains.count = 0", "integer in [1, 1000000]"},
           Case{"[plate]\namplitude_m = \"1mm\"\n", "plate.amplitude_m = \"1mm\"", "number in m"},
           Case{"[tube]\nenabled = 1\n", "tube.enabled = 1", "true or false"},
           Case{"[integrator]\nkind = 5\n", "integrator.kind = 5", "string"},
           Case{"[onset]\nprotocol = \"rmp\"\n", "onset.protocol = rmp", "ramp, paper, wiggle, chirp"},
           Case{"[grains]\ninertia = \"cube\"\n", "grains.inertia = cube", "sphere, disc"},
           Case{"[onset]\nfmin_hz = [6, 7]\n", "onset.fmin_hz", "number"},
           Case{"[integrator]\nthreads = -1\n", "integrator.threads = -1", "integer number of threads in [0, 1024]"},
           Case{"[integrator]\nthreads = 2.5\n", "integrator.threads = 2.5", "integer number of threads"},
           Case{"[integrator]\nthreads = \"all\"\n", "integrator.threads = \"all\"", "0: all cores"},
           Case{"[integrator]\nthreads = 5000\n", "integrator.threads = 5000", "[0, 1024]"},
           Case{"[integrator]\npair_search = \"cells\"\n", "integrator.pair_search = cells",
                "must be one of auto, all_pairs, cell_list"},
           Case{"[integrator]\npair_search = 1\n", "integrator.pair_search = 1", "string"},
       }) {
    const std::string msg = error_of_parse(c.toml);
    EXPECT_TRUE(contains(msg, c.key)) << c.toml << " -> " << msg;
    EXPECT_TRUE(contains(msg, c.allowed)) << c.toml << " -> " << msg;
  }
}

TEST(Scenario, InvalidValuesNameTheKey) {
  for (const auto& [toml, key] : std::initializer_list<std::pair<const char*, const char*>>{
           {"[plate]\namplitude_m = 0\n", "plate.amplitude_m"},
           {"[plate]\namplitude_m = nan\n", "plate.amplitude_m"},
           {"[integrator]\ndt_s = -1e-6\n", "integrator.dt_s"},
           {"[grains]\nradius_m = 0\n", "grains.radius_m"},
           {"[grains]\npoisson = 0.5\n", "poisson"},
           {"[onset]\nfmin_hz = 22\n", "fmin"},
           {"[onset]\ntolerance_hz = 0\n", "tolerance_hz"},
           {"[output]\ninterval_s = 0\n", "output.interval_s"},
           {"[contact]\nrestitution = 1.5\nrestitution_speed_m_s = 1\n", "contact.restitution"},
           {"[contact]\nnormal = \"hooke\"\n", "hooke"},
       }) {
    const std::string msg = error_of_parse(toml);
    EXPECT_TRUE(contains(msg, key)) << toml << " -> " << msg;
  }
}

TEST(Scenario, BrokenTomlGivesFileAndLine) {
  // The error is on line 3 (a value that is not one).
  const std::string msg = error_of_parse("[grains]\ncount = 2\nradius_m = = 0.01\n", "broken.toml");
  EXPECT_EQ(msg.rfind("broken.toml:3:", 0), 0u) << msg;
  EXPECT_TRUE(contains(msg, "broken TOML")) << msg;
  // An unclosed section header on line 2.
  const std::string msg2 = error_of_parse("# comment\n[grains\ncount = 2\n", "b2.toml");
  EXPECT_EQ(msg2.rfind("b2.toml:2:", 0), 0u) << msg2;
  // A key given twice (line 3).
  const std::string msg3 = error_of_parse("[grains]\ncount = 2\ncount = 3\n", "b3.toml");
  EXPECT_EQ(msg3.rfind("b3.toml:3:", 0), 0u) << msg3;
}

TEST(Scenario, LoadFromFile) {
  std::string tmpl = (std::filesystem::temp_directory_path() / "shakedem_unit_scenario_XXXXXX").string();
  ASSERT_NE(::mkdtemp(tmpl.data()), nullptr);
  const std::filesystem::path dir = tmpl;
  const auto good = dir / "good.toml";
  std::ofstream(good) << "[grains]\ncount = 3\n";
  EXPECT_EQ(shakedem::load_scenario(good).model.column.balls, 3);
  EXPECT_EQ(shakedem::load_scenario(good).source, good.string());

  const auto broken = dir / "broken.toml";
  std::ofstream(broken) << "[grains]\n\ncount = \"\n";
  try {
    (void)shakedem::load_scenario(broken);
    ADD_FAILURE() << "broken TOML accepted";
  } catch (const ParameterError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(broken.string() + ":3:", 0), 0u) << e.what();
  }
  for (const auto& missing : {dir / "missing.toml", dir}) {
    try {
      (void)shakedem::load_scenario(missing);
      ADD_FAILURE() << missing << " accepted";
    } catch (const ParameterError& e) {
      EXPECT_TRUE(contains(e.what(), missing.string())) << e.what();
      EXPECT_TRUE(contains(e.what(), missing == dir ? "not a regular file" : "cannot read")) << e.what();
    }
  }
  std::filesystem::remove_all(dir);
}

// A restitution e at an impact speed v is converted by the restitution theory
// of two equal grains (rho of R_eff = R/2, m_eff = m/2): the A_d found must
// make the theory's collision at v give e again (the bisection on the scaled
// damping a stops at 1e-12 relative, so e comes back to ~1e-12).
TEST(Scenario, RestitutionBecomesDissipation) {
  Scenario s = shakedem::parse_scenario("[contact]\nrestitution = 0.8\nrestitution_speed_m_s = 0.5\n", "e.toml");
  shakedem::finalize(s);
  const auto& c = s.model.column;
  const double m = 4.0 / 3.0 * std::numbers::pi * std::pow(c.radius_m, 3) * c.material.density_kg_m3;
  const double rho = 2.0 * c.material.young_pa * std::sqrt(0.5 * c.radius_m) /
                     (3.0 * (1.0 - c.material.poisson * c.material.poisson));  // the paper's eq. (17)
  const double a_d = s.model.sim.contact.dissipation_s;
  EXPECT_NEAR(a_d, shakedem::dissipation_for_restitution(0.8, rho, 0.5 * m, 0.5, true), 1e-12 * a_d);
  EXPECT_NEAR(shakedem::hertz_brilliantov_collision(rho, 0.5 * m, a_d, 0.5, true).restitution, 0.8, 1e-9);
  EXPECT_NE(a_d, 3e-6);

  // Unclamped law: a different A_d for the same restitution.
  Scenario u = shakedem::parse_scenario(
      "[contact]\nrestitution = 0.8\nrestitution_speed_m_s = 0.5\nclamp_attractive = false\n", "u.toml");
  shakedem::finalize(u);
  EXPECT_NEAR(u.model.sim.contact.dissipation_s, shakedem::dissipation_for_restitution(0.8, rho, 0.5 * m, 0.5, false),
              1e-12 * a_d);

  // Without the speed it cannot be converted.
  const std::string msg = error_of_parse("[contact]\nrestitution = 0.8\n");
  EXPECT_TRUE(contains(msg, "contact.restitution_speed_m_s")) << msg;
  // restitution = 0 (the default) leaves dissipation_s as given.
  Scenario d = shakedem::parse_scenario("[contact]\ndissipation_s = 5e-6\n", "d.toml");
  shakedem::finalize(d);
  EXPECT_EQ(d.model.sim.contact.dissipation_s, 5e-6);
}

TEST(Scenario, RestitutionOfTheLinearLawIsItsConstant) {
  Scenario s = shakedem::parse_scenario("[contact]\nnormal = \"linear_dashpot\"\nrestitution = 0.7\n", "l.toml");
  shakedem::finalize(s);
  EXPECT_EQ(s.model.sim.contact.restitution, 0.7);
}

}  // namespace
