#pragma once
// Branch-free per-cell kernels shared by the scalar and the batched entry points, so both compute
// bit-identical results. Inputs are assumed validated.
#include "ssdrag/radial_distribution.hpp"

namespace ssdrag::detail {

/// Fractions scaled onto the packing limit (the packing policy of radial_distribution.hpp).
struct CappedFractions {
  double alpha_s, alpha_b, solids;
};

inline CappedFractions cap_to_packing(double alpha_s, double alpha_b, double max_packing) {
  const double solids = alpha_s + alpha_b;
  const double scale = solids > max_packing ? max_packing / solids : 1.0;
  return {alpha_s * scale, alpha_b * scale, solids * scale};
}

/// g0 of form R at (alpha_s, alpha_b); inv_d_s = 1/d_s, inv_d_b = 1/d_b [1/m], d_sb = d_s d_b/(d_s+d_b) [m].
template <RadialDistribution R>
inline double g0_kernel(double alpha_s, double alpha_b, double inv_d_s, double inv_d_b, double d_sb,
                        double max_packing) {
  const CappedFractions c = cap_to_packing(alpha_s, alpha_b, max_packing);
  const double inv_gas = 1.0 / (1.0 - c.solids);  // 1 / alpha_g
  if constexpr (R == RadialDistribution::carnahan_starling) {
    return (1.0 - 0.5 * c.solids) * inv_gas * inv_gas * inv_gas;
  } else {
    const double y = d_sb * (c.alpha_s * inv_d_s + c.alpha_b * inv_d_b) * inv_gas;  // d_sb xi / alpha_g
    if constexpr (R == RadialDistribution::lebowitz) {
      return inv_gas * (1.0 + 3.0 * y);
    } else {  // mansoori
      return inv_gas * (1.0 + 3.0 * y + 2.0 * y * y);
    }
  }
}

}  // namespace ssdrag::detail
