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

std::size_t corrected_coefficient_n(const CorrectionModel& model, const Mixture& mix, std::size_t n,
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
    double* Kb = K + start;

    const std::size_t bad = detail::first_bad_cell(len, as, ab, sl);
    if (bad < len) validate_cell(as[bad], ab[bad], sl[bad], start + bad);
    bool delta_ok = true;
    for (std::size_t i = 0; i < len; ++i) delta_ok &= dl[i] > 0.0 && dl[i] < 1.0e300;
    if (!delta_ok) {
      for (std::size_t i = 0; i < len; ++i)
        if (!(dl[i] > 0.0 && dl[i] < 1.0e300)) reject_delta(dl[i], start + i);
    }

    // Delta* = Delta / (d_s + d_b), clamped into the box; a cell with K = 0 does not count as clamped.
    std::size_t clamped = 0;
    for (std::size_t i = 0; i < len; ++i) {
      const double d = dl[i] * inv_d_sum;
      const double dc = std::clamp(d, ds_lo, ds_hi);
      const double ac = std::clamp(as[i], as_lo, as_hi);
      const bool active = as[i] > 0.0 && ab[i] > 0.0 && sl[i] > 0.0;
      const bool moved = dc != d || ac != as[i] || ratio_moved;
      clamped += static_cast<std::size_t>(active && moved);
      dstar[i] = dc;
      as_c[i] = ac;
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
    detail::syamlal_block(mix.rdf, m, len, as, ab, sl, Kb);
    for (std::size_t i = 0; i < len; ++i) {
      const bool active = as[i] > 0.0 && ab[i] > 0.0 && sl[i] > 0.0;
      Kb[i] = active ? omega[i] * Kb[i] : 0.0;  // K_cg = omega K_sb; exactly 0 for an empty or slip-free cell
    }
  }
  return clamped_total;
}

}  // namespace ssdrag
