// Every invalid parameter is refused when it is given (construction,
// add_particle, add_wall, initialize) with a ParameterError whose message
// names the parameter, its value and what is allowed ("key = value unit: must
// ..."), never silently accepted and never turned into a NaN later.
#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "shakedem/model/restitution_theory.hpp"
#include "shakedem/base/error.hpp"
#include "shakedem/engine/simulation.hpp"
#include "shakedem/experiment/collision/collision.hpp"
#include "shakedem/experiment/column/column.hpp"
#include "shakedem/geometry/drive.hpp"

namespace {

using shakedem::ParameterError;
using shakedem::Simulation;
using shakedem::SimulationOptions;
using shakedem::Vec;

const double kNaN = std::numeric_limits<double>::quiet_NaN();
const double kInf = std::numeric_limits<double>::infinity();

// Runs f, which must throw ParameterError; the message must contain `key`,
// the value as written (`value`) and the word "must" (what is allowed).
void expect_refused(const std::function<void()>& f, const std::string& key, const std::string& value,
                    const std::string& what) {
  try {
    f();
    ADD_FAILURE() << what << ": accepted, expected ParameterError naming " << key << " = " << value;
  } catch (const ParameterError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(key), std::string::npos) << what << ": message does not name " << key << ": " << msg;
    EXPECT_NE(msg.find(value), std::string::npos) << what << ": message does not give the value " << value << ": "
                                                  << msg;
    EXPECT_NE(msg.find("must"), std::string::npos) << what << ": message does not say what is allowed: " << msg;
    EXPECT_EQ(msg.find('\n'), std::string::npos) << what << ": message is not one line: " << msg;
  } catch (const std::exception& e) {
    ADD_FAILURE() << what << ": threw something else than ParameterError: " << e.what();
  }
}

void construct(const SimulationOptions& opt, std::vector<shakedem::Material> materials = {shakedem::Material{}}) {
  Simulation<2> sim(opt, std::move(materials));
}

TEST(Validation, SimulationOptions) {
  struct Case {
    std::function<void(SimulationOptions&)> set;
    std::string key, value;
  };
  const std::vector<Case> cases = {
      {[](SimulationOptions& o) { o.dt_s = 0.0; }, "dt_s", "0"},
      {[](SimulationOptions& o) { o.dt_s = -1e-6; }, "dt_s", "-1e-06"},
      {[](SimulationOptions& o) { o.dt_s = kNaN; }, "dt_s", "nan"},
      {[](SimulationOptions& o) { o.dt_s = kInf; }, "dt_s", "inf"},
      {[](SimulationOptions& o) { o.gravity_m_s2 = kNaN; }, "gravity_m_s2", "nan"},
      {[](SimulationOptions& o) { o.typical_speed_m_s = 0.0; }, "typical_speed_m_s", "0"},
      {[](SimulationOptions& o) { o.typical_speed_m_s = -2.0; }, "typical_speed_m_s", "-2"},
      {[](SimulationOptions& o) { o.max_dt_fraction = 1.5; }, "max_dt_fraction", "1.5"},
      {[](SimulationOptions& o) { o.max_overlap_fraction = 0.0; }, "max_overlap_fraction", "0"},
      {[](SimulationOptions& o) { o.skin_fraction = -0.1; }, "skin_fraction", "-0.1"},
      {[](SimulationOptions& o) { o.integrator = "rk4"; }, "integrator", "rk4"},
      {[](SimulationOptions& o) { o.gear_c0 = 0.0; }, "gear_c0", "0"},
      {[](SimulationOptions& o) { o.gear_c0 = 1.2; }, "gear_c0", "1.2"},
      {[](SimulationOptions& o) { o.gear_c0 = kNaN; }, "gear_c0", "nan"},
      {[](SimulationOptions& o) { o.contact.normal = "hertz"; }, "contact.normal", "hertz"},
      {[](SimulationOptions& o) { o.contact.tangential = "coulomb"; }, "contact.tangential", "coulomb"},
      {[](SimulationOptions& o) { o.contact.dissipation_s = -1e-6; }, "contact.dissipation_s", "-1e-06"},
      {[](SimulationOptions& o) { o.contact.dissipation_s = kNaN; }, "contact.dissipation_s", "nan"},
      {[](SimulationOptions& o) { o.contact.tangential_damping_kg_s = -0.3; }, "contact.tangential_damping_kg_s",
       "-0.3"},
      {[](SimulationOptions& o) { o.contact.friction = -0.5; }, "contact.friction", "-0.5"},
      {[](SimulationOptions& o) { o.contact.friction = kNaN; }, "contact.friction", "nan"},
      {[](SimulationOptions& o) {
         o.contact.normal = "linear_dashpot";
         o.contact.stiffness_n_m = 0.0;
       },
       "contact.stiffness_n_m", "0"},
      {[](SimulationOptions& o) {
         o.contact.normal = "linear_dashpot";
         o.contact.restitution = 1.5;
       },
       "contact.restitution", "1.5"},
      {[](SimulationOptions& o) {
         o.contact.normal = "linear_dashpot";
         o.contact.restitution = 0.0;
       },
       "contact.restitution", "0"},
      {[](SimulationOptions& o) {
         o.contact.normal = "linear_dashpot";
         o.contact.restitution = kNaN;
       },
       "contact.restitution", "nan"},
  };
  for (const Case& c : cases) {
    SimulationOptions opt;
    c.set(opt);
    expect_refused([&] { construct(opt); }, c.key, c.value, c.key + " = " + c.value);
  }
  // Valid keywords are listed in the message.
  SimulationOptions opt;
  opt.contact.normal = "hertz";
  try {
    construct(opt);
  } catch (const ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find("hertz_brilliantov, linear_dashpot"), std::string::npos) << e.what();
  }
}

TEST(Validation, Materials) {
  struct Case {
    std::function<void(shakedem::Material&)> set;
    std::string key, value;
  };
  const std::vector<Case> cases = {
      {[](shakedem::Material& m) { m.poisson = 0.5; }, "poisson", "0.5"},
      {[](shakedem::Material& m) { m.poisson = 0.6; }, "poisson", "0.6"},
      {[](shakedem::Material& m) { m.poisson = -1.0; }, "poisson", "-1"},
      {[](shakedem::Material& m) { m.poisson = kNaN; }, "poisson", "nan"},
      {[](shakedem::Material& m) { m.young_pa = 0.0; }, "young_pa", "0"},
      {[](shakedem::Material& m) { m.young_pa = -210e9; }, "young_pa", "-2.1e+11"},
      {[](shakedem::Material& m) { m.density_kg_m3 = -7700.0; }, "density_kg_m3", "-7700"},
      {[](shakedem::Material& m) { m.density_kg_m3 = kInf; }, "density_kg_m3", "inf"},
  };
  for (const Case& c : cases) {
    shakedem::Material m;
    c.set(m);
    // The key carries the material's name: materials.steel.poisson.
    expect_refused([&] { construct(SimulationOptions{}, {m}); }, "materials.steel." + c.key, c.value, c.key);
    expect_refused([&] { m.validate(); }, c.key, c.value, c.key + " (Material::validate)");
  }
  EXPECT_THROW(construct(SimulationOptions{}, {}), ParameterError);
}

TEST(Validation, Particles) {
  const auto add = [](double r, Vec<2> x, Vec<2> v, int material) {
    Simulation<2> sim{SimulationOptions{}};
    sim.add_particle(x, r, material, v);
  };
  const Vec<2> ok{{0.0, 0.1}};
  expect_refused([&] { add(-0.0125, ok, {}, 0); }, "radius_m", "-0.0125", "negative radius");
  expect_refused([&] { add(0.0, ok, {}, 0); }, "radius_m", "0", "zero radius");
  expect_refused([&] { add(kNaN, ok, {}, 0); }, "radius_m", "nan", "NaN radius");
  expect_refused([&] { add(0.0125, ok, {}, 3); }, "material", "3", "material index");
  expect_refused([&] { add(0.0125, ok, {}, -1); }, "material", "-1", "negative material index");
  expect_refused([&] { add(0.0125, Vec<2>{{kNaN, 0.0}}, {}, 0); }, "position_m", "nan", "NaN position");
  expect_refused([&] { add(0.0125, ok, Vec<2>{{0.0, kInf}}, 0); }, "velocity_m_s", "inf", "infinite velocity");
  // The message names the particle: particle[1].radius_m.
  expect_refused(
      [] {
        Simulation<2> sim{SimulationOptions{}};
        sim.add_particle(Vec<2>{{0.0, 0.1}}, 0.0125);
        sim.add_particle(Vec<2>{{0.0, 0.2}}, -1.0);
      },
      "particle[1].radius_m", "-1", "second particle");
  // The inertia keyword.
  expect_refused([] { shakedem::inertia_shape_from("cube"); }, "particles.inertia", "cube", "inertia keyword");
}

TEST(Validation, WallsAndDrives) {
  expect_refused(
      [] {
        Simulation<2> sim{SimulationOptions{}};
        shakedem::Wall<2> w = shakedem::horizontal_plate<2>("floor", 0.0);
        std::get<shakedem::Plane<2>>(w.shape).normal[1] = 2.0;
        sim.add_wall(w);
      },
      "wall.floor.normal", "2", "non-unit normal");
  expect_refused(
      [] {
        Simulation<2> sim{SimulationOptions{}};
        sim.add_wall(shakedem::horizontal_plate<2>("floor", kNaN));
      },
      "wall.floor.offset_m", "nan", "NaN wall offset");
  expect_refused(
      [] {
        Simulation<2> sim{SimulationOptions{}};
        shakedem::Wall<2> w = shakedem::horizontal_plate<2>("floor", 0.0);
        w.material = 2;
        sim.add_wall(w);
      },
      "wall.floor.material", "2", "wall material index");

  struct Case {
    std::function<void(shakedem::DriveSpec&)> set;
    std::string key, value;
  };
  const std::vector<Case> cases = {
      {[](shakedem::DriveSpec& d) { d.kind = "square"; }, "drive.kind", "square"},
      {[](shakedem::DriveSpec& d) { d.amplitude_m = -1e-3; }, "drive.amplitude_m", "-0.001"},
      {[](shakedem::DriveSpec& d) { d.amplitude_m = kNaN; }, "drive.amplitude_m", "nan"},
      {[](shakedem::DriveSpec& d) { d.frequency_hz = 0.0; }, "drive.frequency_hz", "0"},
      {[](shakedem::DriveSpec& d) { d.frequency_hz = -3.0; }, "drive.frequency_hz", "-3"},
      {[](shakedem::DriveSpec& d) { d.ramp_time_s = -1.0; }, "drive.ramp_time_s", "-1"},
      {[](shakedem::DriveSpec& d) {
         d.kind = "chirp";
         d.chirp_rate_hz_s = -0.5;
       },
       "drive.chirp_rate_hz_s", "-0.5"},
  };
  for (const Case& c : cases) {
    shakedem::DriveSpec d;
    c.set(d);
    expect_refused([&] { shakedem::Drive drive(d); }, c.key, c.value, c.key);
  }
}

TEST(Validation, Initialize) {
  // A step too large for the contact: dt = 1e-5 s against the ~8e-5 s contact
  // of two steel balls at 1 m/s (allowed: <= 0.1 x contact time).
  expect_refused(
      [] {
        SimulationOptions opt;
        opt.dt_s = 1e-5;
        Simulation<2> sim(opt);
        sim.add_particle(Vec<2>{{0.0, 0.1}}, 0.0125);
        sim.initialize();
      },
      "dt_s", "1e-05", "dt too large for the contact");
  // At the limit it is accepted (0.9 x the largest allowed step).
  {
    SimulationOptions opt;
    Simulation<2> probe(opt);
    probe.add_particle(Vec<2>{{0.0, 0.1}}, 0.0125);
    const double tc = probe.initialize().contact_time_s;
    opt.dt_s = 0.09 * tc;
    Simulation<2> sim(opt);
    sim.add_particle(Vec<2>{{0.0, 0.1}}, 0.0125);
    EXPECT_NO_THROW(sim.initialize());
  }
  // Nothing to simulate, and the order of calls.
  EXPECT_THROW(
      [] {
        Simulation<2> sim{SimulationOptions{}};
        sim.initialize();
      }(),
      ParameterError);
  EXPECT_THROW(
      [] {
        Simulation<2> sim{SimulationOptions{}};
        sim.add_particle(Vec<2>{{0.0, 0.1}}, 0.0125);
        sim.run(1);
      }(),
      ParameterError);
  EXPECT_THROW(
      [] {
        Simulation<2> sim{SimulationOptions{}};
        sim.add_particle(Vec<2>{{0.0, 0.1}}, 0.0125);
        sim.initialize();
        sim.add_particle(Vec<2>{{0.0, 0.2}}, 0.0125);
      }(),
      ParameterError);
}

TEST(Validation, Experiments) {
  const auto collide = [](std::function<void(shakedem::CollisionSpec&)> set) {
    shakedem::CollisionSpec s;
    set(s);
    shakedem::simulate_collision(s);
  };
  expect_refused([&] { collide([](auto& s) { s.speed_m_s = -1.0; }); }, "speed_m_s", "-1", "collision speed");
  expect_refused([&] { collide([](auto& s) { s.speed_m_s = kNaN; }); }, "speed_m_s", "nan", "NaN speed");
  expect_refused([&] { collide([](auto& s) { s.radius_m = 0.0; }); }, "radius_m", "0", "collision radius");
  expect_refused([&] { collide([](auto& s) { s.material.poisson = 0.5; }); }, "poisson", "0.5", "collision nu");
  expect_refused([&] { collide([](auto& s) { s.dt_s = -1e-9; }); }, "dt_s", "-1e-09", "collision dt");
  expect_refused([&] { collide([](auto& s) { s.steps_per_contact = 0.0; }); }, "steps_per_contact", "0",
                 "steps per contact");
  expect_refused([&] { collide([](auto& s) { s.contact.normal = "hooke"; }); }, "contact.normal", "hooke",
                 "collision normal law");
  expect_refused([&] { collide([](auto& s) { s.integrator = "euler"; }); }, "integrator", "euler",
                 "collision integrator");

  const auto column = [](std::function<void(shakedem::ColumnSpec&)> set) {
    shakedem::ColumnSpec c;
    set(c);
    Simulation<2> sim{SimulationOptions{}};
    build_column(sim, c, {});
  };
  expect_refused([&] { column([](auto& c) { c.balls = 0; }); }, "balls", "0", "column balls");
  expect_refused([&] { column([](auto& c) { c.radius_m = -0.0125; }); }, "radius_m", "-0.0125", "column radius");
  expect_refused([&] { column([](auto& c) { c.tube_clearance_m = -1e-4; }); }, "tube_clearance_m", "-0.0001",
                 "tube clearance");
  expect_refused([&] { column([](auto& c) { c.plate_height_m = kNaN; }); }, "plate_height_m", "nan",
                 "plate height");

  const double rho = 1.2e10, m_eff = 0.0315;
  for (double e : {0.0, 1.5, -0.2, kNaN}) {
    expect_refused([&] { shakedem::dissipation_for_restitution(e, rho, m_eff, 0.1, true); }, "restitution",
                   fmt::format("{:g}", e), "calibration restitution");
  }
  expect_refused([&] { shakedem::dissipation_for_restitution(0.9, rho, m_eff, 0.0, true); }, "speed_m_s", "0",
                 "calibration speed");
}

}  // namespace
