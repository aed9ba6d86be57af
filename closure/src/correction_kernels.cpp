#include "detail/correction_kernels.hpp"

#include "detail/fast_math.hpp"
#include "detail/syamlal_kernel.hpp"  // SSDRAG_MULTIVERSION
#include "ssdrag/correction_forms.hpp"

namespace ssdrag::detail {

SSDRAG_MULTIVERSION void plateau_n(bool exponential, double w_1, double w_inf, double shape, double R,
                                   double b_alpha, std::size_t n, const double* __restrict delta_star,
                                   const double* __restrict alpha_s, double* __restrict omega) {
  const double inv_shape = 1.0 / shape, dw = w_1 - w_inf;
  constexpr double floor = forms::alpha_floor, inv_ref = 1.0 / forms::alpha_ref;
  if (exponential) {
    for (std::size_t i = 0; i < n; ++i) {
      const double a = alpha_s[i] > floor ? alpha_s[i] : floor;
      const double P = fast_exp((1.0 - delta_star[i]) * inv_shape);
      omega[i] = (w_inf + dw * P) * R * fast_exp(-b_alpha * fast_log(a * inv_ref));
    }
  } else {
    for (std::size_t i = 0; i < n; ++i) {
      const double a = alpha_s[i] > floor ? alpha_s[i] : floor;
      const double P = fast_exp(-shape * fast_log(delta_star[i]));
      omega[i] = (w_inf + dw * P) * R * fast_exp(-b_alpha * fast_log(a * inv_ref));
    }
  }
}

SSDRAG_MULTIVERSION void filtered_n(double z0, double lambda, double b_alpha, std::size_t n,
                                    const double* __restrict delta_star, const double* __restrict alpha_s,
                                    double* __restrict omega) {
  const double inv_lambda = 1.0 / lambda;
  constexpr double floor = forms::alpha_floor, inv_ref = 1.0 / forms::alpha_ref;
  for (std::size_t i = 0; i < n; ++i) {
    const double a = alpha_s[i] > floor ? alpha_s[i] : floor;
    const double f = 1.0 - fast_exp((1.0 - delta_star[i]) * inv_lambda);
    const double h = 1.0 / (1.0 + fast_exp(-(z0 + b_alpha * fast_log(a * inv_ref))));
    omega[i] = 1.0 - f * h;
  }
}

}  // namespace ssdrag::detail
