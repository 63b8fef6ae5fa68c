// OpenMP threads (SimulationOptions::threads): validation, and determinism.
//
// From parallel_min_grains grains on, the general contact loop splits the
// grains into one block per thread; the pairs between blocks go through slots
// and every grain's force is summed in the serial loop's order (gravity, pairs
// in ascending list order, walls in order), so a run gives the same bits for
// 1, 2, 3 or all threads (EXPECT_EQ on doubles), and the same bits as the
// serial loop (the reference, used below the threshold); the test also prints
// how the difference compares with the round-off bound of a reordered sum,
// which is what a change of order would be allowed.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "shakedem/engine/simulation.hpp"

namespace {

using shakedem::Simulation;
using V3 = shakedem::Vec<3>;

constexpr double kRadius = 12.5e-3;
constexpr double kEps = std::numeric_limits<double>::epsilon();
constexpr int kSide = 13, kLayers = 12;  // 13 x 13 x 12 = 2028 spheres

// A dense, hot, frictional 3D box: spheres on a cubic lattice of spacing
// 2R (1 - 1e-5) (every neighbour pair overlaps by 2.5e-7 m at the start),
// random velocities up to 2 m/s and spins up to 50 rad/s, gravity, six walls,
// default Hertz-Brilliantov and Haff-Werner (mu = 0.5). Fixed LCG: the same
// system everywhere.
shakedem::SimulationOptions box_options(int threads) {
  shakedem::SimulationOptions opt;
  opt.dt_s = 1e-6;
  opt.typical_speed_m_s = 4.0;
  opt.threads = threads;
  opt.adaptive_threads = false;  // the threaded loop itself is under test (not the governor's choice)
  return opt;
}

void fill_box(Simulation<3>& sim) {
  const double a = 2.0 * kRadius * (1.0 - 1e-5);
  const double extent[3] = {kSide * a, kSide * a, kLayers * a};
  for (int axis = 0; axis < 3; ++axis) {
    sim.add_wall(shakedem::side_wall<3>("low", axis, 0.0, +1.0));
    sim.add_wall(shakedem::side_wall<3>("high", axis, extent[axis], -1.0));
  }
  std::uint32_t seed = 7u;
  const auto uniform = [&seed] {
    seed = seed * 1664525u + 1013904223u;
    return static_cast<double>(seed >> 8) / 16777216.0;
  };
  for (int k = 0; k < kLayers; ++k)
    for (int j = 0; j < kSide; ++j)
      for (int i = 0; i < kSide; ++i) {
        const V3 x{{(i + 0.5) * a, (j + 0.5) * a, (k + 0.5) * a}};
        const V3 v{{uniform() - 0.5, uniform() - 0.5, uniform() - 0.5}};
        const V3 w{{100.0 * uniform() - 50.0, 100.0 * uniform() - 50.0, 100.0 * uniform() - 50.0}};
        sim.add_particle(x, kRadius, 0, (4.0 / std::sqrt(3.0)) * v, w);
      }
}

struct Snapshot {
  std::vector<double> pos, vel, angvel;
  std::size_t contacts;
  int threads;
  bool parallel;
};

Snapshot run_box(int threads, std::int64_t steps, const std::string& integrator = "gear5",
                 const std::string& tangential = "haff_werner") {
  shakedem::SimulationOptions opt = box_options(threads);
  opt.integrator = integrator;
  opt.contact.tangential = tangential;
  Simulation<3> sim(opt);
  fill_box(sim);
  sim.initialize();
  sim.run(steps);
  return {sim.state().pos, sim.state().vel, sim.state().angvel, sim.contact_count(), sim.threads(),
          sim.runs_parallel()};
}

long mismatches(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) return -1;
  long bad = 0;
  for (std::size_t k = 0; k < a.size(); ++k) bad += a[k] != b[k];  // bitwise equality of finite doubles
  return bad;
}

TEST(Threads, NegativeCountIsRefusedWithKeyValueAndWhatIsAllowed) {
  shakedem::SimulationOptions opt;
  opt.threads = -2;
  try {
    Simulation<3> sim(opt);
    FAIL() << "threads = -2 was accepted";
  } catch (const shakedem::ParameterError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("threads = -2"), std::string::npos) << msg;
    EXPECT_NE(msg.find(">= 0"), std::string::npos) << msg;
    EXPECT_NE(msg.find("0: all cores"), std::string::npos) << msg;
  }
}

TEST(Threads, ZeroMeansAllCoresAndDefaultIsSerial) {
  shakedem::SimulationOptions opt;
  EXPECT_EQ(opt.threads, 1);
  EXPECT_EQ(Simulation<3>(opt).threads(), 1);
  opt.threads = 0;
  EXPECT_EQ(Simulation<3>(opt).threads(), omp_get_num_procs());
  opt.threads = 2;
  EXPECT_EQ(Simulation<2>(opt).threads(), 2);
}

// 1000 steps of the hot box: the fastest grains move by up to ~2 mm, more
// than half the skin (1.25 mm), so the pair list and the per-grain pair lists are rebuilt
// during the run. The same bits with 1 and 2 threads, for both integrators.
// More threads than the work can be split into: some blocks are empty (they
// share their start with the next one), which must neither lose nor repeat
// the boundary pairs. 12 spheres in a pile of two layers, 16 threads from 1
// grain on, against the serial loop, for every step of a short run.
TEST(Threads, EmptyBlocksGiveTheSerialBits) {
  const auto run_pile = [](int threads) {
    shakedem::SimulationOptions opt = box_options(threads);
    opt.parallel_min_grains = 1;
    Simulation<3> sim(opt);
    sim.add_wall(shakedem::horizontal_plate<3>("floor", 0.0));
    for (int k = 0; k < 12; ++k) {
      const double a = 2.0 * kRadius * (1.0 - 1e-4);
      const V3 x{{(k % 3) * a + 1e-4 * k, (k / 3 % 2) * a, (0.5 + k / 6) * a}};
      sim.add_particle(x, kRadius, 0, V3{{0.1 * (k % 2), -0.05 * (k % 3), 0.0}});
    }
    sim.initialize();
    std::vector<double> trace;
    for (int step = 0; step < 200; ++step) {
      sim.run(1);
      trace.insert(trace.end(), sim.state().pos.begin(), sim.state().pos.end());
    }
    return std::pair{trace, sim.boundary_pairs()};
  };
  const auto [serial, none] = run_pile(1);
  const auto [threaded, boundary] = run_pile(16);
  EXPECT_EQ(none, 0u);
  EXPECT_GT(boundary, 0u) << "the blocks must be joined by pairs";
  EXPECT_EQ(mismatches(serial, threaded), 0);
}

// The rebuild test of a threaded run (each thread notes the displacement of
// the positions it wrote, Simulation::positions_written): two grains 4 skins
// apart close in on each other, so they meet only if the pair list is rebuilt
// on the way; they must bounce as in the serial run, with the same bits, for
// both integrators. (In the hot box above no grain moves far enough for a
// missed rebuild to show.)
TEST(Threads, GrainsFarApartMeetAfterARebuild) {
  for (const std::string integrator : {"gear5", "velocity_verlet"}) {
    const auto run_pair = [&](int threads) {
      shakedem::SimulationOptions opt = box_options(threads);
      opt.integrator = integrator;
      opt.gravity_m_s2 = 0.0;
      opt.parallel_min_grains = 1;
      Simulation<3> sim(opt);
      const double gap = 4.0 * opt.skin_fraction * kRadius;
      sim.add_particle(V3{{0.0, 0.0, 0.0}}, kRadius, 0, V3{{1.0, 0.0, 0.0}});
      sim.add_particle(V3{{2.0 * kRadius + gap, 0.0, 0.0}}, kRadius, 0, V3{{-1.0, 0.0, 0.0}});
      sim.initialize();
      EXPECT_EQ(sim.runs_parallel(), threads > 1);
      sim.run(sim.steps_for(gap / 1.0));  // past the contact (gap / 2 at 1 m/s each, then the bounce)
      return sim.state().vel;
    };
    const std::vector<double> serial = run_pair(1), threaded = run_pair(2);
    EXPECT_LT(serial[0], 0.0) << integrator << ": the first grain bounced back";
    EXPECT_GT(serial[1], 0.0) << integrator;
    EXPECT_EQ(mismatches(serial, threaded), 0) << integrator;
  }
}

// Steps that no observer sees (Simulation::run without one, run_every between
// its calls) let Gear-5 skip the corrected copies and keep its prediction in
// the State (Gear5::step, observed = false). The observed states must be the
// bits of a run observed after every step: at the end of run(n), and at every
// call of run_every, in a pile that collides, on 1 and 2 threads.
TEST(Run, UnobservedStepsGiveTheSameBits) {
  for (const std::string integrator : {"gear5", "velocity_verlet"})
    for (const int threads : {1, 2}) {
      const auto make = [&] {
        shakedem::SimulationOptions opt = box_options(threads);
        opt.integrator = integrator;
        opt.parallel_min_grains = 1;
        auto sim = std::make_unique<Simulation<3>>(opt);
        sim->add_wall(shakedem::horizontal_plate<3>("floor", 0.0));
        for (int k = 0; k < 12; ++k) {
          const double a = 2.0 * kRadius * (1.0 - 1e-4);
          const V3 x{{(k % 3) * a + 1e-4 * k, (k / 3 % 2) * a, (0.5 + k / 6) * a}};
          sim->add_particle(x, kRadius, 0, V3{{0.1 * (k % 2), -0.05 * (k % 3), 0.0}}, V3{{0.0, 3.0 * k, 0.0}});
        }
        sim->initialize();
        return sim;
      };
      const auto state = [](const Simulation<3>& s) {
        std::vector<double> v = s.state().pos;
        v.insert(v.end(), s.state().vel.begin(), s.state().vel.end());
        v.insert(v.end(), s.state().angvel.begin(), s.state().angvel.end());
        return v;
      };
      const std::int64_t steps = 300, every = 7;
      auto watched = make();
      std::vector<std::vector<double>> every_step;
      watched->run(steps, [&](const Simulation<3>& s) {
        every_step.push_back(state(s));
        return true;
      });
      auto blind = make();
      blind->run(steps - 10);
      blind->run(10);  // a second run continues from the in-place prediction
      EXPECT_EQ(mismatches(state(*blind), every_step.back()), 0) << integrator << ", " << threads << " threads";
      auto sampled = make();
      std::vector<std::int64_t> seen;
      sampled->run_every(steps, every, [&](const Simulation<3>& s) {
        seen.push_back(s.step_count());
        EXPECT_EQ(mismatches(state(s), every_step[static_cast<std::size_t>(s.step_count() - 1)]), 0)
            << integrator << ", " << threads << " threads, step " << s.step_count();
        return true;
      });
      ASSERT_EQ(seen.size(), static_cast<std::size_t>(steps / every + 1));  // 42 multiples of 7, and step 300
      EXPECT_EQ(seen.front(), every);
      EXPECT_EQ(seen.back(), steps);
    }
}

// The blocks cut again during a run (the measured load balance, every step
// here, and cuts forced far from the balanced one: 80/20, 30/70, and three
// threads at 10/10/80) give the serial loop's bits.
TEST(Threads, BlocksCutAgainDuringARunGiveTheSerialBits) {
  const Snapshot ref = run_box(1, 300);
  for (const std::vector<double>& late : {std::vector<double>{0.3, 0.7}, std::vector<double>{0.1, 0.1, 0.8}}) {
    const int threads = static_cast<int>(late.size());
    shakedem::SimulationOptions opt = box_options(threads);
    opt.rebalance_every = 1;
    Simulation<3> sim(opt);
    fill_box(sim);
    sim.initialize();
    ASSERT_TRUE(sim.runs_parallel());
    sim.run(100);
    const auto before = sim.thread_block(0);
    sim.set_block_shares(threads == 2 ? std::vector<double>{0.8, 0.2} : std::vector<double>{1.0, 1.0, 1.0});
    sim.run(100);
    sim.set_block_shares(late);
    const auto forced = sim.thread_block(0);
    EXPECT_NE(forced.second, before.second) << "the cut must move";
    sim.run(100);
    EXPECT_EQ(mismatches(ref.pos, sim.state().pos), 0) << threads << " threads";
    EXPECT_EQ(mismatches(ref.vel, sim.state().vel), 0) << threads << " threads";
    EXPECT_EQ(mismatches(ref.angvel, sim.state().angvel), 0) << threads << " threads";
  }
  shakedem::SimulationOptions bad = box_options(2);
  bad.rebalance_every = -1;
  EXPECT_THROW(Simulation<3>{bad}, shakedem::ParameterError);
}

// block_shares() reports the cut in force: equal shares at the start, the
// normalized forced shares after set_block_shares, none in a serial run.
TEST(Threads, BlockSharesReportTheCut) {
  shakedem::SimulationOptions opt = box_options(2);
  opt.rebalance_every = 0;
  Simulation<3> sim(opt);
  fill_box(sim);
  sim.initialize();
  ASSERT_TRUE(sim.runs_parallel());
  EXPECT_EQ(sim.block_shares(), (std::vector<double>{0.5, 0.5}));
  sim.set_block_shares({1.0, 3.0});
  EXPECT_EQ(sim.block_shares(), (std::vector<double>{0.25, 0.75}));
  Simulation<3> serial(box_options(1));
  fill_box(serial);
  serial.initialize();
  EXPECT_TRUE(serial.block_shares().empty());
}

// Cundall-Strack adds the tangential displacements, carried over at the rebuilds.
TEST(SlowThreads, OneAndTwoThreadsGiveTheSameBits) {
  for (const auto& [integrator, tangential] : {std::pair<std::string, std::string>{"gear5", "haff_werner"},
                                               {"velocity_verlet", "haff_werner"},
                                               {"gear5", "cundall_strack"}}) {
    const std::int64_t steps = 1000;
    const Snapshot one = run_box(1, steps, integrator, tangential), two = run_box(2, steps, integrator, tangential);
    ASSERT_FALSE(one.parallel) << "one thread runs the serial loop";
    ASSERT_TRUE(two.parallel);
    ASSERT_EQ(two.threads, 2);
    std::printf("%s, %s, %zu spheres, %lld steps: %zu contacts at the end; mismatching values 1 vs 2 threads: "
                "positions %ld, velocities %ld, angular velocities %ld\n",
                integrator.c_str(), tangential.c_str(), one.pos.size() / 3, static_cast<long long>(steps), one.contacts,
                mismatches(one.pos, two.pos), mismatches(one.vel, two.vel), mismatches(one.angvel, two.angvel));
    EXPECT_GT(one.contacts, 100u) << "the box must be in contact";
    EXPECT_EQ(one.contacts, two.contacts);
    EXPECT_EQ(mismatches(one.pos, two.pos), 0) << integrator;
    EXPECT_EQ(mismatches(one.vel, two.vel), 0) << integrator;
    EXPECT_EQ(mismatches(one.angvel, two.angvel), 0) << integrator;
  }
}

// The threaded forces (2 and 3 blocks) against the serial loop (the reference) at
// t = 0, where every neighbour pair is in contact. A grain's force is a sum of
// m terms (gravity, up to 6 lattice neighbours, walls) summed in another
// order; the two results differ by at most (m - 1) eps sum |terms| (Higham,
// Accuracy and Stability of Numerical Algorithms, 2002, eq. 4.4, to first
// order). |term| <= (1 + mu) F_n for a contact (Coulomb caps F_t at mu F_n)
// and m g for gravity; torques R mu F_n.
TEST(Threads, ThreadedForcesMatchTheSerialLoop) {
  for (const int threads : {2, 3}) {
    shakedem::SimulationOptions ref_opt = box_options(1);
    ref_opt.parallel_min_grains = std::numeric_limits<std::size_t>::max();  // the serial loop
    Simulation<3> ref(ref_opt), threaded(box_options(threads));
    fill_box(ref);
    fill_box(threaded);
    ref.initialize();
    threaded.initialize();
    ASSERT_FALSE(ref.runs_parallel());
    ASSERT_TRUE(threaded.runs_parallel());
    ASSERT_GT(threaded.boundary_pairs(), 100u) << "the pairs between blocks must be exercised";
    ASSERT_EQ(ref.contact_count(), threaded.contact_count());
    const std::size_t n = ref.size();
    const double mu = 0.5, g = 9.81;
    std::vector<double> sum_f(n, 0.0), sum_t(n, 0.0);
    std::vector<int> terms(n, 1);
    for (std::size_t i = 0; i < n; ++i) sum_f[i] = ref.state().mass[i] * g;
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = i + 1; j < n; ++j) {
        if (ref.overlap(i, j) <= 0.0) continue;
        const double fn = std::abs(ref.normal_force(i, j));
        for (std::size_t k : {i, j}) sum_f[k] += (1.0 + mu) * fn, sum_t[k] += kRadius * mu * fn, ++terms[k];
      }
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t w = 0; w < ref.walls().size(); ++w)
        if (ref.wall_overlap(i, w) > 0.0) {
          const double fn = std::abs(ref.wall_normal_force(i, w));
          sum_f[i] += (1.0 + mu) * fn, sum_t[i] += kRadius * mu * fn, ++terms[i];
        }
    double worst_f = 0.0, worst_t = 0.0;  // in units of the bound
    long differing = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const double bound_f = (terms[i] - 1) * kEps * sum_f[i], bound_t = (terms[i] - 1) * kEps * sum_t[i];
      for (int d = 0; d < 3; ++d) {
        const double df = std::abs(ref.state().force[d * n + i] - threaded.state().force[d * n + i]);
        const double dt = std::abs(ref.state().torque[d * n + i] - threaded.state().torque[d * n + i]);
        differing += df != 0.0;
        worst_f = std::max(worst_f, bound_f > 0 ? df / bound_f : (df > 0 ? INFINITY : 0.0));
        worst_t = std::max(worst_t, bound_t > 0 ? dt / bound_t : (dt > 0 ? INFINITY : 0.0));
      }
    }
    std::printf("%d threads (%zu boundary pairs) vs the serial loop, %zu spheres, %zu contacts: %ld force components "
                "differ; worst difference %.3g (force) and %.3g (torque) of the reordered-sum bound\n",
                threads, threaded.boundary_pairs(), n, ref.contact_count(), differing, worst_f, worst_t);
    EXPECT_EQ(differing, 0);  // same order, same bits
    EXPECT_LE(worst_f, 1.0);
    EXPECT_LE(worst_t, 1.0);
  }
}

}  // namespace

// The threaded loop checks its own blocks for NaN and inf (each thread sums
// its grains' forces and positions): an overflowing force stops a threaded
// run with the serial run's diagnostic, at the same step.
TEST(Threads, NonFiniteForceStopsAThreadedRunAsASerialOne) {
  const auto crash_step = [](int threads) -> std::string {
    shakedem::SimulationOptions opt = box_options(threads);
    opt.parallel_min_grains = 1;
    Simulation<3> sim(opt);
    // Overlapping by R and closing at 2e307 m/s: the dissipative Hertz term
    // rho sqrt(xi) A_d dxi/dt overflows to inf at the first evaluation.
    sim.add_particle(V3{{0.0, 0.0, 0.0}}, kRadius, 0, V3{{1e307, 0.0, 0.0}});
    sim.add_particle(V3{{kRadius, 0.0, 0.0}}, kRadius, 0, V3{{-1e307, 0.0, 0.0}});
    try {
      sim.initialize();
      EXPECT_EQ(sim.runs_parallel(), threads > 1);
      sim.run(10);
    } catch (const shakedem::SimulationError& e) {
      EXPECT_EQ(sim.runs_parallel(), threads > 1);
      return e.what();
    }
    return "no error";
  };
  const std::string serial = crash_step(1), threaded = crash_step(2);
  EXPECT_NE(serial.find("non-finite position or force"), std::string::npos) << serial;
  EXPECT_EQ(threaded, serial);
}
