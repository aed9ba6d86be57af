#pragma once
// Batched K_sb over one block of cells, specialised on the g0 form at compile time so the loop vectorises.
#include <cstddef>

#include "detail/kernels.hpp"
#include "ssdrag/mixture.hpp"

namespace ssdrag::detail {

/// Cells per block: four input arrays of a block stay in L1 between validation and evaluation.
inline constexpr std::size_t kBlock = 512;

/// Constants of a mixture, computed once per call.
struct MixtureConstants {
  double prefactor;  // C of syamlal_prefactor()
  double inv_d_s, inv_d_b, d_sb, max_packing;
};

MixtureConstants mixture_constants(const Mixture& mix);

template <RadialDistribution R>
inline void syamlal_block(const MixtureConstants& m, std::size_t n, const double* __restrict alpha_s,
                          const double* __restrict alpha_b, const double* __restrict slip,
                          double* __restrict K) {
  for (std::size_t i = 0; i < n; ++i) {
    const double g0 = g0_kernel<R>(alpha_s[i], alpha_b[i], m.inv_d_s, m.inv_d_b, m.d_sb, m.max_packing);
    K[i] = m.prefactor * alpha_s[i] * alpha_b[i] * g0 * slip[i];  // eq. (10)
  }
}

/// Dispatches on the g0 form.
inline void syamlal_block(RadialDistribution rdf, const MixtureConstants& m, std::size_t n, const double* alpha_s,
                          const double* alpha_b, const double* slip, double* K) {
  switch (rdf) {
    case RadialDistribution::mansoori:
      return syamlal_block<RadialDistribution::mansoori>(m, n, alpha_s, alpha_b, slip, K);
    case RadialDistribution::carnahan_starling:
      return syamlal_block<RadialDistribution::carnahan_starling>(m, n, alpha_s, alpha_b, slip, K);
    case RadialDistribution::lebowitz:
    default:
      return syamlal_block<RadialDistribution::lebowitz>(m, n, alpha_s, alpha_b, slip, K);
  }
}

/// Index of the first bad cell in [0, n) or n when all are valid (NaN-safe comparisons).
inline std::size_t first_bad_cell(std::size_t n, const double* alpha_s, const double* alpha_b, const double* slip) {
  bool any_bad = false;
  for (std::size_t i = 0; i < n; ++i) {
    const bool ok = alpha_s[i] >= 0.0 && alpha_b[i] >= 0.0 && alpha_s[i] + alpha_b[i] < 1.0 && slip[i] >= 0.0 &&
                    slip[i] < 1.0e300;
    any_bad |= !ok;
  }
  if (!any_bad) return n;
  for (std::size_t i = 0; i < n; ++i) {
    const bool ok = alpha_s[i] >= 0.0 && alpha_b[i] >= 0.0 && alpha_s[i] + alpha_b[i] < 1.0 && slip[i] >= 0.0 &&
                    slip[i] < 1.0e300;
    if (!ok) return i;
  }
  return n;
}

}  // namespace ssdrag::detail
