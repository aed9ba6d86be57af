#include "calibrate/nested_forms.hpp"

#include <string_view>

#include "ssdrag/correction_registry.hpp"

namespace ssdrag::calibrate {
namespace {

/// One inclusion: `outer` at embed(theta of `inner`) is `inner` (the formulas in correction_forms.hpp).
struct Inclusion {
  std::string_view inner, outer;
  std::vector<double> (*embed)(std::span<const double> t, std::span<const double> outer_guess);
};

std::vector<double> constant_in_plateau(std::span<const double> t, std::span<const double> guess) {
  return {t[0], t[0], guess[2], 0.0, 0.0};  // omega_1 = omega_inf: the approach shape is irrelevant
}
std::vector<double> plateau_in_blend(std::span<const double> t, std::span<const double>) {
  return {t[0], t[1], t[2], t[3], t[3], t[4], t[4], 0.0};
}
std::vector<double> blend_in_coupled(std::span<const double> t, std::span<const double>) {
  return {t[0], t[1], t[2], t[3], t[4], t[5], t[6], t[7], t[7], 0.0};
}

constexpr Inclusion inclusions[] = {
    {"constant", "exp_plateau", constant_in_plateau},
    {"constant", "power_plateau", constant_in_plateau},
    {"exp_plateau", "exp_blend", plateau_in_blend},
    {"exp_blend", "exp_blend_coupled", blend_in_coupled},
};

}  // namespace

std::optional<std::vector<double>> embed_parameters(const CorrectionForm& from, std::span<const double> theta_from,
                                                    const CorrectionForm& into) {
  if (from.name() == into.name()) return std::nullopt;
  // Depth first along the inclusions: every route between two forms gives the same function.
  for (const Inclusion& inc : inclusions) {
    if (inc.inner != from.name()) continue;
    const CorrectionForm& outer = correction_form(inc.outer);
    std::vector<double> theta = inc.embed(theta_from, outer.initial_guess());
    if (outer.name() == into.name()) return theta;
    if (auto further = embed_parameters(outer, theta, into)) return further;
  }
  return std::nullopt;
}

}  // namespace ssdrag::calibrate
