// The bed's observables on hand-built states (closed forms), its top-layer
// rule, the fill, and the validation of its spec.
//
//  - centre of mass: mass-weighted (m proportional to R^3) mean height;
//  - granular temperature: (1 / (D N)) sum |v - V_cm|^2 of a known velocity
//    set, unchanged by a common velocity (Galilean invariance);
//  - top layer airborne: false while it rests on the layer below, true once
//    lifted, also when it touches a side wall or its grains touch each other;
//  - the random fill has no overlaps and is reproducible from the seed;
//  - bad specs name the key.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "shakedem/experiment/bed/bed.hpp"
#include "shakedem/model/model.hpp"

namespace {

using shakedem::BedSpec;
using shakedem::ParameterError;
using shakedem::SettledBed;
using shakedem::Simulation;
using V2 = shakedem::Vec<2>;
using V3 = shakedem::Vec<3>;

constexpr double kR = 5e-3;

shakedem::SimulationOptions options() {
  shakedem::SimulationOptions o = shakedem::default_bed_model().sim;
  o.report_restitution = false;
  return o;
}

TEST(BedObservables, CentreOfMassIsMassWeighted) {
  Simulation<2> sim(options());
  sim.add_wall(shakedem::horizontal_plate<2>("floor", 0.0));
  sim.add_particle(V2{0.0, 0.1}, kR);
  sim.add_particle(V2{0.1, 0.2}, 2.0 * kR);  // 8 times the mass
  sim.initialize();
  EXPECT_NEAR(shakedem::centre_of_mass_height(sim), (1.0 * 0.1 + 8.0 * 0.2) / 9.0, 1e-15);
  SettledBed s;
  s.dimension = 2;
  s.pos = {0.0, 0.1, 0.1, 0.2};
  s.radius = {kR, 2.0 * kR};
  EXPECT_NEAR(shakedem::centre_of_mass_height(s), (1.0 * 0.1 + 8.0 * 0.2) / 9.0, 1e-15);
}

// Four grains far apart with velocities (1, 0), (-1, 0), (0, 2), (0, -2) m/s
// plus a common u: V_cm = u, sum |v - V_cm|^2 = 10 m^2/s^2, T = 10 / (2 * 4).
TEST(BedObservables, GranularTemperatureOfKnownVelocities) {
  for (const V2 u : {V2{0.0, 0.0}, V2{3.0, -1.5}}) {
    shakedem::SimulationOptions o = options();
    o.gravity_m_s2 = 0.0;
    Simulation<2> sim(o);
    const V2 v[4] = {{1.0, 0.0}, {-1.0, 0.0}, {0.0, 2.0}, {0.0, -2.0}};
    for (int i = 0; i < 4; ++i) sim.add_particle(V2{0.1 * i, 0.5}, kR, 0, v[i] + u);
    sim.initialize();
    EXPECT_NEAR(shakedem::granular_temperature(sim), 1.25, 1e-14);
  }
  // 3D: (1, 2, 3) and -(1, 2, 3): T = 2 * 14 / (3 * 2).
  Simulation<3> sim3(options());
  sim3.add_particle(V3{0.0, 0.0, 0.5}, kR, 0, V3{1.0, 2.0, 3.0});
  sim3.add_particle(V3{0.1, 0.0, 0.5}, kR, 0, V3{-1.0, -2.0, -3.0});
  sim3.initialize();
  EXPECT_NEAR(shakedem::granular_temperature(sim3), 28.0 / 6.0, 1e-14);
}

// Two layers of three grains stacked squarely on the floor (overlaps delta),
// the top layer resting on the bottom one, then lifted by 2 delta + 1 um.
struct Stack {
  double delta = 1e-7;  // m
  std::vector<std::size_t> top{3, 4, 5};
  std::vector<char> in_top{0, 0, 0, 1, 1, 1};
  Simulation<2> build(double lift_m, bool top_touch_each_other, bool top_touch_wall) const {
    Simulation<2> sim(options());
    sim.add_wall(shakedem::horizontal_plate<2>("floor", 0.0));
    const double w = 0.1;
    sim.add_wall(shakedem::side_wall<2>("left", 0, 0.0, +1.0));
    sim.add_wall(shakedem::side_wall<2>("right", 0, w, -1.0));
    const double step = 2.0 * kR - (top_touch_each_other ? delta : 0.0);
    const double x0 = top_touch_wall ? w - kR + delta - 2.0 * step : 0.05;
    for (int layer = 0; layer < 2; ++layer)
      for (int k = 0; k < 3; ++k) {
        const double z = layer == 0 ? kR - delta : 3.0 * kR - 2.0 * delta + lift_m;
        sim.add_particle(V2{x0 + k * step, z}, kR);  // square stacking: grain k + 3 on grain k
      }
    sim.initialize();
    return sim;
  }
};

TEST(BedObservables, TopLayerAirborneOnlyWhenLifted) {
  const Stack st;
  {
    const Simulation<2> sim = st.build(0.0, false, false);
    EXPECT_GT(sim.overlap(0, 3), 0.0);
    EXPECT_FALSE(shakedem::top_layer_airborne(sim, st.top, st.in_top));
  }
  const double lift = 2.0 * st.delta + 1e-6;
  {
    const Simulation<2> sim = st.build(lift, false, false);
    EXPECT_LT(sim.overlap(0, 3), 0.0);
    EXPECT_TRUE(shakedem::top_layer_airborne(sim, st.top, st.in_top));
  }
  {  // contacts inside the layer and with a side wall do not hold it up
    const Simulation<2> sim = st.build(lift, true, true);
    EXPECT_GT(sim.overlap(3, 4), 0.0);
    EXPECT_GT(sim.wall_overlap(5, 2), 0.0);
    EXPECT_TRUE(shakedem::top_layer_airborne(sim, st.top, st.in_top));
  }
  {  // one grain of the layer resting on the floor holds it
    Stack one = st;
    one.in_top = {1, 0, 0, 1, 1, 1};
    one.top = {0, 3, 4, 5};
    const Simulation<2> sim = st.build(lift, false, false);
    EXPECT_GT(sim.wall_overlap(0, 0), 0.0);
    EXPECT_FALSE(shakedem::top_layer_airborne(sim, one.top, one.in_top));
  }
}

// The observers' pairs (Simulation::for_each_pair_in_reach): every
// overlapping pair of a falling, colliding 3D fill is among them, after
// each of many steps, so top_layer_airborne and the frames' contact counts
// see every contact that testing all n (n - 1) / 2 pairs would.
TEST(BedObservables, PairsInReachHoldEveryOverlap) {
  BedSpec b;
  b.dimension = 3;
  b.grains = 150;
  b.radius_m = 5e-3;
  b.radius_max_m = 6e-3;
  b.width_m = 0.06;
  const SettledBed fill = shakedem::random_fill(b);
  Simulation<3> sim(options());
  sim.add_wall(shakedem::horizontal_plate<3>("floor", 0.0));
  for (int axis = 0; axis < 2; ++axis) {
    sim.add_wall(shakedem::side_wall<3>(axis ? "y0" : "x0", axis, 0.0, +1.0));
    sim.add_wall(shakedem::side_wall<3>(axis ? "y1" : "x1", axis, b.width_m, -1.0));
  }
  for (std::size_t i = 0; i < fill.size(); ++i)
    sim.add_particle(V3{fill.pos[i], fill.pos[fill.size() + i], fill.pos[2 * fill.size() + i]}, fill.radius[i]);
  sim.initialize();
  std::size_t seen_contacts = 0;
  for (int round = 0; round < 40; ++round) {
    sim.run(5000);
    std::size_t all = 0, reach = 0;
    for (std::size_t i = 0; i < sim.size(); ++i)
      for (std::size_t j = i + 1; j < sim.size(); ++j) all += sim.overlap(i, j) > 0.0;
    sim.for_each_pair_in_reach([&](std::size_t i, std::size_t j) { reach += sim.overlap(i, j) > 0.0; });
    ASSERT_EQ(reach, all) << "after " << sim.step_count() << " steps";
    seen_contacts += all;
  }
  EXPECT_GT(seen_contacts, 100u);  // the fill has landed: the check saw contacts
  EXPECT_GT(sim.rebuild_count(), 3);  // and lists rebuilt as it fell
}

// packing_fraction against its definition computed the plain way: every
// point of the window (spacing d / 12 in 3D, d / 40 in 2D, 2 d from the walls,
// the floor and the surface) tested against every grain. The same fraction,
// exactly, for a 3D box, a cylinder and a 2D box.
double packing_by_every_grain(const SettledBed& s, const BedSpec& b) {
  const int dim = s.dimension;
  const std::size_t n = s.size();
  double rs = 0;
  for (double r : s.radius) rs += r;
  const double d = 2.0 * rs / static_cast<double>(n);
  double surface = 0;
  const std::vector<std::size_t> top = shakedem::top_layer(s);
  for (std::size_t i : top) surface += s.z(i) + s.radius[i];
  surface /= static_cast<double>(top.size());
  const double lo = 2.0 * d, hi_x = b.width_m - 2.0 * d, hi_z = surface - 2.0 * d;
  const double h = d / (dim == 2 ? 40.0 : 12.0);
  const auto nx = static_cast<long>(std::floor((hi_x - lo) / h)), nz = static_cast<long>(std::floor((hi_z - lo) / h));
  const long ny = dim == 3 ? nx : 1;
  long inside = 0, total = 0;
  for (long ix = 0; ix < nx; ++ix)
    for (long iy = 0; iy < ny; ++iy)
      for (long iz = 0; iz < nz; ++iz) {
        double p[3] = {lo + (static_cast<double>(ix) + 0.5) * h, lo + (static_cast<double>(iy) + 0.5) * h, 0};
        p[dim - 1] = lo + (static_cast<double>(iz) + 0.5) * h;
        if (b.container == "cylinder" && !shakedem::inside_container(b, p[0], p[1], lo)) continue;
        ++total;
        for (std::size_t i = 0; i < n; ++i) {
          double d2 = 0;
          for (int a = 0; a < dim; ++a) d2 += (p[a] - s.pos[a * n + i]) * (p[a] - s.pos[a * n + i]);
          if (d2 < s.radius[i] * s.radius[i]) {
            ++inside;
            break;
          }
        }
      }
  return static_cast<double>(inside) / static_cast<double>(total);
}

TEST(BedProperties, PackingFractionIsItsDefinition) {
  for (const char* shape : {"box3", "cylinder", "box2"}) {
    BedSpec b;
    b.dimension = std::string(shape) == "box2" ? 2 : 3;
    b.container = std::string(shape) == "cylinder" ? "cylinder" : "box";
    b.grains = b.dimension == 3 ? 400 : 150;
    b.radius_m = 5e-3;
    b.radius_max_m = 6e-3;
    b.width_m = b.dimension == 3 ? 0.08 : 0.2;
    b.fill_fraction = 0.35;
    const SettledBed fill = shakedem::random_fill(b);  // loose, but a window to count in
    const double phi = shakedem::packing_fraction(fill, b);
    SCOPED_TRACE(shape);
    ASSERT_TRUE(std::isfinite(phi));
    EXPECT_GT(phi, 0.1);
    EXPECT_EQ(phi, packing_by_every_grain(fill, b));
  }
}

// Tops at 2R, 4R and 6.1R: only the last lies within one diameter of the highest.
TEST(BedObservables, TopLayerIsWithinOneDiameterOfTheHighestTop) {
  SettledBed s;
  s.dimension = 2;
  s.pos = {0.01, 0.01, 0.03, kR, 3 * kR, 5.1 * kR};
  s.radius = {kR, kR, kR};
  const std::vector<std::size_t> top = shakedem::top_layer(s);
  ASSERT_EQ(top.size(), 1u);
  EXPECT_EQ(top[0], 2u);
}

TEST(BedFill, NoOverlapsAndReproducible) {
  for (int dim : {2, 3}) {
    BedSpec b;
    b.dimension = dim;
    b.grains = 60;
    b.radius_max_m = 1.3 * b.radius_m;
    b.width_m = 0.06;
    const SettledBed f = shakedem::random_fill(b), g = shakedem::random_fill(b);
    EXPECT_EQ(f.pos, g.pos);
    EXPECT_EQ(f.radius, g.radius);
    const std::size_t n = f.size();
    for (std::size_t i = 0; i < n; ++i) {
      EXPECT_GE(f.radius[i], b.radius_m);
      EXPECT_LE(f.radius[i], b.radius_max_m);
      for (int d = 0; d < dim - 1; ++d) {
        const double x = f.pos[static_cast<std::size_t>(d) * n + i];
        EXPECT_GE(x, f.radius[i]);
        EXPECT_LE(x, b.width_m - f.radius[i]);
      }
      EXPECT_GE(f.z(i), f.radius[i]);
      for (std::size_t j = 0; j < i; ++j) {
        double d2 = 0;
        for (int d = 0; d < dim; ++d) {
          const double dx = f.pos[static_cast<std::size_t>(d) * n + i] - f.pos[static_cast<std::size_t>(d) * n + j];
          d2 += dx * dx;
        }
        EXPECT_GT(std::sqrt(d2), f.radius[i] + f.radius[j]);
      }
    }
    b.seed = 2;
    EXPECT_NE(shakedem::random_fill(b).pos, f.pos);
  }
}

void expect_rejected(BedSpec b, const std::string& key) {
  try {
    shakedem::validate(b);
    ADD_FAILURE() << "accepted; expected an error naming " << key;
  } catch (const ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
  }
}

TEST(BedValidation, BadSpecsNameTheKey) {
  BedSpec b;
  b.grains = -3;
  expect_rejected(b, "bed.grains");
  b = BedSpec{};
  b.radius_max_m = 0.5 * b.radius_m;
  expect_rejected(b, "bed.radius_max_m");
  b = BedSpec{};
  b.width_m = 1.5 * b.radius_m;
  expect_rejected(b, "bed.width_m");
  b = BedSpec{};
  b.dimension = 4;
  expect_rejected(b, "bed.dimension");
  b = BedSpec{};
  b.radius_m = -1e-3;
  expect_rejected(b, "bed.radius_m");
  b = BedSpec{};
  b.compaction_periods = -1;
  expect_rejected(b, "bed.compaction_periods");
  b = BedSpec{};
  b.compaction_gamma = 0.0;
  expect_rejected(b, "bed.compaction_gamma");
  b = BedSpec{};
  b.compaction_gamma = 1.0;  // the floor never lifts the bed
  expect_rejected(b, "bed.compaction_gamma");
  b = BedSpec{};
  b.compaction_amplitude_m = -1e-3;
  expect_rejected(b, "bed.compaction_amplitude_m");
  b = BedSpec{};
  b.compaction_periods = 0;
  b.compaction_gamma = 0.0;  // unused without compaction
  EXPECT_NO_THROW(shakedem::validate(b));
}

// A compaction the time step cannot resolve, or longer than the settling
// limit, is refused before anything is settled.
TEST(BedValidation, CompactionMustFitTheStepAndTheTimeLimit) {
  shakedem::BedModel m = shakedem::default_bed_model();
  m.cache_dir = std::filesystem::path(::testing::TempDir()) / "shakedem_bed_compaction_refused";
  std::filesystem::remove_all(m.cache_dir);
  m.bed.compaction_amplitude_m = 1e-9;  // f_c = 22 kHz: a period of 22 steps of 2e-6 s
  try {
    (void)shakedem::settle_bed(m);
    ADD_FAILURE() << "accepted";
  } catch (const shakedem::ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find("bed.compaction_amplitude_m"), std::string::npos) << e.what();
  }
  m = shakedem::default_bed_model();
  m.cache_dir = std::filesystem::path(::testing::TempDir()) / "shakedem_bed_compaction_refused";
  m.bed.compaction_periods = 1000;  // 45 s at 22.3 Hz, beyond settle_max_time_s = 10 s
  try {
    (void)shakedem::settle_bed(m);
    ADD_FAILURE() << "accepted";
  } catch (const shakedem::ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find("bed.compaction_periods"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(std::filesystem::exists(m.cache_dir)) << "nothing settled";
}

TEST(BedCache, KeyChangesWithWhatDeterminesTheBed) {
  const shakedem::BedModel m = shakedem::default_bed_model();
  const std::string k = shakedem::bed_cache_key(m);
  EXPECT_EQ(k, shakedem::bed_cache_key(m));
  // The key of the default model with one change made by `edit`.
  auto key_with = [&](auto edit) {
    shakedem::BedModel o = m;
    edit(o);
    return shakedem::bed_cache_key(o);
  };
  EXPECT_NE(key_with([](shakedem::BedModel& o) { o.bed.seed = 2; }), k);
  EXPECT_NE(key_with([](shakedem::BedModel& o) { o.sim.dt_s = 1e-6; }), k);
  EXPECT_NE(key_with([](shakedem::BedModel& o) { o.sim.contact.friction = 0.3; }), k);
  EXPECT_NE(key_with([](shakedem::BedModel& o) { o.bed.compaction_periods = 10; }), k);
  EXPECT_NE(key_with([](shakedem::BedModel& o) { o.bed.compaction_gamma = 1.5; }), k);
  EXPECT_NE(key_with([](shakedem::BedModel& o) { o.bed.compaction_amplitude_m = 2e-3; }), k);
  // Results do not depend on the thread count.
  EXPECT_EQ(key_with([](shakedem::BedModel& o) { o.sim.threads = 2; }), k);
}

// Every parameter of every pair of laws (from the laws' own lists,
// model/model.hpp) changes the key when the scenario uses that law, so a
// bed settled with another value is never reused; a law's parameter that
// neither the scenario's laws nor the pour (cundall_strack) read does not.
TEST(BedCache, KeyHoldsEveryParameterOfTheLawsInUse) {
  const shakedem::BedModel m = shakedem::default_bed_model();
  for (const char* normal : {"hertz_brilliantov", "linear_dashpot"})
    for (const char* tangential : {"haff_werner", "cundall_strack", "frictionless"}) {
      shakedem::BedModel base = m;
      base.sim.contact.normal = normal;
      base.sim.contact.tangential = tangential;
      const std::string k = shakedem::bed_cache_key(base);
      shakedem::ContactSpec pour = base.sim.contact;
      pour.tangential = "cundall_strack";
      std::vector<shakedem::LawParam> read;
      for (const auto& list : {shakedem::law_params(base.sim.contact), shakedem::law_params(pour)})
        for (const shakedem::LawParam& p : list) read.push_back(p);
      const auto changed = [&](const shakedem::LawParam& p) {
        shakedem::BedModel o = base;
        if (p.number) o.sim.contact.*p.number *= 1.5;
        if (p.flag) o.sim.contact.*p.flag = !(o.sim.contact.*p.flag);
        return shakedem::bed_cache_key(o) != k;
      };
      const std::string laws = std::string(normal) + " + " + tangential + ": ";
      for (const shakedem::LawParam& p : read)
        if (p.number || p.flag) {
          EXPECT_TRUE(changed(p)) << laws << p.key << " read, not in the key";
        }
      for (const shakedem::LawParam& p : shakedem::all_law_params()) {
        bool in_use = false;
        for (const shakedem::LawParam& q : read) in_use = in_use || std::string_view(q.key) == p.key;
        if (!in_use && (p.number || p.flag)) {
          EXPECT_FALSE(changed(p)) << laws << p.key << " not read, in the key";
        }
      }
    }
}

}  // namespace
