// The pair forces in every instruction set (SimulationOptions::kernel_isa,
// engine/loops/pair_kernel.hpp): baseline x86-64, AVX2 and AVX-512 run the
// same lines per pair, lane by lane, with no fused multiply-add, so a run
// gives the same bits in each (EXPECT_EQ on doubles), for every law pair,
// in 2D and 3D, on 1 and 2 threads. The system makes every branch of the
// laws happen: a hot, dense, polydisperse pile of two materials on a
// floor, sliding and sticking contacts, pairs that part and meet.
#include <cmath>
#include <cstdint>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include <gtest/gtest.h>

#include "shakedem/engine/simulation.hpp"

namespace {

using shakedem::KernelIsa;

std::vector<std::string> isas_here() {
  std::vector<std::string> out{"baseline"};
  if (static_cast<int>(shakedem::best_kernel_isa()) >= static_cast<int>(KernelIsa::avx2)) out.push_back("avx2");
  if (shakedem::best_kernel_isa() == KernelIsa::avx512) out.push_back("avx512");
  return out;
}

struct Final {
  std::vector<double> pos, vel, angvel;
  std::size_t contacts;
};

// 2D: 10 x 8 discs; 3D: 6 x 6 x 4 spheres; radii 1 mm +- 2 %, spacing
// 1.98 mm (most neighbours overlap at once) in a closed box, random
// velocities up to 0.1 m/s and spins up to 300 rad/s, two materials (steel,
// and one 10 times softer), 800 steps of 2e-7 s.
template <int D>
Final run_pile(const std::string& normal, const std::string& tangential, const std::string& isa, int threads) {
  using V = shakedem::Vec<D>;
  using A = shakedem::Vec<shakedem::kRot<D>>;
  shakedem::SimulationOptions opt;
  opt.dt_s = 2e-7;
  opt.typical_speed_m_s = 1.0;
  opt.contact.normal = normal;
  opt.contact.tangential = tangential;
  opt.contact.dissipation_s = 5e-7;
  opt.contact.stiffness_n_m = 1e6;
  opt.contact.restitution = 0.7;
  opt.kernel_isa = isa;
  opt.threads = threads;
  opt.adaptive_threads = false;
  opt.parallel_min_grains = 1;
  shakedem::Material soft;
  soft.young_pa /= 10.0;
  shakedem::Simulation<D> sim(opt, {shakedem::Material{}, soft});
  const int nx = D == 2 ? 10 : 6, ny = D == 2 ? 1 : 6, nz = D == 2 ? 8 : 4;
  const double a = 1.98e-3;
  sim.add_wall(shakedem::horizontal_plate<D>("floor", 0.0));
  const double extent[3] = {nx * a, ny * a, nz * a};
  for (int axis = 0; axis < D; ++axis) {
    if (axis < D - 1) sim.add_wall(shakedem::side_wall<D>("low", axis, 0.0, +1.0));
    sim.add_wall(shakedem::side_wall<D>("high", axis, extent[axis == D - 1 ? 2 : axis], -1.0));
  }
  std::uint32_t seed = 11u;
  const auto uniform = [&seed] {
    seed = seed * 1664525u + 1013904223u;
    return static_cast<double>(seed >> 8) / 16777216.0;
  };
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        V x, v;
        A w;
        x[0] = (i + 0.5) * a;
        if constexpr (D == 3) x[1] = (j + 0.5) * a;
        x[D - 1] = (k + 0.5) * a;
        for (int c = 0; c < D; ++c) v[c] = 0.2 * (uniform() - 0.5);
        for (int c = 0; c < shakedem::kRot<D>; ++c) w[c] = 600.0 * uniform() - 300.0;
        const double r = 1e-3 * (0.98 + 0.04 * uniform());
        sim.add_particle(x, r, (i + j + k) % 2, v, w);
      }
  sim.initialize();
  sim.run(800);
  return {sim.state().pos, sim.state().vel, sim.state().angvel, sim.contact_count()};
}

// Every law the engine knows: the alternatives of its variants (a new law is
// tested here once it is one of them).
template <class Variant>
std::vector<std::string> keywords_of() {
  std::vector<std::string> out;
  [&]<std::size_t... I>(std::index_sequence<I...>) {
    (out.push_back(std::variant_alternative_t<I, Variant>::keyword), ...);
  }(std::make_index_sequence<std::variant_size_v<Variant>>{});
  return out;
}

long mismatches(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) return -1;
  long bad = 0;
  for (std::size_t k = 0; k < a.size(); ++k) bad += a[k] != b[k];
  return bad;
}

template <int D>
void expect_same_bits_in_every_isa() {
  const std::vector<std::string> normals = keywords_of<shakedem::NormalLaw>();
  const std::vector<std::string> tangentials = keywords_of<shakedem::TangentialLaw>();
  ASSERT_GE(normals.size(), 2u);
  ASSERT_GE(tangentials.size(), 3u);
  for (const std::string& normal : normals)
    for (const std::string& tangential : tangentials) {
      const Final ref = run_pile<D>(normal, tangential, "baseline", 1);
      ASSERT_GT(ref.contacts, 0u);
      for (const int threads : {1, 2})
        for (const std::string& isa : isas_here()) {
          if (threads == 1 && isa == "baseline") continue;
          const Final got = run_pile<D>(normal, tangential, isa, threads);
          const std::string what = normal + " + " + tangential + ", " + isa + ", " + std::to_string(threads) +
                                   " threads, D = " + std::to_string(D);
          EXPECT_EQ(mismatches(ref.pos, got.pos), 0) << what;
          EXPECT_EQ(mismatches(ref.vel, got.vel), 0) << what;
          EXPECT_EQ(mismatches(ref.angvel, got.angvel), 0) << what;
          EXPECT_EQ(ref.contacts, got.contacts) << what;
        }
    }
}

TEST(PairKernel, EveryInstructionSetGivesTheBaselineBits3D) { expect_same_bits_in_every_isa<3>(); }
TEST(PairKernel, EveryInstructionSetGivesTheBaselineBits2D) { expect_same_bits_in_every_isa<2>(); }

// The pile is not at rest: the laws' branches are exercised, the contacts
// change (so a wrong lane would show).
TEST(PairKernel, ThePileCollides) {
  const Final a = run_pile<3>("hertz_brilliantov", "cundall_strack", "baseline", 1);
  double vmax = 0.0;
  for (const double v : a.vel) vmax = std::max(vmax, std::abs(v));
  EXPECT_GT(a.contacts, 100u);
  EXPECT_GT(vmax, 0.05);
}

TEST(PairKernel, AnUnknownInstructionSetIsRefusedWithWhatIsAllowed) {
  shakedem::SimulationOptions opt;
  opt.kernel_isa = "avx9";
  try {
    shakedem::Simulation<3> sim(opt);
    FAIL() << "kernel_isa = avx9 was accepted";
  } catch (const shakedem::ParameterError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("kernel_isa = avx9"), std::string::npos) << msg;
    EXPECT_NE(msg.find("auto, baseline, avx2, avx512"), std::string::npos) << msg;
  }
}

TEST(PairKernel, AnInstructionSetThisCpuLacksIsRefused) {
  if (shakedem::best_kernel_isa() == KernelIsa::avx512) GTEST_SKIP() << "this CPU runs every instruction set";
  shakedem::SimulationOptions opt;
  opt.kernel_isa = "avx512";
  EXPECT_THROW(shakedem::Simulation<3> sim(opt), shakedem::ParameterError);
}

}  // namespace
