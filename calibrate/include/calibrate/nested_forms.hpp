#pragma once
/// \file nested_forms.hpp
/// \brief Which correction forms contain which: the parameters at which a richer form is a simpler one.
///
/// exp_blend_coupled is exp_blend with c_1 = c_inf = c_alpha and e_ratio = 0; exp_blend is exp_plateau with
/// a_1 = a_inf, b_1 = b_inf, c_alpha = 0; both plateaus are `constant` with omega_1 = omega_inf, no r or
/// alpha_s dependence (correction_forms.hpp). A fit starts the richer form from the simpler one's optimum
/// (calibrate()), so it never ends with a larger chi^2 than a form it contains, whatever the optimiser does
/// from its other starts -- the AIC comparison of nested forms assumes exactly that.
#include <optional>
#include <span>
#include <vector>

#include "ssdrag/correction.hpp"

namespace ssdrag::calibrate {

/// The parameters of `into` at which it equals `from` with `theta_from` at every point (Delta*, r, alpha_s),
/// or nothing when `into` does not contain `from` (also for from == into). Parameters that the embedding leaves
/// free (lambda of a plateau made from a constant) take `into`'s initial guess. The result may lie outside
/// `into`'s bounds when `theta_from` is outside those the two share (a caller clamps, as fit_form does).
std::optional<std::vector<double>> embed_parameters(const CorrectionForm& from, std::span<const double> theta_from,
                                                    const CorrectionForm& into);

}  // namespace ssdrag::calibrate
