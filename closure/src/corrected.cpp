// Pre-register-allocation instruction scheduling (off by default on x86): it interleaves the independent
// exp/log chains of the batched kernels (2 exp + 1 log per cell), ~15-20 % faster for the transcendental
// forms with AVX-512; it reorders instructions only, never the arithmetic, so the bits do not change.
#pragma GCC optimize("schedule-insns")
#include "ssdrag/corrected.hpp"

#include <algorithm>
#include <optional>
#include <sstream>

#include "detail/cell_checks.hpp"
#include "detail/corrected_fields_int.hpp"
#include "detail/correction_kernels.hpp"
#include "detail/syamlal_kernel.hpp"
#include "ssdrag/error.hpp"
#include "ssdrag/syamlal.hpp"

namespace ssdrag {
namespace detail {

void reject_delta(double delta_m, std::optional<std::size_t> index) {
  std::ostringstream msg;
  msg.precision(15);
  if (index) msg << "cell " << *index << ": ";
  msg << "delta = " << delta_m << " m is out of range; allowed: finite, > 0";
  throw InvalidArgument(msg.str());
}

double correction_ratio(const Mixture& mix) {
  const double ratio = mix.ratio();
  if (!(ratio >= 1.0)) {
    std::ostringstream msg;
    msg << "mixture: d_b / d_s = " << ratio << " < 1; phase b must be the bigger particles for the correction";
    throw InvalidArgument(msg.str());
  }
  return ratio;
}

}  // namespace detail

namespace {

/// `index` empty for a single-point call: the message names no cell.
[[noreturn]] void reject_outside(const CorrectionModel& model, std::optional<std::size_t> index, double delta_star,
                                 double ratio, double alpha_s) {
  std::ostringstream msg;
  if (index) msg << "cell " << *index << ": ";
  msg << "correction model '" << model.form().name() << "' (strict): point outside its validity box: "
      << model.validity().outside({delta_star, ratio, alpha_s});
  throw OutOfValidity(msg.str());
}

}  // namespace

double corrected_coefficient(const CorrectionModel& model, const Mixture& mix, double alpha_s, double alpha_b,
                             double slip_m_s, double delta_m, bool* clamped) {
  // The batched call's checks, in its order, first: its messages would name "cell 0".
  validate(mix);
  const double ratio = detail::correction_ratio(mix);
  validate_cell(alpha_s, alpha_b, slip_m_s);
  if (!(delta_m > 0.0 && delta_m < 1.0e300)) detail::reject_delta(delta_m, std::nullopt);
  if (model.policy() == ValidityPolicy::strict && alpha_s > 0.0 && alpha_b > 0.0 && slip_m_s > 0.0) {
    const double d = delta_m * (1.0 / (mix.d_s_m + mix.d_b_m));  // as the batched kernel forms Delta*
    bool moved = false;
    (void)model.validity().clamp({d, ratio, alpha_s}, &moved);
    if (moved) reject_outside(model, std::nullopt, d, ratio, alpha_s);
  }
  double K = 0.0;
  const std::size_t n_clamped = corrected_coefficient_n(model, mix, 1, &alpha_s, &alpha_b, &slip_m_s, &delta_m, &K);
  if (clamped != nullptr) *clamped = n_clamped > 0;
  return K;
}

namespace {

/// What the fused block loop needs besides the mixture: 1/(d_s + d_b) and the validity box.
struct BoxConstants {
  double inv_d_sum, ds_lo, ds_hi, as_lo, as_hi;
  bool ratio_moved;
};

/// Counts of one block (0/1 sums: exact in any order).
struct BlockCounts {
  double bad = 0.0, clamped = 0.0;
};

/// omega read from an array computed beforehand (forms other than the built-in ones).
struct ArrayOmega {
  const double* omega;
};

template <class Omega>
[[gnu::always_inline]] inline double omega_at(const Omega& w, std::size_t, double delta_star, double alpha_s) {
  return w(delta_star, alpha_s);
}
[[gnu::always_inline]] inline double omega_at(const ArrayOmega& w, std::size_t i, double, double) { return w.omega[i]; }

/// One pass over a block of cells, straight from the caller's arrays: validate (count the bad cells), form
/// Delta* = Delta / (d_s + d_b), clamp into the box (count the clamped active cells), omega, g0 and
/// K_cg = omega K_sb into `out`. A cell with K = 0 (alpha_s, alpha_b or slip 0) never counts as clamped.
/// `out` is the caller's scratch: the block reaches K only once it is known to be valid. One loop, so the
/// loads of the input stream overlap the arithmetic of the cells before them. With kFields the factor applied
/// (1 where K = 0) and the clamp flag (0 / 1) of each cell go to the scratch `om` and `fl` too; without, the
/// loop is the one it always was (with them the default model is ~3 % slower in cache and ~16 % out of it:
/// 9 more bytes written per cell, bench_closure's BM_CorrectedFields).
template <bool kFields, class Omega, RadialDistribution R>
[[gnu::always_inline]] inline BlockCounts fused_block(const Omega& omega_of, const detail::MixtureConstants& m,
                                                      const BoxConstants& c, std::size_t len,
                                                      const double* __restrict as, const double* __restrict ab,
                                                      const double* __restrict sl, const double* __restrict dl,
                                                      double* __restrict out, double* __restrict om,
                                                      double* __restrict fl) {
  double n_bad = 0.0, n_clamped = 0.0;
  const bool ratio_moved = c.ratio_moved;
#pragma omp simd reduction(+ : n_bad, n_clamped)
  for (std::size_t i = 0; i < len; ++i) {
    const double a = as[i], b = ab[i], u = sl[i], dd = dl[i];
    const bool ok = (a >= 0.0) & (b >= 0.0) & (a + b < 1.0) & (u >= 0.0) & (u < 1.0e300) & (dd > 0.0) &
                    (dd < 1.0e300);
    const double d = dd * c.inv_d_sum;
    const double d1 = d > c.ds_lo ? d : c.ds_lo;
    const double dc = d1 < c.ds_hi ? d1 : c.ds_hi;
    const double a1 = a > c.as_lo ? a : c.as_lo;
    const double ac = a1 < c.as_hi ? a1 : c.as_hi;
    const bool active = (a > 0.0) & (b > 0.0) & (u > 0.0);
    const bool moved = (dc != d) | (ac != a) | ratio_moved;
    n_bad += ok ? 0.0 : 1.0;
    n_clamped += (active & moved) ? 1.0 : 0.0;
    const double w = omega_at(omega_of, i, dc, ac);
    const double g0 = detail::g0_kernel<R>(a, b, m.inv_d_s, m.inv_d_b, m.d_sb, m.max_packing);
    const double k = w * (m.prefactor * a * b * g0 * u);  // K_cg = omega K_sb, eq. (10)
    out[i] = active ? k : 0.0;
    if constexpr (kFields) {
      om[i] = active ? w : 1.0;
      fl[i] = (active & moved) ? 1.0 : 0.0;
    }
  }
  return {n_bad, n_clamped};
}

template <bool kFields, class Omega>
[[gnu::always_inline]] inline BlockCounts fused_block(RadialDistribution rdf, const Omega& w,
                                                      const detail::MixtureConstants& m, const BoxConstants& c,
                                                      std::size_t len, const double* as, const double* ab,
                                                      const double* sl, const double* dl, double* out, double* om,
                                                      double* fl) {
  switch (rdf) {
    case RadialDistribution::mansoori:
      return fused_block<kFields, Omega, RadialDistribution::mansoori>(w, m, c, len, as, ab, sl, dl, out, om, fl);
    case RadialDistribution::carnahan_starling:
      return fused_block<kFields, Omega, RadialDistribution::carnahan_starling>(w, m, c, len, as, ab, sl, dl, out,
                                                                                om, fl);
    case RadialDistribution::lebowitz:
    default:
      return fused_block<kFields, Omega, RadialDistribution::lebowitz>(w, m, c, len, as, ab, sl, dl, out, om, fl);
  }
}

/// The block scratch of corrected_n (on the caller's stack: no allocation, thread-safe).
struct BlockScratch {
  alignas(64) double k[detail::kBlock];
  alignas(64) double dstar[detail::kBlock];  // generic forms only
  alignas(64) double as_c[detail::kBlock];   // generic forms only
  alignas(64) double omega[detail::kBlock];  // generic forms only
  alignas(64) double field_omega[detail::kBlock];
  alignas(64) double field_clamped[detail::kBlock];
};

/// One block through the model's kernel (the form dispatch): K and, with kFields, the fields into the scratch.
template <bool kFields>
[[gnu::always_inline]] inline BlockCounts evaluate_block(const CorrectionModel& model, const detail::FormKernel& kernel,
                                                         RadialDistribution rdf, const detail::MixtureConstants& m,
                                                         const BoxConstants& c, double ratio_c, std::size_t len,
                                                         const double* as, const double* ab, const double* sl,
                                                         const double* dl, BlockScratch& s) {
  double* om = s.field_omega;
  double* fl = s.field_clamped;
  switch (kernel.kind) {
    case detail::FormKernel::Kind::constant:
      return fused_block<kFields>(rdf, kernel.constant, m, c, len, as, ab, sl, dl, s.k, om, fl);
    case detail::FormKernel::Kind::exp_plateau:
      return fused_block<kFields>(rdf, kernel.exp_plateau, m, c, len, as, ab, sl, dl, s.k, om, fl);
    case detail::FormKernel::Kind::power_plateau:
      return fused_block<kFields>(rdf, kernel.power_plateau, m, c, len, as, ab, sl, dl, s.k, om, fl);
    case detail::FormKernel::Kind::filtered:
      return fused_block<kFields>(rdf, kernel.filtered, m, c, len, as, ab, sl, dl, s.k, om, fl);
    case detail::FormKernel::Kind::exp_blend:
      return fused_block<kFields>(rdf, kernel.exp_blend, m, c, len, as, ab, sl, dl, s.k, om, fl);
    case detail::FormKernel::Kind::generic:
    default: {
      // A form without a built-in kernel: clamp, the form's own value_n, then the same fused loop with
      // omega from the array (its clamp is a no-op on these points, its counts are the same).
      for (std::size_t i = 0; i < len; ++i) {
        const double d = dl[i] * c.inv_d_sum;
        const double d1 = d > c.ds_lo ? d : c.ds_lo;
        s.dstar[i] = d1 < c.ds_hi ? d1 : c.ds_hi;
        const double a1 = as[i] > c.as_lo ? as[i] : c.as_lo;
        s.as_c[i] = a1 < c.as_hi ? a1 : c.as_hi;
      }
      model.form().value_n(model.parameters(), ratio_c, len, s.dstar, s.as_c, s.omega);
      return fused_block<kFields>(rdf, ArrayOmega{s.omega}, m, c, len, as, ab, sl, dl, s.k, om, fl);
    }
  }
}

/// corrected_coefficient_n with its optional per-cell fields (kFields; the clamp flags as bytes for C++, ints
/// for C), inlined into one multiversioned function per kFields: the plain call's code stays what it was.
template <bool kFields>
[[gnu::always_inline]] inline std::size_t corrected_n(const CorrectionModel& model, const Mixture& mix, std::size_t n,
                                                      const double* alpha_s, const double* alpha_b,
                                                      const double* slip_m_s, const double* delta_m, double* K,
                                                      double* field_omega, std::uint8_t* clamped_u8,
                                                      int* clamped_int) {
  const detail::MixtureConstants m = detail::mixture_constants(mix);  // validates the mixture
  if (n > 0 && (alpha_s == nullptr || alpha_b == nullptr || slip_m_s == nullptr || delta_m == nullptr || K == nullptr)) {
    throw InvalidArgument("corrected_coefficient_n: null array pointer with n > 0");
  }
  const ValidityBox& box = model.validity();
  const bool strict = model.policy() == ValidityPolicy::strict;
  const double ratio = detail::correction_ratio(mix);
  const double ratio_c = std::clamp(ratio, box.ratio[0], box.ratio[1]);
  const double inv_d_sum = 1.0 / (mix.d_s_m + mix.d_b_m);
  const BoxConstants c{inv_d_sum, box.delta_star[0], box.delta_star[1], box.alpha_s[0], box.alpha_s[1],
                       ratio_c != ratio};
  const detail::FormKernel kernel = detail::form_kernel(model.form(), model.parameters(), ratio_c);

  BlockScratch s;
  std::size_t clamped_total = 0;
  for (std::size_t start = 0; start < n; start += detail::kBlock) {
    const std::size_t len = std::min(detail::kBlock, n - start);
    const double* as = alpha_s + start;
    const double* ab = alpha_b + start;
    const double* sl = slip_m_s + start;
    const double* dl = delta_m + start;

    const BlockCounts counts = evaluate_block<kFields>(model, kernel, mix.rdf, m, c, ratio_c, len, as, ab, sl, dl, s);
    if (counts.bad != 0.0) {
      for (std::size_t i = 0; i < len; ++i) {
        validate_cell(as[i], ab[i], sl[i], start + i);
        if (!(dl[i] > 0.0 && dl[i] < 1.0e300)) detail::reject_delta(dl[i], start + i);
      }
    }
    const auto clamped = static_cast<std::size_t>(counts.clamped);
    if (strict && clamped > 0) {
      for (std::size_t i = 0; i < len; ++i) {
        const bool active = as[i] > 0.0 && ab[i] > 0.0 && sl[i] > 0.0;
        const double d = dl[i] * inv_d_sum;
        if (active && (d < c.ds_lo || d > c.ds_hi || as[i] < c.as_lo || as[i] > c.as_hi || c.ratio_moved))
          reject_outside(model, start + i, d, ratio, as[i]);
      }
    }
    clamped_total += clamped;
    double* __restrict k_out = K + start;
    for (std::size_t i = 0; i < len; ++i) k_out[i] = s.k[i];
    if constexpr (kFields) {
      if (field_omega != nullptr) std::copy_n(s.field_omega, len, field_omega + start);
      if (clamped_u8 != nullptr)
        for (std::size_t i = 0; i < len; ++i) clamped_u8[start + i] = s.field_clamped[i] != 0.0 ? 1 : 0;
      if (clamped_int != nullptr)
        for (std::size_t i = 0; i < len; ++i) clamped_int[start + i] = s.field_clamped[i] != 0.0 ? 1 : 0;
    }
  }
  return clamped_total;
}

SSDRAG_MULTIVERSION std::size_t corrected_plain(const CorrectionModel& model, const Mixture& mix, std::size_t n,
                                                const double* alpha_s, const double* alpha_b, const double* slip_m_s,
                                                const double* delta_m, double* K) {
  return corrected_n<false>(model, mix, n, alpha_s, alpha_b, slip_m_s, delta_m, K, nullptr, nullptr, nullptr);
}

SSDRAG_MULTIVERSION std::size_t corrected_with_fields(const CorrectionModel& model, const Mixture& mix, std::size_t n,
                                                      const double* alpha_s, const double* alpha_b,
                                                      const double* slip_m_s, const double* delta_m, double* K,
                                                      double* field_omega, std::uint8_t* clamped_u8,
                                                      int* clamped_int) {
  return corrected_n<true>(model, mix, n, alpha_s, alpha_b, slip_m_s, delta_m, K, field_omega, clamped_u8,
                           clamped_int);
}

}  // namespace

std::size_t corrected_coefficient_n(const CorrectionModel& model, const Mixture& mix, std::size_t n,
                                    const double* alpha_s, const double* alpha_b, const double* slip_m_s,
                                    const double* delta_m, double* K) {
  return corrected_plain(model, mix, n, alpha_s, alpha_b, slip_m_s, delta_m, K);
}

std::size_t corrected_coefficient_n(const CorrectionModel& model, const Mixture& mix, std::size_t n,
                                    const double* alpha_s, const double* alpha_b, const double* slip_m_s,
                                    const double* delta_m, double* K, const CellFields& fields) {
  return corrected_with_fields(model, mix, n, alpha_s, alpha_b, slip_m_s, delta_m, K, fields.omega, fields.clamped,
                               nullptr);
}

std::size_t detail::corrected_coefficient_n(const CorrectionModel& model, const Mixture& mix, std::size_t n,
                                            const double* alpha_s, const double* alpha_b, const double* slip_m_s,
                                            const double* delta_m, double* K, double* omega, int* clamped) {
  return corrected_with_fields(model, mix, n, alpha_s, alpha_b, slip_m_s, delta_m, K, omega, nullptr, clamped);
}

}  // namespace ssdrag
