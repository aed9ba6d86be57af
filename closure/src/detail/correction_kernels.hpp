#pragma once
// Batched kernels of the correction forms (formulas in ssdrag/correction_forms.hpp). Per-cell functors over
// fast_exp/fast_log, inlined both into the forms' value_n loops and into the fused block loop of
// corrected_coefficient_n (so both give the same bits), compiled for several x86-64 levels
// (SSDRAG_MULTIVERSION), no allocation.
#include <cstddef>
#include <span>

#include "detail/fast_math.hpp"
#include "ssdrag/correction_forms.hpp"

namespace ssdrag {
class CorrectionForm;
}

namespace ssdrag::detail {

/// omega = theta_0.
struct ConstantOmega {
  double w;
  [[gnu::always_inline]] double operator()(double, double) const { return w; }
};

/// omega = [w_inf + dw P(D)] R (max(a, floor)/alpha_ref)^(-b), P = exp(-(D - 1)/shape) when `Exponential`,
/// else D^(-shape); dw = w_1 - w_inf, R = (r / r_ref)^a_ratio precomputed.
template <bool Exponential>
struct PlateauOmega {
  double w_inf, dw, shape, inv_shape, R, b_alpha;
  [[gnu::always_inline]] double operator()(double D, double alpha_s) const {
    constexpr double floor = forms::alpha_floor, inv_ref = 1.0 / forms::alpha_ref;
    const double a = alpha_s > floor ? alpha_s : floor;
    const double P = Exponential ? fast_exp((1.0 - D) * inv_shape) : fast_exp(-shape * fast_log(D));
    return (w_inf + dw * P) * R * fast_exp(-b_alpha * fast_log(a * inv_ref));
  }
};

/// omega = 1 - (1 - E) / (1 + t) = (t + E) / (1 + t), E = exp(-(D - 1)/lambda),
/// t = exp(-(z0 + b ln(max(a, floor)/alpha_ref))): two positive terms, no cancellation where omega -> 0.
struct FilteredOmega {
  double z0, inv_lambda, b_alpha;
  [[gnu::always_inline]] double operator()(double D, double alpha_s) const {
    constexpr double floor = forms::alpha_floor, inv_ref = 1.0 / forms::alpha_ref;
    const double a = alpha_s > floor ? alpha_s : floor;
    const double E = fast_exp((1.0 - D) * inv_lambda);
    const double t = fast_exp(-(z0 + b_alpha * fast_log(a * inv_ref)));
    return (t + E) / (1.0 + t);
  }
};

/// omega = L_1 P + L_inf (1 - P), P = exp(-(D - 1)/lambda), L_k = W_k exp(-(b_k + c_k l) l) with
/// l = ln(max(a, floor)/alpha_ref) and, for one r, W_k = omega_k (r / r_ref)^a_k and b_k precomputed
/// (exp_blend: b_k as fitted, c_1 = c_inf = c_alpha; exp_blend_coupled: b_k + e ln(r / r_ref)).
struct BlendOmega {
  double W1, Winf, inv_lambda, b1, binf, c1, cinf;
  [[gnu::always_inline]] double operator()(double D, double alpha_s) const {
    constexpr double floor = forms::alpha_floor, inv_ref = 1.0 / forms::alpha_ref;
    const double a = alpha_s > floor ? alpha_s : floor;
    const double l = fast_log(a * inv_ref);
    const double P = fast_exp((1.0 - D) * inv_lambda);
    const double L1 = W1 * fast_exp(-(b1 + c1 * l) * l);
    const double Linf = Winf * fast_exp(-(binf + cinf * l) * l);
    return L1 * P + Linf * (1.0 - P);
  }
};

/// A built-in form's kernel with its constants for one (theta, r), or `generic` for any other form
/// (evaluated through CorrectionForm::value_n).
struct FormKernel {
  enum class Kind { generic, constant, exp_plateau, power_plateau, filtered, exp_blend } kind = Kind::generic;
  ConstantOmega constant{};
  PlateauOmega<true> exp_plateau{};
  PlateauOmega<false> power_plateau{};
  FilteredOmega filtered{};
  BlendOmega exp_blend{};  // also exp_blend_coupled: the same functor
};

/// The kernel of `form` at parameters theta and size ratio r (implemented next to the forms).
FormKernel form_kernel(const CorrectionForm& form, std::span<const double> theta, double ratio);

PlateauOmega<true> exp_plateau_kernel(std::span<const double> theta, double ratio);
PlateauOmega<false> power_plateau_kernel(std::span<const double> theta, double ratio);
FilteredOmega filtered_kernel(std::span<const double> theta, double ratio);
BlendOmega exp_blend_kernel(std::span<const double> theta, double ratio);
BlendOmega exp_blend_coupled_kernel(std::span<const double> theta, double ratio);

/// omega[i] = kernel(delta_star[i], alpha_s[i]) for the built-in forms.
void omega_n(const PlateauOmega<true>& w, std::size_t n, const double* delta_star, const double* alpha_s,
             double* omega);
void omega_n(const PlateauOmega<false>& w, std::size_t n, const double* delta_star, const double* alpha_s,
             double* omega);
void omega_n(const FilteredOmega& w, std::size_t n, const double* delta_star, const double* alpha_s, double* omega);
void omega_n(const BlendOmega& w, std::size_t n, const double* delta_star, const double* alpha_s, double* omega);

}  // namespace ssdrag::detail
