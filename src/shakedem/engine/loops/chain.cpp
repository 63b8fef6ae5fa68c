#include "shakedem/engine/loops/chain.hpp"

#include <algorithm>
#include <cmath>
#include <variant>

namespace shakedem {
namespace {

template <class NL>
[[gnu::always_inline]] inline ChainResult chain_forces_impl(const NL& law, const ChainArrays& a) {
  const std::size_t n = a.n;
  const double* __restrict y = a.y;
  const double* __restrict vy = a.vy;
  const double* __restrict r = a.radius;
  const double* __restrict rho = a.rho;
  const double* __restrict m_eff = a.m_eff;
  const double* __restrict inv_rmin = a.inv_rmin;
  double* __restrict fn = a.fn;
  double* __restrict fy = a.fy;
  if (n == 0) return {0, 0.0, 0.0};
  // Pass 1: the force of every pair; zero where the grains are apart. The
  // clamp is hoisted out of the loop, so the loop body has no branch.
  const std::size_t m = n - 1;
  const double floor_force = law.clamp_attractive ? 0.0 : -HUGE_VAL;
  double max_rel = 0.0;
  std::size_t contacts = 0;
  // max is exact in any order, and so is the count: the SIMD reduction gives
  // the serial loop's result.
#pragma omp simd reduction(max : max_rel) reduction(+ : contacts)
  for (std::size_t k = 0; k < m; ++k) {
    const double xi = r[k] + r[k + 1] - (y[k + 1] - y[k]);
    const double rate = vy[k] - vy[k + 1];
    const double f = std::max(law.unclamped_force(rho[k], m_eff[k], std::max(xi, 0.0), rate), floor_force);
    fn[k + 1] = xi > 0.0 ? f : 0.0;
    max_rel = std::max(max_rel, xi * inv_rmin[k]);  // <= 0 while apart
    contacts += xi > 0.0 ? 1 : 0;
  }
  // Pass 2: gravity, then +F from the pair below, then -F from the pair above
  // (the order in which the pair loop adds them). fn[0] = fn[n] = 0 stand
  // for the missing pairs below the first grain and above the last; adding
  // them changes no bit (x + 0 = x).
  // The sum of every force and height is NaN or inf exactly when one of
  // them is: the caller's sanity check, in any summation order.
  const double* __restrict w = a.weight;
  double finite_check = 0.0;
#pragma omp simd reduction(+ : finite_check)
  for (std::size_t k = 0; k < n; ++k) {
    fy[k] = (w[k] + fn[k]) + -fn[k + 1];
    finite_check += fy[k] + y[k];
  }
  return {contacts, max_rel, finite_check};
}

// Compiled twice (AVX2 and baseline x86-64, picked at load time), once per law.
template <class NL>
__attribute__((target_clones("avx2", "default"))) ChainResult chain_forces_of(const NL& law, const ChainArrays& a) {
  return chain_forces_impl(law, a);
}

}  // namespace

ChainResult chain_forces(const NormalLaw& law, const ChainArrays& a) {
  return std::visit([&](const auto& l) { return chain_forces_of(l, a); }, law);
}

}  // namespace shakedem
