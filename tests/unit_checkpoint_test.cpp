// Checkpoints (base/checkpoint.hpp, engine/checkpoint.hpp): the file format
// refuses what it cannot trust, and a run of 2K steps equals K steps, saved,
// loaded into a new Simulation and run K more, bit for bit (EXPECT_EQ on
// doubles): the paper's column (chain fast path), hot frictional boxes in 2D
// and 3D (the general loop, pair lists rebuilt, tangential springs), serial and
// threaded, and across thread counts.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "shakedem/base/checkpoint.hpp"
#include "shakedem/engine/simulation.hpp"
#include "shakedem/experiment/column/column.hpp"

namespace {

using shakedem::CheckpointReader;
using shakedem::CheckpointWriter;
using shakedem::ParameterError;
using shakedem::Simulation;

// --- the file format ------------------------------------------------------------

std::string sample_bytes() {
  CheckpointWriter w;
  w.put("values", std::vector<double>{1.5, -0.0, std::numeric_limits<double>::quiet_NaN(), 1e-308});
  w.put_int("count", -7);
  w.put_text("note", std::string("a\0b", 3));
  return w.bytes();
}

std::string failure_of(std::string bytes) {
  try {
    CheckpointReader r(std::move(bytes), "test");
    (void)r;
  } catch (const ParameterError& e) {
    return e.what();
  }
  return "";
}

TEST(CheckpointFile, RoundTripKeepsEveryBit) {
  const CheckpointReader r(sample_bytes(), "test");
  const std::vector<double> v = r.f64s("values", 4);
  EXPECT_EQ(v[0], 1.5);
  EXPECT_TRUE(std::signbit(v[1]));
  EXPECT_TRUE(std::isnan(v[2]));
  EXPECT_EQ(v[3], 1e-308);
  EXPECT_EQ(r.i64("count"), -7);
  EXPECT_EQ(r.text("note"), std::string("a\0b", 3));
}

TEST(CheckpointFile, RefusesDamageNamingWhat) {
  std::string b = sample_bytes();
  b[40] ^= 1;
  EXPECT_NE(failure_of(b).find("checksum"), std::string::npos) << failure_of(b);
  EXPECT_NE(failure_of(sample_bytes().substr(0, 30)).find("checkpoint test"), std::string::npos);
  EXPECT_NE(failure_of("hello").find("not a shakedem checkpoint"), std::string::npos);
  std::string v = sample_bytes();
  v[shakedem::kCheckpointMagic.size()] = 9;  // format 9
  EXPECT_NE(failure_of(v).find("format 9"), std::string::npos) << failure_of(v);
  // Forged with a valid checksum: more records than there are, or a count past the end.
  const auto resealed = [](std::string b) {
    b.resize(b.size() - 4);
    const std::uint32_t crc = shakedem::crc32_of(b);
    b.append(reinterpret_cast<const char*>(&crc), 4);
    return b;
  };
  std::string more = sample_bytes();
  more[shakedem::kCheckpointMagic.size() + 4] = 9;  // 9 records
  EXPECT_NE(failure_of(resealed(more)).find("cut short"), std::string::npos) << failure_of(resealed(more));
  std::string huge = sample_bytes();
  const std::size_t count_at = shakedem::kCheckpointMagic.size() + 12 + 4 + 6 + 1;  // "values": its element count
  huge[count_at + 7] = 0x20;                                                        // 2^61 + 4 elements
  EXPECT_NE(failure_of(resealed(huge)).find("runs past the end"), std::string::npos) << failure_of(resealed(huge));
  const CheckpointReader r(sample_bytes(), "test");
  EXPECT_THROW((void)r.f64s("values", 5), ParameterError);
  EXPECT_THROW((void)r.i64("values"), ParameterError);
  try {
    (void)r.f64("missing");
    ADD_FAILURE();
  } catch (const ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find("no record missing"), std::string::npos);
  }
}

// --- exact continuation -----------------------------------------------------------

struct Final {
  std::vector<double> pos, vel, angvel, force;
  std::int64_t step;
  double time;
  std::int64_t rebuilds;
};

template <int D>
Final final_of(const Simulation<D>& sim) {
  const auto& s = sim.state();
  return {s.pos, s.vel, s.angvel, s.force, sim.step_count(), sim.time(), sim.rebuild_count()};
}

void expect_same(const Final& a, const Final& b) {
  EXPECT_EQ(a.step, b.step);
  EXPECT_EQ(a.time, b.time);
  EXPECT_EQ(a.rebuilds, b.rebuilds);
  EXPECT_EQ(a.pos, b.pos);
  EXPECT_EQ(a.vel, b.vel);
  EXPECT_EQ(a.angvel, b.angvel);
  EXPECT_EQ(a.force, b.force);
}

// Runs `build` for 2K steps in one go, and for K, saved, resumed in a new
// Simulation (options `resumed`), K more; the observer every `every` steps.
template <int D, class Build>
void expect_exact_restart(const shakedem::SimulationOptions& opt, const shakedem::SimulationOptions& resumed,
                          Build&& build, std::int64_t k, std::int64_t every) {
  const auto observe = [](const Simulation<D>&) { return true; };
  Simulation<D> whole(opt);
  build(whole);
  whole.initialize();
  whole.run_every(2 * k, every, observe);

  Simulation<D> first(opt);
  build(first);
  first.initialize();
  first.run_every(k, every, observe);
  CheckpointWriter w;
  first.save(w);
  const CheckpointReader r(w.bytes(), "memory");
  Simulation<D> second(resumed);
  build(second);
  second.resume(r);
  EXPECT_EQ(second.step_count(), k);
  second.run_every(k, every, observe);
  expect_same(final_of(whole), final_of(second));
}

shakedem::ColumnSpec driven_column() {
  shakedem::ColumnSpec c;
  c.balls = 20;
  shakedem::DriveSpec d;
  d.amplitude_m = 2e-3;
  d.frequency_hz = 15.0;  // Gamma = 1.81: the top grains fly
  c.plate_drive = shakedem::Drive(d);
  return c;
}

TEST(CheckpointRestart, PaperColumnOnTheChainPath) {
  const shakedem::ColumnSpec c = driven_column();
  const auto build = [&](Simulation<2>& sim) {
    shakedem::build_column(sim, c, shakedem::column_equilibrium_overlaps(c, 9.81));
  };
  shakedem::SimulationOptions opt;
  {
    Simulation<2> probe(opt);
    build(probe);
    probe.initialize();
    ASSERT_TRUE(probe.chain());
  }
  for (std::int64_t every : {1, 7}) expect_exact_restart<2>(opt, opt, build, 40000, every);
}

TEST(CheckpointRestart, ColumnOnTheGeneralLoopWithVelocityVerlet) {
  const shakedem::ColumnSpec c = driven_column();
  const auto build = [&](Simulation<2>& sim) {
    shakedem::build_column(sim, c, shakedem::column_equilibrium_overlaps(c, 9.81));
  };
  shakedem::SimulationOptions opt;
  opt.axial_fast_path = false;
  opt.integrator = "velocity_verlet";
  expect_exact_restart<2>(opt, opt, build, 20000, 1);
}

// A hot, dense, frictional box of side^D grains on a lattice, gravity, walls
// on every side; the floor vibrates. Fixed LCG: the same system everywhere.
template <int D>
void hot_box(Simulation<D>& sim, int side) {
  constexpr double r = 5e-3;
  const double a = 2.0 * r * (1.0 - 1e-5);
  shakedem::DriveSpec d;
  d.amplitude_m = 1e-3;
  d.frequency_hz = 40.0;
  sim.add_wall(shakedem::horizontal_plate<D>("floor", 0.0, shakedem::Drive(d)));
  for (int axis = 0; axis < D - 1; ++axis) {
    sim.add_wall(shakedem::side_wall<D>("low", axis, 0.0, +1.0));
    sim.add_wall(shakedem::side_wall<D>("high", axis, side * a, -1.0));
  }
  std::uint32_t seed = 11u;
  const auto uniform = [&seed] {
    seed = seed * 1664525u + 1013904223u;
    return static_cast<double>(seed >> 8) / 16777216.0 - 0.5;
  };
  const int layers = side;
  const int cells = D == 3 ? side * side * layers : side * layers;
  for (int c = 0; c < cells; ++c) {
    shakedem::Vec<D> x, v;
    shakedem::Vec<shakedem::kRot<D>> w;
    int rest = c;
    for (int k = 0; k < D; ++k) {
      x[k] = (rest % side + 0.5) * a + (k == D - 1 ? 1e-3 : 0.0);
      rest /= side;
      v[k] = 2.0 * uniform();
    }
    for (int k = 0; k < shakedem::kRot<D>; ++k) w[k] = 100.0 * uniform();
    sim.add_particle(x, r * (1.0 - 0.1 * (uniform() + 0.5)), 0, v, w);
  }
}

shakedem::SimulationOptions box_options(int threads, const std::string& tangential) {
  shakedem::SimulationOptions opt;
  opt.dt_s = 1e-6;
  opt.typical_speed_m_s = 4.0;
  opt.threads = threads;
  opt.parallel_min_grains = 50;  // small boxes run the threaded loop too (while it is the faster:
                                 // the governor's switches keep the bits as well)
  opt.contact.tangential = tangential;
  return opt;
}

TEST(CheckpointRestart, HotBoxes2DAnd3DSerialThreadedAndAcross) {
  for (const std::string tangential : {"haff_werner", "cundall_strack"}) {
    SCOPED_TRACE(tangential);
    for (const auto& [a, b] : {std::pair{1, 1}, std::pair{2, 2}, std::pair{1, 2}, std::pair{2, 1}}) {
      SCOPED_TRACE(testing::Message() << a << " then " << b << " threads");
      expect_exact_restart<3>(
          box_options(a, tangential), box_options(b, tangential), [](Simulation<3>& s) { hot_box<3>(s, 6); }, 3000, 5);
      expect_exact_restart<2>(
          box_options(a, tangential), box_options(b, tangential), [](Simulation<2>& s) { hot_box<2>(s, 12); }, 3000, 1);
    }
  }
}

TEST(CheckpointRestart, RefusesAnotherSystem) {
  shakedem::SimulationOptions opt = box_options(1, "haff_werner");
  Simulation<3> first(opt);
  hot_box<3>(first, 4);
  first.initialize();
  first.run(10);
  CheckpointWriter w;
  first.save(w);
  const CheckpointReader r(w.bytes(), "memory");
  Simulation<3> other(opt);
  hot_box<3>(other, 5);
  try {
    other.resume(r);
    ADD_FAILURE();
  } catch (const ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find("sim.grains = 64, this run has 125"), std::string::npos) << e.what();
  }
  shakedem::SimulationOptions finer = opt;
  finer.dt_s = 5e-7;
  Simulation<3> step(finer);
  hot_box<3>(step, 4);
  EXPECT_THROW(step.resume(r), ParameterError);
}

}  // namespace
