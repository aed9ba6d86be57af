#pragma once
// Batched K_sb over one block of cells, specialised on the g0 form at compile time so the loop vectorises.
#include <cstddef>

#include "detail/kernels.hpp"
#include "ssdrag/mixture.hpp"

namespace ssdrag::detail {

/// Batched entry points are compiled for several x86-64 levels and picked at load time (GCC function
/// multi-versioning, an ifunc), so portable binaries still use AVX2/AVX-512 where the CPU has them.
/// Contraction into FMA is off in ISO C++ mode (-std=c++20), so every version gives the same bits.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && !defined(SSDRAG_NO_MULTIVERSION)
#define SSDRAG_MULTIVERSION __attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))
#else
#define SSDRAG_MULTIVERSION
#endif

/// The block and cell helpers below are always_inline: inlined into each multiversioned entry point they are
/// compiled for its ISA level; left as calls they would run the baseline version inside the AVX-512 one
/// (tests/closure/kernels_inlined.sh checks the library has no out-of-line copy).

/// Cells per block: four input arrays of a block stay in L1 between validation and evaluation.
inline constexpr std::size_t kBlock = 512;

/// Constants of a mixture, computed once per call.
struct MixtureConstants {
  double prefactor;  // C of syamlal_prefactor()
  double inv_d_s, inv_d_b, d_sb, max_packing;
};

MixtureConstants mixture_constants(const Mixture& mix);

template <RadialDistribution R>
[[gnu::always_inline]] inline void syamlal_block(const MixtureConstants& m, std::size_t n, const double* __restrict alpha_s,
                          const double* __restrict alpha_b, const double* __restrict slip,
                          double* __restrict K) {
  for (std::size_t i = 0; i < n; ++i) {
    const double g0 = g0_kernel<R>(alpha_s[i], alpha_b[i], m.inv_d_s, m.inv_d_b, m.d_sb, m.max_packing);
    K[i] = m.prefactor * alpha_s[i] * alpha_b[i] * g0 * slip[i];  // eq. (10)
  }
}

/// K_sb over one block in one pass that also validates: returns the number of invalid cells (see cell_ok)
/// as a 0/1 sum (exact in any order). `K` is the caller's scratch; its values are meaningless when the count
/// is not 0.
template <RadialDistribution R>
[[gnu::always_inline]] inline double syamlal_block_checked(const MixtureConstants& m, std::size_t n, const double* __restrict alpha_s,
                                    const double* __restrict alpha_b, const double* __restrict slip,
                                    double* __restrict K) {
  double n_bad = 0.0;
#pragma omp simd reduction(+ : n_bad)
  for (std::size_t i = 0; i < n; ++i) {
    const double a = alpha_s[i], b = alpha_b[i], u = slip[i];
    const bool ok = (a >= 0.0) & (b >= 0.0) & (a + b < 1.0) & (u >= 0.0) & (u < 1.0e300);
    n_bad += ok ? 0.0 : 1.0;
    const double g0 = g0_kernel<R>(a, b, m.inv_d_s, m.inv_d_b, m.d_sb, m.max_packing);
    K[i] = m.prefactor * a * b * g0 * u;  // eq. (10)
  }
  return n_bad;
}

[[gnu::always_inline]] inline double syamlal_block_checked(RadialDistribution rdf, const MixtureConstants& m, std::size_t n,
                                    const double* alpha_s, const double* alpha_b, const double* slip, double* K) {
  switch (rdf) {
    case RadialDistribution::mansoori:
      return syamlal_block_checked<RadialDistribution::mansoori>(m, n, alpha_s, alpha_b, slip, K);
    case RadialDistribution::carnahan_starling:
      return syamlal_block_checked<RadialDistribution::carnahan_starling>(m, n, alpha_s, alpha_b, slip, K);
    case RadialDistribution::lebowitz:
    default:
      return syamlal_block_checked<RadialDistribution::lebowitz>(m, n, alpha_s, alpha_b, slip, K);
  }
}

/// K_cg = omega K_sb over one block; exactly 0 where a fraction or the slip is 0 (omega may be anything there).
template <RadialDistribution R>
[[gnu::always_inline]] inline void corrected_block(const MixtureConstants& m, std::size_t n, const double* __restrict alpha_s,
                            const double* __restrict alpha_b, const double* __restrict slip,
                            const double* __restrict omega, double* __restrict K) {
  for (std::size_t i = 0; i < n; ++i) {
    const double g0 = g0_kernel<R>(alpha_s[i], alpha_b[i], m.inv_d_s, m.inv_d_b, m.d_sb, m.max_packing);
    const double k = omega[i] * (m.prefactor * alpha_s[i] * alpha_b[i] * g0 * slip[i]);
    const bool active = (alpha_s[i] > 0.0) & (alpha_b[i] > 0.0) & (slip[i] > 0.0);
    K[i] = active ? k : 0.0;
  }
}

[[gnu::always_inline]] inline void corrected_block(RadialDistribution rdf, const MixtureConstants& m, std::size_t n, const double* alpha_s,
                            const double* alpha_b, const double* slip, const double* omega, double* K) {
  switch (rdf) {
    case RadialDistribution::mansoori:
      return corrected_block<RadialDistribution::mansoori>(m, n, alpha_s, alpha_b, slip, omega, K);
    case RadialDistribution::carnahan_starling:
      return corrected_block<RadialDistribution::carnahan_starling>(m, n, alpha_s, alpha_b, slip, omega, K);
    case RadialDistribution::lebowitz:
    default:
      return corrected_block<RadialDistribution::lebowitz>(m, n, alpha_s, alpha_b, slip, omega, K);
  }
}

/// Dispatches on the g0 form.
[[gnu::always_inline]] inline void syamlal_block(RadialDistribution rdf, const MixtureConstants& m, std::size_t n, const double* alpha_s,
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

/// 1.0 when a cell's inputs are valid (fractions >= 0 with a void left, finite slip >= 0), else 0.0. NaN fails
/// every comparison, so it is rejected too. A 0/1 double rather than a bool: GCC vectorises loops over it.
[[gnu::always_inline]] inline double cell_ok(double alpha_s, double alpha_b, double slip) {
  return (alpha_s >= 0.0 ? 1.0 : 0.0) * (alpha_b >= 0.0 ? 1.0 : 0.0) * (alpha_s + alpha_b < 1.0 ? 1.0 : 0.0) *
         (slip >= 0.0 ? 1.0 : 0.0) * (slip < 1.0e300 ? 1.0 : 0.0);
}

/// Index of the first bad cell in [0, n) or n when all are valid.
[[gnu::always_inline]] inline std::size_t first_bad_cell(std::size_t n, const double* alpha_s, const double* alpha_b, const double* slip) {
  double n_ok = 0.0;  // a count of 0/1 values: exact in any summation order
#pragma omp simd reduction(+ : n_ok)
  for (std::size_t i = 0; i < n; ++i) n_ok += cell_ok(alpha_s[i], alpha_b[i], slip[i]);
  if (n_ok == static_cast<double>(n)) return n;
  for (std::size_t i = 0; i < n; ++i)
    if (cell_ok(alpha_s[i], alpha_b[i], slip[i]) == 0.0) return i;
  return n;
}

}  // namespace ssdrag::detail
