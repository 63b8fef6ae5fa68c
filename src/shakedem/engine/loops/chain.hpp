// The contact kernel of a vertical chain: grains 0 .. n-1 on one vertical
// line, ordered bottom to top (y_0 < y_1 < ... < y_{n-1}). On a line only
// neighbours can touch: for grains k and k+2 to meet, the overlaps with the
// grain between them would have to add up to its diameter, while the run is
// stopped at any overlap above max_overlap_fraction (< 1) x the radius. So
// the contacts are exactly the n - 1 pairs (k, k+1), in that order, with the
// upward normal, and no pair list is needed.
//
// Same arithmetic, in the same order, as Simulation's axial loop over the
// pairs (k, k+1): F_n = law(xi, dxi/dt) with xi = R_k + R_{k+1} - (y_{k+1} - y_k) [m],
// dxi/dt = v_k - v_{k+1} [m/s]; F_y on k gets -F_n, on k+1 +F_n [N]; the
// results are the same bits. The loops are branch-free, so they vectorize;
// the functions are compiled twice (AVX2 and baseline x86-64, picked at load
// time). Both give the same bits: AVX2 without FMA rounds each operation as
// the baseline does.
#pragma once

#include <cstddef>

#include "shakedem/model/model.hpp"

namespace shakedem {

struct ChainArrays {
  const double* y;         // n heights [m]
  const double* vy;        // n vertical velocities [m/s]
  const double* radius;    // n radii [m]
  const double* weight;    // n gravity forces m_i g_y [N] (negative: down)
  const double* rho;       // n - 1: Hertz prefactor of pair (k, k+1) [N/m^(3/2)]
  const double* m_eff;     // n - 1: effective mass of pair (k, k+1) [kg]
  const double* inv_rmin;  // n - 1: 1 / min(R_k, R_{k+1}) [1/m]
  double* fn;              // n + 1 scratch: fn[k + 1] = normal force of pair k [N]; fn[0] = fn[n] = 0
  double* fy;              // n out: vertical force on each grain, gravity included [N]
  std::size_t n;
};

struct ChainResult {
  std::size_t contacts;  // pairs with xi > 0
  double max_rel_overlap;  // largest xi / min(R_k, R_{k+1}) [-]
  double finite_check;     // sum of every fy and y: not finite iff one of them is not
};

// The kernel for the normal law `law` (every law of NormalLaw: its
// unclamped_force, the clamp applied here).
ChainResult chain_forces(const NormalLaw& law, const ChainArrays& a);

}  // namespace shakedem
