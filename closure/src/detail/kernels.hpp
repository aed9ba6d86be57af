#pragma once
// Branch-free per-cell kernels shared by the scalar and the batched entry points, so both compute
// bit-identical results. Inputs are assumed validated.
#include "ssdrag/radial_distribution.hpp"

namespace ssdrag::detail {

/// g0 of form R at (alpha_s, alpha_b); inv_d_s = 1/d_s, inv_d_b = 1/d_b [1/m], d_sb = d_s d_b/(d_s+d_b) [m].
///
/// Packing policy: the fractions are scaled by c = S_c / S with S = alpha_s + alpha_b, S_c = min(S, S_max), so
/// alpha_g = 1 - S_c and d_sb xi_c / alpha_g = d_sb xi S_c / (S alpha_g). Both 1/alpha_g and S_c/(S alpha_g)
/// come from one division t = 1/(S alpha_g) (divisions dominate this kernel's cost); S is floored at 1e-200
/// so an empty cell gives g0 = 1 (xi = 0 there, so the floor changes nothing else).
template <RadialDistribution R>
[[gnu::always_inline]] inline double g0_kernel(double alpha_s, double alpha_b, double inv_d_s, double inv_d_b, double d_sb,
                        double max_packing) {
  const double solids = alpha_s + alpha_b;
  const double solids_c = solids < max_packing ? solids : max_packing;
  const double solids_f = solids > 1.0e-200 ? solids : 1.0e-200;
  const double t = 1.0 / (solids_f * (1.0 - solids_c));
  const double inv_gas = solids_f * t;  // 1 / alpha_g
  if constexpr (R == RadialDistribution::carnahan_starling) {
    return (1.0 - 0.5 * solids_c) * inv_gas * inv_gas * inv_gas;
  } else {
    const double y = d_sb * (alpha_s * inv_d_s + alpha_b * inv_d_b) * solids_c * t;  // d_sb xi_c / alpha_g
    if constexpr (R == RadialDistribution::lebowitz) {
      return inv_gas * (1.0 + 3.0 * y);
    } else {  // mansoori
      return inv_gas * (1.0 + 3.0 * y + 2.0 * y * y);
    }
  }
}

}  // namespace ssdrag::detail
