// The thread governor (engine/loops/thread_governor.hpp) on a fake clock:
// a calm machine keeps its threads and pays little for the probes, a machine
// whose other core is taken falls back to one thread within a few windows,
// and a core taken or freed mid-run is followed. Then a Simulation whose
// governor switches the threads off and on during the run gives the serial
// loop's bits (the choice is about speed only).
#include <cmath>
#include <cstdio>
#include <cstdint>
#include <vector>

#include <gtest/gtest.h>

#include "shakedem/engine/loops/thread_governor.hpp"
#include "shakedem/engine/simulation.hpp"

namespace {

using shakedem::ThreadGovernor;

// Runs `steps` steps where a step costs threaded(k) or serial(k) seconds at
// step k; returns the fraction of the run's time spent above the faster
// mode's cost (the governor's price), and counts the steps in each mode.
struct Outcome {
  std::int64_t threaded_steps = 0, serial_steps = 0;
  double time_s = 0.0, best_time_s = 0.0;
  double overhead() const { return time_s / best_time_s - 1.0; }
};
template <class Cost>
Outcome drive(ThreadGovernor& g, std::int64_t steps, Cost&& cost) {
  Outcome o;
  double clock = 0.0;
  for (std::int64_t k = 0; k < steps; ++k) {
    const double c = cost(k, g.threaded());
    clock += c;
    o.time_s += c;
    o.best_time_s += std::min(cost(k, true), cost(k, false));
    (g.threaded() ? o.threaded_steps : o.serial_steps) += 1;
    g.tick([&] { return clock; });
  }
  return o;
}

TEST(ThreadGovernor, CalmMachineKeepsItsThreads) {
  ThreadGovernor g;
  // 2 threads 1.8 times as fast as 1: 30 us against 54 us a step (bench/RESULTS.md's bed).
  const Outcome o = drive(g, 2'000'000, [](std::int64_t, bool threaded) { return threaded ? 30e-6 : 54e-6; });
  EXPECT_TRUE(g.threaded());
  EXPECT_GT(g.probes(), 3);
  EXPECT_LT(o.overhead(), 0.01) << "probes of the serial loop: " << g.probes() << " in " << g.windows() << " windows";
}

TEST(ThreadGovernor, TakenCoreFallsBackToOneThread) {
  ThreadGovernor g;
  // The other core busy: 2 threads 7 times slower than 1 (99 s against 14 s, issue 21).
  const Outcome o = drive(g, 2'000'000, [](std::int64_t, bool threaded) { return threaded ? 7 * 54e-6 : 54e-6; });
  EXPECT_FALSE(g.threaded());
  // One thread's speed, less what the probes of the threads cost.
  EXPECT_LT(o.overhead(), 0.03) << o.threaded_steps << " threaded steps of " << o.threaded_steps + o.serial_steps;
}

TEST(ThreadGovernor, FollowsACoreTakenAndFreedDuringTheRun) {
  ThreadGovernor g;
  // Calm, then the other core taken from step 500000 to 1500000, then calm again.
  auto cost = [](std::int64_t k, bool threaded) {
    const bool busy = k >= 500'000 && k < 1'500'000;
    return threaded ? (busy ? 7 * 54e-6 : 30e-6) : 54e-6;
  };
  double clock = 0.0;
  std::int64_t serial_busy = 0, threaded_calm = 0;
  for (std::int64_t k = 0; k < 3'000'000; ++k) {
    clock += cost(k, g.threaded());
    if (k >= 600'000 && k < 1'500'000) serial_busy += !g.threaded();
    if (k >= 2'000'000) threaded_calm += g.threaded();
    g.tick([&] { return clock; });
  }
  EXPECT_GT(serial_busy, 890'000) << "one thread while the other core is taken (within 1 %)";
  EXPECT_GT(threaded_calm, 990'000) << "the threads back once the core is free (within 1 %)";
}

// --- a Simulation whose governor switches -----------------------------------

constexpr double kRadius = 12.5e-3;  // the paper's balls

// A fake clock for the governor: every window (the clock is read once at its
// end) seems to cost 1 s or 10 s in a fixed irregular pattern, so that the
// governor switches the threads off and on many times in a short run.
double irregular_clock() {
  static const double cost[] = {1, 10, 1, 1, 10, 10, 1, 10, 1, 1, 1, 10};
  static double t = 0.0;
  static unsigned k = 0;
  t += cost[k++ % 12];
  return t;
}

// A hot 3D box of 216 spheres (6 x 6 x 6 at spacing 2.2 R, speeds up to
// 5 m/s: they collide and move past the skin), frictional, with gravity and walls.
void fill(shakedem::Simulation<3>& sim) {
  using V3 = shakedem::Vec<3>;
  const int side = 6;
  const double a = 2.2 * kRadius, l = side * a;
  for (int axis = 0; axis < 3; ++axis) {
    sim.add_wall(shakedem::side_wall<3>("low", axis, 0.0, +1.0));
    sim.add_wall(shakedem::side_wall<3>("high", axis, l, -1.0));
  }
  std::uint64_t state = 12345;
  auto uniform = [&] {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<double>(state >> 11) * 0x1.0p-53;
  };
  for (int k = 0; k < side; ++k)
    for (int j = 0; j < side; ++j)
      for (int i = 0; i < side; ++i) {
        const V3 x{{(i + 0.5) * a, (j + 0.5) * a, (k + 0.5) * a}};
        const V3 v{{uniform() - 0.5, uniform() - 0.5, uniform() - 0.5}};
        const V3 w{{100.0 * uniform() - 50.0, 100.0 * uniform() - 50.0, 100.0 * uniform() - 50.0}};
        sim.add_particle(x, kRadius, 0, 10.0 * v, w);
      }
}

TEST(ThreadGovernor, SwitchingDuringARunGivesTheSerialBits) {
  shakedem::SimulationOptions opt;
  opt.dt_s = 1e-6;
  opt.typical_speed_m_s = 10.0;
  opt.parallel_min_grains = 1;
  opt.contact.tangential = "cundall_strack";  // springs carried across the switches too
  shakedem::SimulationOptions serial_opt = opt;
  serial_opt.threads = 1;
  opt.threads = 2;
  opt.thread_clock = irregular_clock;
  shakedem::Simulation<3> serial(serial_opt), governed(opt);
  fill(serial);
  fill(governed);
  serial.initialize();
  governed.initialize();
  ASSERT_TRUE(governed.runs_parallel());
  int switches = 0;
  bool was = governed.threads_in_use();
  serial.run(2000);
  governed.run(2000, [&](const shakedem::Simulation<3>& sim) {
    switches += sim.threads_in_use() != was;
    was = sim.threads_in_use();
    return true;
  });
  EXPECT_GE(switches, 4) << "the governor must switch during the run (probes " << governed.thread_governor().probes()
                         << ")";
  EXPECT_GT(serial.rebuild_count(), 1) << "the list must be rebuilt on the way";
  std::printf("216 spheres, 2000 steps: %d switches, %lld probes, %lld rebuilds, %zu contacts at the end\n", switches,
              static_cast<long long>(governed.thread_governor().probes()), static_cast<long long>(serial.rebuild_count()),
              serial.contact_count());
  EXPECT_EQ(serial.contact_count(), governed.contact_count());
  EXPECT_EQ(serial.state().pos, governed.state().pos);
  EXPECT_EQ(serial.state().vel, governed.state().vel);
  EXPECT_EQ(serial.state().angvel, governed.state().angvel);
  EXPECT_EQ(serial.rebuild_count(), governed.rebuild_count());
}

}  // namespace
