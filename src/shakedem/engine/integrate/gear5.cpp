#include "shakedem/engine/integrate/gear5.hpp"

namespace shakedem {

// Both kernels are compiled twice, for AVX2 and for baseline x86-64, and the
// loader picks one for the CPU. They give the same bits: without FMA every
// vector operation rounds as the scalar one does. Each dispatches once, on
// which arrays it was given, to a loop without branches.

namespace {

// Predictor: Taylor series of the scaled derivatives (Pascal triangle), with
// r1 = v dt. r4 is unchanged. kPos: there is an x (not for the rotation).
template <bool kPos>
[[gnu::always_inline]] inline void predict_pass(double* __restrict x, double* __restrict v, double* __restrict r2,
                                                double* __restrict r3, const double* __restrict r4, std::size_t m,
                                                double dt) {
  const double inv_dt = 1.0 / dt;
  for (std::size_t k = 0; k < m; ++k) {
    const double r1 = v[k] * dt, q2 = r2[k], q3 = r3[k], q4 = r4[k];
    if constexpr (kPos) x[k] += r1 + q2 + q3 + q4;
    v[k] = (r1 + 2.0 * q2 + 3.0 * q3 + 4.0 * q4) * inv_dt;
    r2[k] = q2 + 3.0 * q3 + 6.0 * q4;
    r3[k] = q3 + 4.0 * q4;
  }
}

// Corrector: Delta = (dt^2/2) a - r2_predicted; r_k += c_k Delta; then the
// predictor of the next step on the corrected values (in registers), the same
// expressions as predict_pass, so the same bits as two passes. kKeep: the
// corrected x, v are written to xc, vc; otherwise they stay in registers.
template <bool kPos, bool kKeep>
[[gnu::always_inline]] inline void correct_predict_pass(double* __restrict x, double* __restrict v,
                                                        double* __restrict xc, double* __restrict vc,
                                                        double* __restrict r2, double* __restrict r3,
                                                        double* __restrict r4, const double* __restrict f,
                                                        const double* __restrict inv_m, std::size_t n, const double* c,
                                                        double dt, double h2) {
  const double c0 = c[0], c1 = c[1], c2 = c[2], c3 = c[3], c4 = c[4];
  const double inv_dt = 1.0 / dt;
  for (std::size_t i = 0; i < n; ++i) {
    const double delta = h2 * f[i] * inv_m[i] - r2[i];
    const double v1 = v[i] + c1 * delta * inv_dt;
    const double q2 = r2[i] + c2 * delta, q3 = r3[i] + c3 * delta, q4 = r4[i] + c4 * delta;
    const double r1 = v1 * dt;
    if constexpr (kPos) {
      const double x1 = x[i] + c0 * delta;
      if constexpr (kKeep) xc[i] = x1;
      x[i] = x1 + (r1 + q2 + q3 + q4);
    }
    if constexpr (kKeep) vc[i] = v1;
    r4[i] = q4;
    v[i] = (r1 + 2.0 * q2 + 3.0 * q3 + 4.0 * q4) * inv_dt;
    r2[i] = q2 + 3.0 * q3 + 6.0 * q4;
    r3[i] = q3 + 4.0 * q4;
  }
}

}  // namespace

__attribute__((target_clones("avx2", "default"))) void gear5_predict(double* x, double* v, double* r2, double* r3,
                                                                     const double* r4, std::size_t m, double dt) {
  if (x) predict_pass<true>(x, v, r2, r3, r4, m, dt);
  else predict_pass<false>(nullptr, v, r2, r3, r4, m, dt);
}

__attribute__((target_clones("avx2", "default"))) void gear5_correct_predict(
    double* x, double* v, double* xc, double* vc, double* r2, double* r3, double* r4, const double* f,
    const double* inv_m, std::size_t n, const double* c, double dt, double h2) {
  if (x && vc) correct_predict_pass<true, true>(x, v, xc, vc, r2, r3, r4, f, inv_m, n, c, dt, h2);
  else if (x) correct_predict_pass<true, false>(x, v, nullptr, nullptr, r2, r3, r4, f, inv_m, n, c, dt, h2);
  else if (vc) correct_predict_pass<false, true>(nullptr, v, nullptr, vc, r2, r3, r4, f, inv_m, n, c, dt, h2);
  else correct_predict_pass<false, false>(nullptr, v, nullptr, nullptr, r2, r3, r4, f, inv_m, n, c, dt, h2);
}

}  // namespace shakedem
