#include "ssdrag/corrected.hpp"

#include <algorithm>
#include <sstream>

#include "detail/syamlal_kernel.hpp"
#include "ssdrag/error.hpp"
#include "ssdrag/syamlal.hpp"

namespace ssdrag {
namespace {

[[noreturn]] void reject_delta(double delta_m, std::size_t index) {
  std::ostringstream msg;
  msg.precision(15);
  msg << "cell " << index << ": delta = " << delta_m << " m is out of range; allowed: finite, > 0";
  throw InvalidArgument(msg.str());
}

[[noreturn]] void reject_outside(const CorrectionModel& model, std::size_t index, double delta_star, double ratio,
                                 double alpha_s) {
  const ValidityBox& b = model.validity();
  std::ostringstream msg;
  msg.precision(15);
  msg << "cell " << index << ": correction model '" << model.form().name()
      << "' (strict): point outside its validity box: delta_star = " << delta_star << " (box [" << b.delta_star[0]
      << ", " << b.delta_star[1] << "]), ratio = " << ratio << " (box [" << b.ratio[0] << ", " << b.ratio[1]
      << "]), alpha_s = " << alpha_s << " (box [" << b.alpha_s[0] << ", " << b.alpha_s[1] << "])";
  throw OutOfValidity(msg.str());
}

}  // namespace

double corrected_coefficient(const CorrectionModel& model, const Mixture& mix, double alpha_s, double alpha_b,
                             double slip_m_s, double delta_m, bool* clamped) {
  double K = 0.0;
  const std::size_t n_clamped = corrected_coefficient_n(model, mix, 1, &alpha_s, &alpha_b, &slip_m_s, &delta_m, &K);
  if (clamped != nullptr) *clamped = n_clamped > 0;
  return K;
}

SSDRAG_MULTIVERSION std::size_t corrected_coefficient_n(const CorrectionModel& model, const Mixture& mix, std::size_t n,
                                    const double* alpha_s, const double* alpha_b, const double* slip_m_s,
                                    const double* delta_m, double* K) {
  const detail::MixtureConstants m = detail::mixture_constants(mix);  // validates the mixture
  if (n > 0 && (alpha_s == nullptr || alpha_b == nullptr || slip_m_s == nullptr || delta_m == nullptr || K == nullptr)) {
    throw InvalidArgument("corrected_coefficient_n: null array pointer with n > 0");
  }
  const ValidityBox& box = model.validity();
  const bool strict = model.policy() == ValidityPolicy::strict;
  const double ratio = mix.ratio();
  if (!(ratio >= 1.0)) {
    std::ostringstream msg;
    msg << "mixture: d_b / d_s = " << ratio << " < 1; phase b must be the bigger particles for the correction";
    throw InvalidArgument(msg.str());
  }
  const double ratio_c = std::clamp(ratio, box.ratio[0], box.ratio[1]);
  const bool ratio_moved = ratio_c != ratio;
  const double inv_d_sum = 1.0 / (mix.d_s_m + mix.d_b_m);
  const double ds_lo = box.delta_star[0], ds_hi = box.delta_star[1];
  const double as_lo = box.alpha_s[0], as_hi = box.alpha_s[1];

  // Per-block scratch on the stack: no allocation, thread-safe.
  alignas(64) double dstar[detail::kBlock];
  alignas(64) double as_c[detail::kBlock];
  alignas(64) double omega[detail::kBlock];
  std::size_t clamped_total = 0;
  for (std::size_t start = 0; start < n; start += detail::kBlock) {
    const std::size_t len = std::min(detail::kBlock, n - start);
    const double* as = alpha_s + start;
    const double* ab = alpha_b + start;
    const double* sl = slip_m_s + start;
    const double* dl = delta_m + start;

    // One fused pass: validate, form Delta* = Delta / (d_s + d_b), clamp into the box. A cell with K = 0
    // evaluates no omega, so it never counts as clamped. Flags are 0.0/1.0 doubles and the counts are sums
    // of them (exact in any order, so the simd reduction may reorder them): GCC vectorises this form, not
    // the bool one.
    double n_bad = 0.0, n_clamped = 0.0;
    const double ratio_moved_d = ratio_moved ? 1.0 : 0.0;
#pragma omp simd reduction(+ : n_bad, n_clamped)
    for (std::size_t i = 0; i < len; ++i) {
      const double a = as[i], b = ab[i], u = sl[i], dd = dl[i];
      const double ok = (a >= 0.0 ? 1.0 : 0.0) * (b >= 0.0 ? 1.0 : 0.0) * (a + b < 1.0 ? 1.0 : 0.0) *
                        (u >= 0.0 ? 1.0 : 0.0) * (u < 1.0e300 ? 1.0 : 0.0) * (dd > 0.0 ? 1.0 : 0.0) *
                        (dd < 1.0e300 ? 1.0 : 0.0);
      const double d = dd * inv_d_sum;
      const double dc = d < ds_lo ? ds_lo : (d > ds_hi ? ds_hi : d);
      const double ac = a < as_lo ? as_lo : (a > as_hi ? as_hi : a);
      const double active = (a > 0.0 ? 1.0 : 0.0) * (b > 0.0 ? 1.0 : 0.0) * (u > 0.0 ? 1.0 : 0.0);
      const double moved = (dc != d ? 1.0 : 0.0) + (ac != a ? 1.0 : 0.0) + ratio_moved_d;
      n_bad += 1.0 - ok;
      n_clamped += active * (moved > 0.0 ? 1.0 : 0.0);
      dstar[i] = dc;
      as_c[i] = ac;
    }
    const bool all_ok = n_bad == 0.0;
    const auto clamped = static_cast<std::size_t>(n_clamped);
    if (!all_ok) {
      for (std::size_t i = 0; i < len; ++i) {
        validate_cell(as[i], ab[i], sl[i], start + i);
        if (!(dl[i] > 0.0 && dl[i] < 1.0e300)) reject_delta(dl[i], start + i);
      }
    }
    if (strict && clamped > 0) {
      for (std::size_t i = 0; i < len; ++i) {
        const bool active = as[i] > 0.0 && ab[i] > 0.0 && sl[i] > 0.0;
        if (active && (dstar[i] != dl[i] * inv_d_sum || as_c[i] != as[i] || ratio_moved))
          reject_outside(model, start + i, dl[i] * inv_d_sum, ratio, as[i]);
      }
    }
    clamped_total += clamped;

    model.form().value_n(model.parameters(), ratio_c, len, dstar, as_c, omega);
    detail::corrected_block(mix.rdf, m, len, as, ab, sl, omega, K + start);  // K_cg = omega K_sb
  }
  return clamped_total;
}

}  // namespace ssdrag
