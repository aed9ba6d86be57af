#include "ssdrag/syamlal.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>
#include <sstream>

#include "detail/syamlal_kernel.hpp"
#include "ssdrag/error.hpp"

namespace ssdrag {

double syamlal_prefactor(const Mixture& mix) {
  validate(mix);
  constexpr double pi = std::numbers::pi;
  const double d_sum = mix.d_s_m + mix.d_b_m;
  const double ds3 = mix.d_s_m * mix.d_s_m * mix.d_s_m, db3 = mix.d_b_m * mix.d_b_m * mix.d_b_m;
  // eq. (10) without alpha_s alpha_b g0 |u_b - u_s|
  return 3.0 * (1.0 + mix.restitution) * (pi / 2.0 + mix.friction * pi * pi / 8.0) * mix.rho_s_kg_m3 *
         mix.rho_b_kg_m3 * d_sum * d_sum / (2.0 * pi * (mix.rho_s_kg_m3 * ds3 + mix.rho_b_kg_m3 * db3));
}

namespace detail {
MixtureConstants mixture_constants(const Mixture& mix) {
  return {syamlal_prefactor(mix), 1.0 / mix.d_s_m, 1.0 / mix.d_b_m, mix.d_s_m * mix.d_b_m / (mix.d_s_m + mix.d_b_m),
          mix.max_packing};
}
}  // namespace detail

namespace {

/// `index` empty for a single-point call, whose message then names no cell.
void check_cell(double alpha_s, double alpha_b, double slip_m_s, std::optional<std::size_t> index) {
  // The checks first: callers run this on every cell, the message only on a bad one.
  if (alpha_s >= 0.0 && alpha_s < 1.0 && alpha_b >= 0.0 && alpha_b < 1.0 && alpha_s + alpha_b < 1.0 &&
      slip_m_s >= 0.0 && slip_m_s < 1.0e300)
    return;
  std::ostringstream msg;
  msg.precision(15);
  if (index) msg << "cell " << *index << ": ";
  if (!(alpha_s >= 0.0 && alpha_s < 1.0)) {
    msg << "alpha_s = " << alpha_s << " is out of range; allowed: [0, 1)";
  } else if (!(alpha_b >= 0.0 && alpha_b < 1.0)) {
    msg << "alpha_b = " << alpha_b << " is out of range; allowed: [0, 1)";
  } else if (!(alpha_s + alpha_b < 1.0)) {
    msg << "alpha_s + alpha_b = " << alpha_s + alpha_b << " leaves no void; allowed: alpha_s + alpha_b < 1";
  } else {
    msg << "slip |u_b - u_s| = " << slip_m_s << " m/s is out of range; allowed: finite, >= 0";
  }
  throw InvalidArgument(msg.str());
}

}  // namespace

void validate_cell(double alpha_s, double alpha_b, double slip_m_s, std::size_t index) {
  check_cell(alpha_s, alpha_b, slip_m_s, index);
}

void validate_cell(double alpha_s, double alpha_b, double slip_m_s) {
  check_cell(alpha_s, alpha_b, slip_m_s, std::nullopt);
}

double g0(const Mixture& mix, double alpha_s, double alpha_b) {
  validate(mix);
  validate_cell(alpha_s, alpha_b, 0.0);
  return g0_unchecked(mix.rdf, alpha_s, alpha_b, mix.d_s_m, mix.d_b_m, mix.max_packing);
}

double syamlal_coefficient(const Mixture& mix, double alpha_s, double alpha_b, double slip_m_s) {
  // Checked here first, in the batched call's order, so that a bad input is not reported as "cell 0" (~6 ns
  // of ~25 per call, measured). Not instead by catching the batched call's error and checking again: GCC 12
  // takes a target_clones function called in its own translation unit for nothrow and drops the handler
  // (no landing pad in the assembly; the "cell 0" message went through).
  validate(mix);
  validate_cell(alpha_s, alpha_b, slip_m_s);
  double K = 0.0;
  syamlal_coefficient_n(mix, 1, &alpha_s, &alpha_b, &slip_m_s, &K);
  return K;
}

SSDRAG_MULTIVERSION void syamlal_coefficient_n(const Mixture& mix, std::size_t n, const double* alpha_s, const double* alpha_b,
                           const double* slip_m_s, double* K) {
  const detail::MixtureConstants m = detail::mixture_constants(mix);
  if (n > 0 && (alpha_s == nullptr || alpha_b == nullptr || slip_m_s == nullptr || K == nullptr)) {
    throw InvalidArgument("syamlal_coefficient_n: null array pointer with n > 0");
  }
  // One loop per block validates and evaluates straight from the input stream into an L1 scratch block, which
  // reaches K only once the block is known to be valid (a failing call leaves the failing block's K untouched).
  alignas(64) double k_block[detail::kBlock];
  for (std::size_t start = 0; start < n; start += detail::kBlock) {
    const std::size_t len = std::min(detail::kBlock, n - start);
    const double n_bad =
        detail::syamlal_block_checked(mix.rdf, m, len, alpha_s + start, alpha_b + start, slip_m_s + start, k_block);
    if (n_bad != 0.0) {
      const std::size_t bad = detail::first_bad_cell(len, alpha_s + start, alpha_b + start, slip_m_s + start);
      validate_cell(alpha_s[start + bad], alpha_b[start + bad], slip_m_s[start + bad], start + bad);
    }
    double* __restrict k_out = K + start;
    for (std::size_t i = 0; i < len; ++i) k_out[i] = k_block[i];
  }
}

}  // namespace ssdrag
