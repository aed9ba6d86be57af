#pragma once
// Batched kernels of the correction forms (formulas in ssdrag/correction_forms.hpp). Plain loops over
// fast_exp/fast_log, compiled for several x86-64 levels (SSDRAG_MULTIVERSION), no allocation.
#include <cstddef>

namespace ssdrag::detail {

/// omega = [w_inf + (w_1 - w_inf) P(D)] R (max(a, floor)/alpha_ref)^(-b), P = exp(-(D - 1)/shape) when
/// `exponential`, else D^(-shape); R = (r / r_ref)^a_ratio precomputed by the caller.
void plateau_n(bool exponential, double w_1, double w_inf, double shape, double R, double b_alpha, std::size_t n,
               const double* delta_star, const double* alpha_s, double* omega);

/// omega = 1 - (1 - exp(-(D - 1)/lambda)) / (1 + exp(-(z0 + b ln(max(a, floor)/alpha_ref)))).
void filtered_n(double z0, double lambda, double b_alpha, std::size_t n, const double* delta_star,
                const double* alpha_s, double* omega);

}  // namespace ssdrag::detail
