// The force of one grain-grain pair (pair_kernel), and the loop over a
// block's touching pairs that evaluates it for many pairs at once
// (pair_batch): the reference loop (loops/serial.hpp) and the threaded loop
// (loops/threaded.hpp) both call it, then add the results in list order.
//
// pair_batch is compiled three times: baseline x86-64, AVX2 and AVX-512
// (attributes below; the build passes -ffp-contract=off, so no version fuses
// a multiply and an add). Each lane of a vector runs one pair's lines in the
// order they are written, and +, -, *, / and sqrt are correctly rounded in
// every instruction set: the three give the same bits, which
// tests/unit_pair_kernel_test.cpp checks. What the wide versions gain is
// throughput: a pair's force is a chain of square roots and divisions
// (|d|, 1/|d|, sqrt(xi), the Coulomb cap) that one pair alone leaves waiting.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

#include "shakedem/base/error.hpp"
#include "shakedem/base/vec.hpp"
#include "shakedem/engine/neighbor/pair_search.hpp"
#include "shakedem/model/contact_spec.hpp"

namespace shakedem {

// What a pair's force reads: the grains' arrays as raw pointers, component
// major as in State (pos[d * n + i]), and the pair coefficients
// (coef[k & coef_mask]: one entry for identical grains).
template <int D>
struct GrainView {
  const double* pos;
  const double* vel;
  const double* angvel;
  const double* radius;      // [m]
  const double* inv_radius;  // 1 / R [1/m]
  std::size_t n;
  const PairCoefficients* coef;
  std::size_t coef_mask;

  template <int M>
  [[gnu::always_inline]] Vec<M> at(const double* a, std::size_t i) const {
    Vec<M> v;
    for (int d = 0; d < M; ++d) v[d] = a[static_cast<std::size_t>(d) * n + i];
    return v;
  }
  [[gnu::always_inline]] const PairCoefficients& pair_coef(std::size_t k) const { return coef[k & coef_mask]; }
};

// The force of an overlapping pair k = (i, j): on i, fi [N] (on j: -fi);
// the torques on i and j, ti and tj [N m]; and xi / min(R_i, R_j). A law
// with history advances the pair's tangential displacement `hist` [m] by dt
// (0: evaluated as it stands).
// n points from i to j; the force on i is -F_n n + F_t, F_n by the normal
// law, F_t by the tangential law from the contact-point velocity
// (docs/model.md section 2; the same lines for D = 2 and 3).
// d = x_j - x_i [m] and dist2 = d . d [m^2] as pair_kernel computes them
// (pass 1 of block_forces has them already).
template <int D, class NL, class TL>
[[gnu::always_inline]] inline void pair_kernel_at(const GrainView<D>& g, std::size_t k, std::size_t i, std::size_t j,
                                                  const Vec<D>& d, double dist2, const NL& nl, const TL& tl, double dt,
                                                  Vec<D>& hist, Vec<D>& fi, Vec<kRot<D>>& ti, Vec<kRot<D>>& tj,
                                                  double& rel) {
  using V = Vec<D>;
  using A = Vec<kRot<D>>;
  const double reach = g.radius[i] + g.radius[j];
  const double dist = std::sqrt(dist2);
  const double xi = reach - dist;                // overlap [m]
  const double inv_dist = dist * (1.0 / dist2);  // 1/|d|: the division runs beside the root
  const V nrm = d * inv_dist;
  const V vi = g.template at<D>(g.vel, i), vj = g.template at<D>(g.vel, j);
  const A wi = g.template at<kRot<D>>(g.angvel, i), wj = g.template at<kRot<D>>(g.angvel, j);
  const V vrel = vi - vj;  // of i relative to j [m/s]
  // dxi/dt = v_rel . n [m/s], as (v_rel . d) / |d|: the dot product need not
  // wait for the square root and the division (a shorter dependency chain).
  const double rate = dot(vrel, d) * inv_dist;
  const double fn = nl.force(g.pair_coef(k), xi, rate);
  // Contact-point velocity of i relative to j: lever +R_i n on i, -R_j n on j;
  // its tangential part v_t = v_c - (v_c . n) n sets the direction of F_t.
  // w_i x (R_i n) + w_j x (R_j n) = ((R_i w_i + R_j w_j) x d) / |d|: one cross
  // product, with d so that it need not wait for 1/|d|; it is perpendicular
  // to n, so v_c . n = v_rel . n = dxi/dt.
  const double ri = g.radius[i], rj = g.radius[j];
  const V vc = vrel + cross(wi * ri + wj * rj, d) * inv_dist;
  const V vt = vc - nrm * rate;
  V ft;  // capped by mu max(F_n, 0)
  if constexpr (TL::kHistory)
    ft = tl.template force<D>(vt, std::max(fn, 0.0), nrm, nl.stiffness(g.pair_coef(k), xi), dt, hist);
  else
    ft = tl.template force<D>(vt, std::max(fn, 0.0));
  fi = ft - nrm * fn;
  // (R_i n) x F_t on i and (-R_j n) x (-F_t) on j [N m]: both R (n x F_t).
  const A nxf = torque(nrm, ft);
  ti = nxf * ri;
  tj = nxf * rj;
  rel = xi * std::max(g.inv_radius[i], g.inv_radius[j]);  // = xi / min(R_i, R_j), bit for bit
}

template <int D, class NL, class TL>
[[gnu::always_inline]] inline void pair_kernel(const GrainView<D>& g, std::size_t k, std::size_t i, std::size_t j,
                                               const NL& nl, const TL& tl, double dt, Vec<D>& hist, Vec<D>& fi,
                                               Vec<kRot<D>>& ti, Vec<kRot<D>>& tj, double& rel) {
  const Vec<D> d = g.template at<D>(g.pos, j) - g.template at<D>(g.pos, i);
  pair_kernel_at<D>(g, k, i, j, d, dot(d, d), nl, tl, dt, hist, fi, ti, tj, rel);
}

// pair_batch's input per pair, from pass 1: d (D), d . d (1) and, for a law
// with history, the tangential displacement (D; pair_batch advances it in
// place, pass 3 copies it back to the pair's own); component c of pair p at
// geo[c * stride + p]. (The displacements in the pairs' own places would
// need a gather and a scatter, and GCC 12 vectorizes no scatter.)
template <int D>
constexpr std::size_t pair_geo_rows(bool history) {
  return history ? 2 * D + 1 : D + 1;
}

// pair_batch's output per pair: F on i (D), torque on i (kR), torque on j
// (kR), xi / min(R_i, R_j) (1); component c of pair p at out[c * q + p].
template <int D>
inline constexpr std::size_t kPairOut = D + 2 * kRot<D> + 1;

// The instruction sets pair_batch is compiled for.
enum class KernelIsa { baseline, avx2, avx512 };

// The widest this CPU runs (and this build has: baseline alone from clang
// or off x86-64).
inline KernelIsa best_kernel_isa() {
#if !defined(__x86_64__) || defined(__clang__)
  return KernelIsa::baseline;
#else
  __builtin_cpu_init();
  if (__builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq") && __builtin_cpu_supports("avx512vl"))
    return KernelIsa::avx512;
  if (__builtin_cpu_supports("avx2")) return KernelIsa::avx2;
  return KernelIsa::baseline;
#endif
}

inline const char* kernel_isa_keyword(KernelIsa isa) {
  switch (isa) {
    case KernelIsa::avx512:
      return "avx512";
    case KernelIsa::avx2:
      return "avx2";
    case KernelIsa::baseline:
      break;
  }
  return "baseline";
}

// SimulationOptions::kernel_isa: auto (the widest this CPU runs), baseline,
// avx2, avx512 (refused on a CPU without it). Speed only: the same bits.
inline KernelIsa kernel_isa_from(const std::string& keyword) {
  const KernelIsa best = best_kernel_isa();
  if (keyword == "auto") return best;
  for (const KernelIsa isa : {KernelIsa::baseline, KernelIsa::avx2, KernelIsa::avx512})
    if (keyword == kernel_isa_keyword(isa)) {
      if (static_cast<int>(isa) > static_cast<int>(best))
        keyword_fail("kernel_isa", keyword,
                     std::string("this CPU (or build) runs at most ") + kernel_isa_keyword(best));
      return isa;
    }
  keyword_fail("kernel_isa", keyword, "must be one of auto, baseline, avx2, avx512");
}

// The touching pairs own[0 .. q) (list indices, each pair once): pair_kernel
// for each, into out (kPairOut<D> rows of q), from geo (pair_geo_rows rows
// of stride >= q); a law with history advances the displacements in geo. No
// pair's lines read another's results, so the loop may run several pairs in
// the lanes of one vector.
template <int D, class NL, class TL>
[[gnu::always_inline]] inline void pair_batch_body(const GrainView<D> g, const Pair* __restrict pairs,
                                                   const std::uint32_t* __restrict own, std::size_t q,
                                                   double* __restrict geo, std::size_t stride, const NL nl,
                                                   const TL tl, double dt, double* __restrict out) {
  constexpr int kR = kRot<D>;
#ifndef __clang__
#pragma GCC ivdep
#endif
  for (std::size_t p = 0; p < q; ++p) {
    const std::size_t k = own[p], i = pairs[k].i, j = pairs[k].j;
    Vec<D> h{};
    if constexpr (TL::kHistory)
      for (int c = 0; c < D; ++c) h[c] = geo[static_cast<std::size_t>(D + 1 + c) * stride + p];
    Vec<D> fi;
    Vec<kR> ti, tj;
    double rel;
    Vec<D> d;
    for (int c = 0; c < D; ++c) d[c] = geo[static_cast<std::size_t>(c) * stride + p];
    pair_kernel_at<D>(g, k, i, j, d, geo[static_cast<std::size_t>(D) * stride + p], nl, tl, dt, h, fi, ti, tj, rel);
    if constexpr (TL::kHistory)
      for (int c = 0; c < D; ++c) geo[static_cast<std::size_t>(D + 1 + c) * stride + p] = h[c];
    for (int c = 0; c < D; ++c) out[static_cast<std::size_t>(c) * q + p] = fi[c];
    for (int c = 0; c < kR; ++c) {
      out[static_cast<std::size_t>(D + c) * q + p] = ti[c];
      out[static_cast<std::size_t>(D + kR + c) * q + p] = tj[c];
    }
    out[static_cast<std::size_t>(D + 2 * kR) * q + p] = rel;
  }
}

#if defined(__x86_64__) && !defined(__clang__)
#define SHAKEDEM_PAIR_BATCH_ISA(name, isa)                                                                      \
  template <int D, class NL, class TL>                                                                          \
  [[gnu::target(isa), gnu::flatten]] void name(const GrainView<D> g, const Pair* pairs, const std::uint32_t* own, \
                                               std::size_t q, double* geo, std::size_t stride, const NL nl,       \
                                               const TL tl, double dt, double* out) {                           \
    pair_batch_body<D>(g, pairs, own, q, geo, stride, nl, tl, dt, out);                                         \
  }
SHAKEDEM_PAIR_BATCH_ISA(pair_batch_avx2, "avx2")
SHAKEDEM_PAIR_BATCH_ISA(pair_batch_avx512, "avx512f,avx512dq,avx512vl")
#undef SHAKEDEM_PAIR_BATCH_ISA
#define SHAKEDEM_PAIR_BATCH_WIDE 1
#endif

template <int D, class NL, class TL>
inline void pair_batch(KernelIsa isa, const GrainView<D>& g, const Pair* pairs, const std::uint32_t* own,
                       std::size_t q, double* geo, std::size_t stride, const NL& nl, const TL& tl, double dt,
                       double* out) {
#ifdef SHAKEDEM_PAIR_BATCH_WIDE
  if (isa == KernelIsa::avx512) return pair_batch_avx512<D>(g, pairs, own, q, geo, stride, nl, tl, dt, out);
  if (isa == KernelIsa::avx2) return pair_batch_avx2<D>(g, pairs, own, q, geo, stride, nl, tl, dt, out);
#else
  (void)isa;
#endif
  pair_batch_body<D>(g, pairs, own, q, geo, stride, nl, tl, dt, out);
}

}  // namespace shakedem
