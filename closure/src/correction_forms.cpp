// The registered correction forms; formulas in correction_forms.hpp. Scalar paths use <cmath>; the batched
// paths (detail/correction_kernels.hpp) use vectorisable exp/log that agree with <cmath> to 2 ulp.
#include "ssdrag/correction_forms.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "detail/correction_kernels.hpp"

namespace ssdrag::forms {
namespace {

/// (a / alpha_ref)^(-b) and its log factor ln(a / alpha_ref).
inline double log_alpha(double alpha_s) { return std::log(std::max(alpha_s, alpha_floor) / alpha_ref); }

class Constant final : public CorrectionForm {
 public:
  std::string_view name() const override { return "constant"; }
  std::string_view formula() const override { return "omega = omega"; }
  std::span<const std::string_view> parameter_names() const override { return names_; }
  std::span<const double> lower_bounds() const override { return lo_; }
  std::span<const double> upper_bounds() const override { return hi_; }
  std::span<const double> initial_guess() const override { return guess_; }
  double value(std::span<const double> theta, const CorrectionPoint&) const override { return theta[0]; }
  double value_and_gradient(std::span<const double> theta, const CorrectionPoint&,
                            std::span<double> gradient) const override {
    gradient[0] = 1.0;
    return theta[0];
  }
  void value_n(std::span<const double> theta, double, std::size_t n, const double*, const double*,
               double* omega) const override {
    std::fill(omega, omega + n, theta[0]);
  }

 private:
  static constexpr std::array<std::string_view, 1> names_{"omega"};
  static constexpr std::array<double, 1> lo_{1.0e-3}, hi_{1.0e3}, guess_{1.0};
};

/// exp_plateau and power_plateau share everything but the approach to the plateau, P(D; shape).
template <bool Exponential>
class Plateau final : public CorrectionForm {
 public:
  std::string_view name() const override { return Exponential ? "exp_plateau" : "power_plateau"; }
  std::string_view formula() const override {
    return Exponential ? "omega = [omega_inf + (omega_1 - omega_inf) exp(-(D - 1)/lambda)] (r/10)^a_ratio "
                         "(alpha_s/0.1)^(-b_alpha)"
                       : "omega = [omega_inf + (omega_1 - omega_inf) D^(-n)] (r/10)^a_ratio (alpha_s/0.1)^(-b_alpha)";
  }
  std::span<const std::string_view> parameter_names() const override {
    return Exponential ? std::span<const std::string_view>(exp_names_) : std::span<const std::string_view>(pow_names_);
  }
  std::span<const double> lower_bounds() const override { return lo_; }
  std::span<const double> upper_bounds() const override { return Exponential ? std::span<const double>(hi_exp_) : std::span<const double>(hi_pow_); }
  std::span<const double> initial_guess() const override { return guess_; }

  double value(std::span<const double> theta, const CorrectionPoint& x) const override {
    const double P = approach(theta[2], x.delta_star);
    return (theta[1] + (theta[0] - theta[1]) * P) * std::pow(x.ratio / ratio_ref, theta[3]) *
           std::exp(-theta[4] * log_alpha(x.alpha_s));
  }

  double value_and_gradient(std::span<const double> theta, const CorrectionPoint& x,
                            std::span<double> gradient) const override {
    const double w1 = theta[0], winf = theta[1], shape = theta[2];
    const double P = approach(shape, x.delta_star);
    const double lr = std::log(x.ratio / ratio_ref), la = log_alpha(x.alpha_s);
    const double RA = std::exp(theta[3] * lr - theta[4] * la);
    const double B = winf + (w1 - winf) * P;
    // dP/dshape: exp: P (D - 1) / lambda^2; power: -ln(D) P
    const double dP = Exponential ? P * (x.delta_star - 1.0) / (shape * shape) : -std::log(x.delta_star) * P;
    const double omega = B * RA;
    gradient[0] = P * RA;
    gradient[1] = (1.0 - P) * RA;
    gradient[2] = (w1 - winf) * dP * RA;
    gradient[3] = omega * lr;
    gradient[4] = -omega * la;
    return omega;
  }

  void value_n(std::span<const double> theta, double ratio, std::size_t n, const double* delta_star,
               const double* alpha_s, double* omega) const override {
    if constexpr (Exponential) {
      detail::omega_n(detail::exp_plateau_kernel(theta, ratio), n, delta_star, alpha_s, omega);
    } else {
      detail::omega_n(detail::power_plateau_kernel(theta, ratio), n, delta_star, alpha_s, omega);
    }
  }

 private:
  static double approach(double shape, double D) {
    return Exponential ? std::exp(-(D - 1.0) / shape) : std::pow(D, -shape);
  }
  static constexpr std::array<std::string_view, 5> exp_names_{"omega_1", "omega_inf", "lambda", "a_ratio", "b_alpha"};
  static constexpr std::array<std::string_view, 5> pow_names_{"omega_1", "omega_inf", "n", "a_ratio", "b_alpha"};
  static constexpr std::array<double, 5> lo_{0.01, 0.01, 0.05, -3.0, -3.0};
  static constexpr std::array<double, 5> hi_exp_{10.0, 10.0, 20.0, 3.0, 3.0};
  static constexpr std::array<double, 5> hi_pow_{10.0, 10.0, 10.0, 3.0, 3.0};
  static constexpr std::array<double, 5> guess_{1.0, 0.7, 1.0, 0.0, 0.0};
};

class Filtered final : public CorrectionForm {
 public:
  std::string_view name() const override { return "filtered"; }
  std::string_view formula() const override {
    return "omega = 1 - f(D) h, f = 1 - exp(-(D - 1)/lambda), h = 1/(1 + exp(-z)), "
           "z = h_0 - a_ratio ln(r/10) + b_alpha ln(alpha_s/0.1)";
  }
  std::span<const std::string_view> parameter_names() const override { return names_; }
  std::span<const double> lower_bounds() const override { return lo_; }
  std::span<const double> upper_bounds() const override { return hi_; }
  std::span<const double> initial_guess() const override { return guess_; }

  // omega = 1 - f h = (t + E) / (1 + t) with E = 1 - f = exp(-(D - 1)/lambda) and t = exp(-z): a sum of two
  // positive terms, so omega keeps its relative precision where f h -> 1 (1 - f h lost ~8 digits there).
  double value(std::span<const double> theta, const CorrectionPoint& x) const override {
    const double E = std::exp(-(x.delta_star - 1.0) / theta[1]);
    const double z = theta[0] - theta[2] * std::log(x.ratio / ratio_ref) + theta[3] * log_alpha(x.alpha_s);
    const double t = std::exp(-z);
    return (t + E) / (1.0 + t);
  }

  double value_and_gradient(std::span<const double> theta, const CorrectionPoint& x,
                            std::span<double> gradient) const override {
    const double lam = theta[1];
    const double E = std::exp(-(x.delta_star - 1.0) / lam);
    const double f = 1.0 - E;
    const double lr = std::log(x.ratio / ratio_ref), la = log_alpha(x.alpha_s);
    const double t = std::exp(-(theta[0] - theta[2] * lr + theta[3] * la));
    const double h = 1.0 / (1.0 + t);
    const double dh = h * (t * h);  // dh/dz = h (1 - h), 1 - h = t h without cancellation
    gradient[0] = -f * dh;
    gradient[1] = h * E * (x.delta_star - 1.0) / (lam * lam);  // -h df/dlambda
    gradient[2] = f * dh * lr;
    gradient[3] = -f * dh * la;
    return (t + E) * h;  // 1 - f h, as in value()
  }

  void value_n(std::span<const double> theta, double ratio, std::size_t n, const double* delta_star,
               const double* alpha_s, double* omega) const override {
    detail::omega_n(detail::filtered_kernel(theta, ratio), n, delta_star, alpha_s, omega);
  }

 private:
  static constexpr std::array<std::string_view, 4> names_{"h_0", "lambda", "a_ratio", "b_alpha"};
  static constexpr std::array<double, 4> lo_{-10.0, 0.05, -5.0, -5.0}, hi_{10.0, 20.0, 5.0, 5.0},
      guess_{-1.0, 1.0, 0.0, 0.0};
};

/// Two limits -- small cells (D = 1) and the large-cell plateau -- each a power law in r and alpha_s with a
/// curvature in ln alpha_s, blended by exp(-(D - 1)/lambda). exp_blend: one curvature for both limits.
/// exp_blend_coupled (`Coupled`): a curvature per limit, and alpha_s exponents that change with ln r (the
/// DEM's omega falls more steeply with alpha_s the larger the ratio: data/models/README.md).
template <bool Coupled>
class Blend final : public CorrectionForm {
 public:
  static constexpr std::size_t p = Coupled ? 10 : 8;

  std::string_view name() const override { return Coupled ? "exp_blend_coupled" : "exp_blend"; }
  std::string_view formula() const override {
    return Coupled ? "omega = L_1 P + L_inf (1 - P), P = exp(-(D - 1)/lambda), L_k = omega_k (r/10)^a_k "
                     "(alpha_s/0.1)^(-b_k - e_ratio ln(r/10) - c_k ln(alpha_s/0.1)), k = 1, inf"
                   : "omega = L_1 P + L_inf (1 - P), P = exp(-(D - 1)/lambda), L_k = omega_k (r/10)^a_k "
                     "(alpha_s/0.1)^(-b_k) exp(-c_alpha ln^2(alpha_s/0.1)), k = 1, inf";
  }
  std::span<const std::string_view> parameter_names() const override { return names_; }
  std::span<const double> lower_bounds() const override { return lo_; }
  std::span<const double> upper_bounds() const override { return hi_; }
  std::span<const double> initial_guess() const override { return guess_; }

  double value(std::span<const double> theta, const CorrectionPoint& x) const override {
    const Parts q = parts(theta, x);
    return q.L1 * q.P + q.Linf * (1.0 - q.P);
  }

  double value_and_gradient(std::span<const double> theta, const CorrectionPoint& x,
                            std::span<double> gradient) const override {
    const Parts q = parts(theta, x);
    const double A = q.L1 * q.P, B = q.Linf * (1.0 - q.P), omega = A + B;
    const double lam = theta[2];
    gradient[0] = q.E1 * q.P;
    gradient[1] = q.Einf * (1.0 - q.P);
    gradient[2] = (q.L1 - q.Linf) * q.P * (x.delta_star - 1.0) / (lam * lam);  // dP/dlambda = P (D - 1)/lambda^2
    gradient[3] = A * q.lr;
    gradient[4] = B * q.lr;
    gradient[5] = -A * q.la;
    gradient[6] = -B * q.la;
    if constexpr (Coupled) {
      gradient[7] = -A * q.la * q.la;
      gradient[8] = -B * q.la * q.la;
      gradient[9] = -omega * q.lr * q.la;
    } else {
      gradient[7] = -omega * q.la * q.la;
    }
    return omega;
  }

  void value_n(std::span<const double> theta, double ratio, std::size_t n, const double* delta_star,
               const double* alpha_s, double* omega) const override {
    detail::omega_n(Coupled ? detail::exp_blend_coupled_kernel(theta, ratio) : detail::exp_blend_kernel(theta, ratio),
                    n, delta_star, alpha_s, omega);
  }

 private:
  struct Parts {
    double lr, la, P, E1, Einf, L1, Linf;  // E_k = L_k / omega_k
  };
  static Parts parts(std::span<const double> theta, const CorrectionPoint& x) {
    Parts q{};
    q.lr = std::log(x.ratio / ratio_ref);
    q.la = log_alpha(x.alpha_s);
    q.P = std::exp(-(x.delta_star - 1.0) / theta[2]);
    if constexpr (Coupled) {
      const double coupling = theta[9] * q.lr * q.la;
      q.E1 = std::exp(theta[3] * q.lr - theta[5] * q.la - theta[7] * q.la * q.la - coupling);
      q.Einf = std::exp(theta[4] * q.lr - theta[6] * q.la - theta[8] * q.la * q.la - coupling);
    } else {
      const double curve = theta[7] * q.la * q.la;
      q.E1 = std::exp(theta[3] * q.lr - theta[5] * q.la - curve);
      q.Einf = std::exp(theta[4] * q.lr - theta[6] * q.la - curve);
    }
    q.L1 = theta[0] * q.E1;
    q.Linf = theta[1] * q.Einf;
    return q;
  }
  static constexpr std::array<std::string_view, 8> blend_names_{"omega_1", "omega_inf", "lambda", "a_1",
                                                                "a_inf",   "b_1",       "b_inf",  "c_alpha"};
  static constexpr std::array<std::string_view, 10> coupled_names_{
      "omega_1", "omega_inf", "lambda", "a_1", "a_inf", "b_1", "b_inf", "c_1", "c_inf", "e_ratio"};
  static constexpr std::array<double, 8> blend_lo_{0.01, 0.01, 0.05, -3.0, -3.0, -3.0, -3.0, -1.0};
  static constexpr std::array<double, 8> blend_hi_{10.0, 10.0, 20.0, 3.0, 3.0, 3.0, 3.0, 1.0};
  static constexpr std::array<double, 10> coupled_lo_{0.01, 0.01, 0.05, -3.0, -3.0, -3.0, -3.0, -1.0, -1.0, -3.0};
  static constexpr std::array<double, 10> coupled_hi_{10.0, 10.0, 20.0, 3.0, 3.0, 3.0, 3.0, 1.0, 1.0, 3.0};
  static constexpr std::span<const std::string_view> names_ =
      Coupled ? std::span<const std::string_view>(coupled_names_) : std::span<const std::string_view>(blend_names_);
  static constexpr std::span<const double> lo_ =
      Coupled ? std::span<const double>(coupled_lo_) : std::span<const double>(blend_lo_);
  static constexpr std::span<const double> hi_ =
      Coupled ? std::span<const double>(coupled_hi_) : std::span<const double>(blend_hi_);
  static constexpr std::array<double, p> guess_ = [] {
    std::array<double, p> g{};
    g[0] = 1.0;
    g[1] = 0.7;
    g[2] = 1.0;
    return g;
  }();
};

}  // namespace

std::unique_ptr<CorrectionForm> make_constant() { return std::make_unique<Constant>(); }
std::unique_ptr<CorrectionForm> make_exp_plateau() { return std::make_unique<Plateau<true>>(); }
std::unique_ptr<CorrectionForm> make_power_plateau() { return std::make_unique<Plateau<false>>(); }
std::unique_ptr<CorrectionForm> make_filtered() { return std::make_unique<Filtered>(); }
std::unique_ptr<CorrectionForm> make_exp_blend() { return std::make_unique<Blend<false>>(); }
std::unique_ptr<CorrectionForm> make_exp_blend_coupled() { return std::make_unique<Blend<true>>(); }

}  // namespace ssdrag::forms

namespace ssdrag::detail {

FormKernel form_kernel(const CorrectionForm& form, std::span<const double> theta, double ratio) {
  using namespace forms;  // the form classes
  FormKernel k;
  if (dynamic_cast<const Constant*>(&form) != nullptr) {
    k.kind = FormKernel::Kind::constant;
    k.constant = {theta[0]};
  } else if (dynamic_cast<const Plateau<true>*>(&form) != nullptr) {
    k.kind = FormKernel::Kind::exp_plateau;
    k.exp_plateau = exp_plateau_kernel(theta, ratio);
  } else if (dynamic_cast<const Plateau<false>*>(&form) != nullptr) {
    k.kind = FormKernel::Kind::power_plateau;
    k.power_plateau = power_plateau_kernel(theta, ratio);
  } else if (dynamic_cast<const Filtered*>(&form) != nullptr) {
    k.kind = FormKernel::Kind::filtered;
    k.filtered = filtered_kernel(theta, ratio);
  } else if (dynamic_cast<const Blend<false>*>(&form) != nullptr) {
    k.kind = FormKernel::Kind::exp_blend;
    k.exp_blend = exp_blend_kernel(theta, ratio);
  } else if (dynamic_cast<const Blend<true>*>(&form) != nullptr) {
    k.kind = FormKernel::Kind::exp_blend;  // the same functor, other constants
    k.exp_blend = exp_blend_coupled_kernel(theta, ratio);
  }
  return k;
}

}  // namespace ssdrag::detail
