#pragma once
/// \file correction_forms.hpp
/// \brief The registered correction forms omega(Delta*, r, alpha_s; theta) and their formulas.
///
/// Notation: D = Delta* = Delta / (d_s + d_b), r = d_b / d_s, a = max(alpha_s, alpha_floor);
/// r_ref = 10 and alpha_ref = 0.1 are fixed reference values (the middle of the paper's campaign), so the
/// parameters keep their meaning at the reference point; alpha_floor = 1e-6 keeps the power laws finite
/// for an empty cell (whose K is 0 anyway).
///
/// - `constant` (theta = [omega]):  omega = omega.
/// - `exp_plateau` (theta = [omega_1, omega_inf, lambda, a_ratio, b_alpha]):
///     omega = [omega_inf + (omega_1 - omega_inf) exp(-(D - 1) / lambda)] (r / r_ref)^a_ratio
///             (a / alpha_ref)^(-b_alpha)
///   omega_1 is omega at D = 1, omega_inf the large-cell plateau, lambda the decay length in units of
///   d_s + d_b; a_ratio > 0 makes omega grow with r, b_alpha > 0 makes it fall with alpha_s (paper Figs. 6, 10).
/// - `power_plateau` (theta = [omega_1, omega_inf, n, a_ratio, b_alpha]): as exp_plateau with the
///   exponential replaced by D^(-n), a slower, algebraic approach to the plateau.
/// - `filtered` (theta = [h_0, lambda, a_ratio, b_alpha]), the structure of the gas-solid filtered drag models
///   (Igci et al. 2008; Holloway & Sundaresan 2014): omega = 1 - f(D) h(alpha_s, r) with
///     f(D) = 1 - exp(-(D - 1) / lambda)                      (0 at D = 1, rising to 1)
///     h = 1 / (1 + exp(-z)),  z = h_0 - a_ratio ln(r / r_ref) + b_alpha ln(a / alpha_ref)
///   so 0 < omega <= 1 for D >= 1: the correction vanishes on the finest grid and saturates on coarse ones.
/// - `exp_blend` (theta = [omega_1, omega_inf, lambda, a_1, a_inf, b_1, b_inf, c_alpha]): two limits, small
///   cells and the plateau, each with its own dependence on r and alpha_s, blended by the exponential approach:
///     omega = L_1 P + L_inf (1 - P),  P = exp(-(D - 1) / lambda),
///     L_k = omega_k (r / r_ref)^a_k (a / alpha_ref)^(-b_k) exp(-c_alpha ln^2(a / alpha_ref)),  k = 1, inf.
///   exp_plateau is the case a_1 = a_inf, b_1 = b_inf, c_alpha = 0. The DEM finds the alpha_s exponent larger
///   in large cells than in small ones and steeper at high alpha_s (c_alpha > 0): data/models/README.md.
/// - `exp_blend_coupled` (theta = [omega_1, omega_inf, lambda, a_1, a_inf, b_1, b_inf, c_1, c_inf, e_ratio]):
///   exp_blend with a curvature per limit and alpha_s exponents that change with the size ratio,
///     L_k = omega_k (r / r_ref)^a_k (a / alpha_ref)^(-(b_k + e_ratio ln(r / r_ref) + c_k ln(a / alpha_ref))),
///   i.e. ln L_k is a full quadratic in (ln r, ln a) but for the ln^2 r term (three ratios cannot fix it).
///   exp_blend is the case c_1 = c_inf = c_alpha, e_ratio = 0. e_ratio > 0: the larger the ratio, the
///   steeper omega falls with alpha_s (the DEM's finding, data/models/README.md).
///
/// The power laws and plateaus are positive for D >= 1 inside the default parameter bounds; for D < 1
/// (cells finer than d_s + d_b) the forms extrapolate, and models clamp D into their validity box.
#include <memory>

#include "ssdrag/correction.hpp"

namespace ssdrag::forms {

inline constexpr double ratio_ref = 10.0;
inline constexpr double alpha_ref = 0.1;
inline constexpr double alpha_floor = 1.0e-6;

std::unique_ptr<CorrectionForm> make_constant();
std::unique_ptr<CorrectionForm> make_exp_plateau();
std::unique_ptr<CorrectionForm> make_power_plateau();
std::unique_ptr<CorrectionForm> make_filtered();
std::unique_ptr<CorrectionForm> make_exp_blend();
std::unique_ptr<CorrectionForm> make_exp_blend_coupled();

}  // namespace ssdrag::forms
