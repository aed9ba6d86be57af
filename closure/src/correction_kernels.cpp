// Pre-register-allocation instruction scheduling (off by default on x86): it interleaves the independent
// exp/log chains of the batched kernels (2 or 3 exp + 1 log per cell), ~15-20 % faster for the transcendental
// forms with AVX-512; it reorders instructions only, never the arithmetic, so the bits do not change.
#pragma GCC optimize("schedule-insns")
#include "detail/correction_kernels.hpp"

#include <cmath>

#include "detail/syamlal_kernel.hpp"  // SSDRAG_MULTIVERSION

namespace ssdrag::detail {
namespace {

template <class Omega>
inline void omega_loop(const Omega& w, std::size_t n, const double* __restrict delta_star,
                       const double* __restrict alpha_s, double* __restrict omega) {
  for (std::size_t i = 0; i < n; ++i) omega[i] = w(delta_star[i], alpha_s[i]);
}

}  // namespace

PlateauOmega<true> exp_plateau_kernel(std::span<const double> theta, double ratio) {
  return {theta[1], theta[0] - theta[1], theta[2], 1.0 / theta[2], std::pow(ratio / forms::ratio_ref, theta[3]),
          theta[4]};
}

PlateauOmega<false> power_plateau_kernel(std::span<const double> theta, double ratio) {
  return {theta[1], theta[0] - theta[1], theta[2], 1.0 / theta[2], std::pow(ratio / forms::ratio_ref, theta[3]),
          theta[4]};
}

FilteredOmega filtered_kernel(std::span<const double> theta, double ratio) {
  return {theta[0] - theta[2] * std::log(ratio / forms::ratio_ref), 1.0 / theta[1], theta[3]};
}

BlendOmega exp_blend_kernel(std::span<const double> theta, double ratio) {
  const double lr = std::log(ratio / forms::ratio_ref);
  return {theta[0] * std::exp(theta[3] * lr), theta[1] * std::exp(theta[4] * lr), 1.0 / theta[2], theta[5], theta[6],
          theta[7], theta[7]};
}

BlendOmega exp_blend_coupled_kernel(std::span<const double> theta, double ratio) {
  const double lr = std::log(ratio / forms::ratio_ref);
  return {theta[0] * std::exp(theta[3] * lr), theta[1] * std::exp(theta[4] * lr), 1.0 / theta[2],
          theta[5] + theta[9] * lr, theta[6] + theta[9] * lr, theta[7], theta[8]};
}

SSDRAG_MULTIVERSION void omega_n(const PlateauOmega<true>& w, std::size_t n, const double* delta_star,
                                 const double* alpha_s, double* omega) {
  omega_loop(w, n, delta_star, alpha_s, omega);
}

SSDRAG_MULTIVERSION void omega_n(const PlateauOmega<false>& w, std::size_t n, const double* delta_star,
                                 const double* alpha_s, double* omega) {
  omega_loop(w, n, delta_star, alpha_s, omega);
}

SSDRAG_MULTIVERSION void omega_n(const FilteredOmega& w, std::size_t n, const double* delta_star,
                                 const double* alpha_s, double* omega) {
  omega_loop(w, n, delta_star, alpha_s, omega);
}

SSDRAG_MULTIVERSION void omega_n(const BlendOmega& w, std::size_t n, const double* delta_star,
                                 const double* alpha_s, double* omega) {
  omega_loop(w, n, delta_star, alpha_s, omega);
}

}  // namespace ssdrag::detail
