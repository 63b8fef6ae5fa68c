// Axial mode (engine/simulation.hpp): a column on one vertical line is
// integrated with the 1D kernel. It must be taken exactly when it applies,
// and give the numbers of the general 2D loop. The two differ only by the
// general loop's round-off in the tangential projection (~1e-16 of the normal
// velocity, so ~1e-17 N of spurious tangential force per contact), which over
// 1e5 steps moves the grains by far less than 1e-12 m, 1e-5 of a resting overlap.
#include <gtest/gtest.h>

#include "shakedem/experiment/column/onset.hpp"

namespace {

using namespace shakedem;

Simulation<2> column(int balls, bool fast, double lateral_offset = 0.0, bool chain = true,
                     ContactSpec contact = {}, double amplitude_m = 1e-3) {
  SimulationOptions opt;
  opt.axial_fast_path = fast;
  opt.chain_fast_path = chain;
  opt.contact = contact;
  ColumnSpec spec;
  spec.balls = balls;
  DriveSpec d;
  d.kind = "sinusoid";
  d.amplitude_m = amplitude_m;
  d.frequency_hz = 15.0;
  d.ramp_time_s = 0.1;
  spec.plate_drive = Drive(d);
  Simulation<2> sim(opt, {spec.material});
  build_column(sim, spec, column_equilibrium_overlaps(spec, opt.gravity_m_s2));
  if (lateral_offset != 0.0) {  // a second, displaced grain on top breaks the line
    Vec<2> p{{lateral_offset, 0.5}};
    sim.add_particle(p, spec.radius_m);
  }
  sim.initialize();
  return sim;
}

TEST(Axial, TakenForAnAlignedColumnOnly) {
  EXPECT_TRUE(column(20, true).axial());
  EXPECT_FALSE(column(20, false).axial());
  EXPECT_FALSE(column(3, true, 1e-4).axial());
}

TEST(Axial, ChainTakenForAColumnNumberedBottomToTop) {
  EXPECT_TRUE(column(20, true).chain());
  EXPECT_FALSE(column(20, true, 0.0, false).chain());
  EXPECT_TRUE(column(20, true, 0.0, false).axial());
  EXPECT_FALSE(column(20, false).chain());
}

TEST(Axial, ChainTakenOnlyWhenNumberedBottomToTop) {
  // The same column with the grains added top first: still axial, not a chain.
  SimulationOptions opt;
  ColumnSpec spec;
  spec.balls = 5;
  Simulation<2> sim(opt, {spec.material});
  for (int k = 4; k >= 0; --k) sim.add_particle(Vec<2>{{0.0, spec.radius_m * (1 + 2 * k)}}, spec.radius_m);
  sim.add_wall(plane_wall<2>("floor", Vec<2>{{0.0, 1.0}}, 0.0));
  sim.initialize();
  EXPECT_TRUE(sim.axial());
  EXPECT_FALSE(sim.chain());
}

// The chain kernel does the pair loop's arithmetic in the pair loop's order:
// the same bits, for every law, also while grains fly apart and land again.
void expect_chain_identical(const ContactSpec& contact, double amplitude_m) {
  Simulation<2> chain = column(20, true, 0.0, true, contact, amplitude_m);
  Simulation<2> pairs = column(20, true, 0.0, false, contact, amplitude_m);
  ASSERT_TRUE(chain.chain());
  ASSERT_FALSE(pairs.chain());
  std::size_t max_contacts_lost = 0;
  for (int block = 0; block < 20; ++block) {
    chain.run(10'000);
    pairs.run(10'000);
    ASSERT_EQ(chain.contact_count(), pairs.contact_count()) << "after " << (block + 1) * 10'000 << " steps";
    max_contacts_lost = std::max(max_contacts_lost, 21 - chain.contact_count());
  }
  const std::size_t n = chain.size();
  for (std::size_t i = 0; i < n; ++i) {
    EXPECT_EQ(chain.state().pos[n + i], pairs.state().pos[n + i]) << "grain " << i;
    EXPECT_EQ(chain.state().vel[n + i], pairs.state().vel[n + i]) << "grain " << i;
  }
  EXPECT_EQ(chain.max_overlap_fraction_seen(), pairs.max_overlap_fraction_seen());
  std::printf("contacts open at some block end: up to %zu of 21\n", max_contacts_lost);
}

TEST(Axial, ChainSameBitsAsThePairLoopHertz) {
  expect_chain_identical(ContactSpec{}, 3e-3);  // 15 Hz at 3 mm: Gamma 2.7, the column flies
}

TEST(Axial, ChainSameBitsAsThePairLoopUnclamped) {
  ContactSpec c;
  c.clamp_attractive = false;
  expect_chain_identical(c, 3e-3);
}

TEST(Axial, ChainSameBitsAsThePairLoopLinearDashpot) {
  ContactSpec c;
  c.normal = "linear_dashpot";
  c.stiffness_n_m = 1e8;
  expect_chain_identical(c, 3e-3);
}

TEST(Axial, SameTrajectoryAsTheGeneralLoop) {
  Simulation<2> fast = column(20, true), slow = column(20, false);
  ASSERT_TRUE(fast.axial());
  ASSERT_FALSE(slow.axial());
  const std::int64_t steps = 100'000;  // 0.1 s: the whole envelope, the column pumped by the plate
  fast.run(steps);
  slow.run(steps);
  const std::size_t n = fast.size();
  for (std::size_t i = 0; i < n; ++i) {
    EXPECT_NEAR(fast.state().pos[n + i], slow.state().pos[n + i], 1e-12) << "grain " << i;
    EXPECT_NEAR(fast.state().vel[n + i], slow.state().vel[n + i], 1e-9) << "grain " << i;
    EXPECT_EQ(slow.state().pos[i], 0.0) << "the general loop keeps the column on its line";
    EXPECT_EQ(slow.state().angvel[i], 0.0);
  }
}

TEST(Axial, SameSeparationAsTheGeneralLoop) {
  ColumnModel model;
  model.column.balls = 2;
  OnsetOptions opt;
  const ProtocolRun run = protocol_run(opt, 1e-3, 16.0);  // above the onset: separates near the ramp's end
  const Separation fast = observe_run(model, run.drive, run.duration_s, opt);
  model.sim.axial_fast_path = false;
  const Separation slow = observe_run(model, run.drive, run.duration_s, opt);
  ASSERT_TRUE(fast.detached);
  ASSERT_TRUE(slow.detached);
  EXPECT_EQ(fast.steps, slow.steps);
  EXPECT_DOUBLE_EQ(fast.time_s, slow.time_s);
}

}  // namespace
