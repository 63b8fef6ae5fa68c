// The tangential law of Haff & Werner as a pure function (model/
// tangential_force.hpp), against its closed form
//   F_t = -v_t/|v_t| min(gamma_t |v_t|, mu F_n):
//  - below the cap (gamma_t |v_t| < mu F_n) the force is viscous, -gamma_t v_t;
//  - above it, the Coulomb force mu F_n against v_t;
//  - the two branches meet at gamma_t |v_t| = mu F_n (the force is continuous);
//  - v_t = 0 and mu F_n = 0 give no force (no 0/0).
// The branch is chosen by comparing squares; these cases pin it down.
#include <cmath>

#include <gtest/gtest.h>

#include "shakedem/model/tangential_force.hpp"

namespace {

using shakedem::Vec;
using shakedem::haff_werner_force;

constexpr double kGamma = 0.3, kMu = 0.5;  // kg/s, - (the paper's Table 1)

// A tangential velocity of speed s [m/s] along (3, 4, 12) / 13.
Vec<3> along(double s) { return Vec<3>{3.0 / 13.0 * s, 4.0 / 13.0 * s, 12.0 / 13.0 * s}; }

TEST(HaffWerner, ViscousBelowTheCoulombCapAndCoulombAbove) {
  const double fn = 3.0;                   // N: cap mu F_n = 1.5 N (not 1: its square is itself)
  const double s_cap = kMu * fn / kGamma;  // 3.333 m/s: gamma_t s = mu F_n
  for (const double s : {1e-6, 0.5, 0.9 * s_cap}) {
    const Vec<3> f = haff_werner_force<3>(kGamma, kMu, along(s), fn);
    for (int d = 0; d < 3; ++d) EXPECT_DOUBLE_EQ(f[d], -kGamma * along(s)[d]) << "viscous at s = " << s;
  }
  for (const double s : {1.1 * s_cap, 10.0, 1e3}) {
    const Vec<3> f = haff_werner_force<3>(kGamma, kMu, along(s), fn);
    const Vec<3> u = along(1.0);
    for (int d = 0; d < 3; ++d) EXPECT_DOUBLE_EQ(f[d], -kMu * fn * u[d]) << "Coulomb at s = " << s;
  }
}

TEST(HaffWerner, BranchesMeetAtTheCap) {
  const double fn = 3.0, s_cap = kMu * fn / kGamma;
  const Vec<3> below = haff_werner_force<3>(kGamma, kMu, along(s_cap * (1 - 1e-12)), fn);
  const Vec<3> above = haff_werner_force<3>(kGamma, kMu, along(s_cap * (1 + 1e-12)), fn);
  for (int d = 0; d < 3; ++d) EXPECT_NEAR(below[d], above[d], 1e-11 * kMu * fn);
  EXPECT_NEAR(norm(below), kMu * fn, 1e-11 * kMu * fn);
}

TEST(HaffWerner, NoForceWithoutSlipOrWithoutLoad) {
  const Vec<2> zero = haff_werner_force<2>(kGamma, kMu, Vec<2>{}, 1.0);
  EXPECT_EQ(zero[0], 0.0);
  EXPECT_EQ(zero[1], 0.0);
  const Vec<2> unloaded = haff_werner_force<2>(kGamma, kMu, Vec<2>{0.3, -0.4}, 0.0);
  EXPECT_EQ(std::abs(unloaded[0]), 0.0);
  EXPECT_EQ(std::abs(unloaded[1]), 0.0);
  const Vec<2> both = haff_werner_force<2>(kGamma, kMu, Vec<2>{}, 0.0);
  EXPECT_FALSE(std::isnan(both[0]) || std::isnan(both[1]));
  const Vec<2> undamped = haff_werner_force<2>(0.0, kMu, Vec<2>{0.3, -0.4}, 1.0);  // gamma_t = 0: no force
  EXPECT_EQ(std::abs(undamped[0]), 0.0);
  EXPECT_EQ(std::abs(undamped[1]), 0.0);
}

}  // namespace
