// Correction forms: values worked out by hand (30-digit arithmetic of the formulas in correction_forms.hpp),
// analytic gradients against central differences, batched against scalar, the registry.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "ssdrag/correction_forms.hpp"
#include "ssdrag/correction_registry.hpp"
#include "ssdrag/error.hpp"

namespace ssdrag {
namespace {

TEST(CorrectionForms, RegistryHasTheDocumentedForms) {
  std::vector<std::string> names;
  for (const CorrectionForm* f : correction_forms()) names.emplace_back(f->name());
  EXPECT_EQ(names, (std::vector<std::string>{"constant", "exp_plateau", "power_plateau", "filtered", "exp_blend",
                                             "exp_blend_coupled"}));
  for (const CorrectionForm* f : correction_forms()) {
    EXPECT_EQ(f->lower_bounds().size(), f->parameter_count());
    EXPECT_EQ(f->upper_bounds().size(), f->parameter_count());
    EXPECT_EQ(f->initial_guess().size(), f->parameter_count());
    for (std::size_t i = 0; i < f->parameter_count(); ++i) {
      EXPECT_LT(f->lower_bounds()[i], f->upper_bounds()[i]);
      EXPECT_GE(f->initial_guess()[i], f->lower_bounds()[i]);
      EXPECT_LE(f->initial_guess()[i], f->upper_bounds()[i]);
    }
  }
  try {
    (void)correction_form("exp-plateau");
    FAIL();
  } catch (const UnknownName& e) {
    EXPECT_NE(std::string(e.what()).find("valid forms are: constant, exp_plateau, power_plateau, filtered, exp_blend, exp_blend_coupled"),
              std::string::npos);
  }
}

TEST(CorrectionForms, HandValues) {
  const CorrectionPoint x{2.0, 15.0, 0.16};
  const std::vector<double> plateau{1.2, 0.7, 0.8, 0.3, 0.2};
  // (0.7 + 0.5 e^-1.25) 1.5^0.3 1.6^-0.2
  EXPECT_NEAR(correction_form("exp_plateau").value(plateau, x), 0.866883958090876510883018479735, 1e-14);
  // (0.7 + 0.5 * 2^-0.8) 1.5^0.3 1.6^-0.2
  EXPECT_NEAR(correction_form("power_plateau").value(plateau, x), 1.01483946729934261853413852852, 1e-14);
  // 1 - (1 - e^-1.25) / (1 + exp(-(-0.5 - 0.4 ln 1.5 + 0.6 ln 1.6)))
  const std::vector<double> filtered{-0.5, 0.8, 0.4, 0.6};
  EXPECT_NEAR(correction_form("filtered").value(filtered, x), 0.710262047310917273914740322057, 1e-14);
  EXPECT_EQ(correction_form("constant").value(std::vector<double>{0.37}, x), 0.37);
  // 1.2 1.5^0.3 1.6^-0.2 e^(-0.1 ln^2 1.6) e^-1.25 + 0.7 1.5^-0.2 1.6^-0.5 e^(-0.1 ln^2 1.6) (1 - e^-1.25)
  const std::vector<double> blend{1.2, 0.7, 0.8, 0.3, -0.2, 0.2, 0.5, 0.1};
  EXPECT_NEAR(correction_form("exp_blend").value(blend, x), 0.701855689635168419575282322492, 1e-14);
  // 1.2 1.5^0.3 1.6^-(0.2 + 0.25 ln 1.5 + 0.1 ln 1.6) e^-1.25
  //   + 0.7 1.5^-0.2 1.6^-(0.5 + 0.25 ln 1.5 - 0.05 ln 1.6) (1 - e^-1.25)
  const std::vector<double> coupled{1.2, 0.7, 0.8, 0.3, -0.2, 0.2, 0.5, 0.1, -0.05, 0.25};
  EXPECT_NEAR(correction_form("exp_blend_coupled").value(coupled, x), 0.680641795040614307079538590618, 1e-14);
}

TEST(CorrectionForms, ShapesTheFormsPromise) {
  // exp_plateau / power_plateau: omega_1 at D = 1 at the reference point; -> omega_inf for large D
  const std::vector<double> p{1.0, 0.6, 0.7, 0.4, 0.3};
  for (const char* name : {"exp_plateau", "power_plateau"}) {
    const CorrectionForm& f = correction_form(name);
    EXPECT_NEAR(f.value(p, {1.0, forms::ratio_ref, forms::alpha_ref}), 1.0, 1e-15) << name;
    EXPECT_NEAR(f.value(p, {1e6, forms::ratio_ref, forms::alpha_ref}), 0.6, 1e-3) << name;
    EXPECT_GT(f.value(p, {2.0, 15.0, 0.1}), f.value(p, {2.0, 5.0, 0.1})) << name;   // grows with r
    EXPECT_LT(f.value(p, {2.0, 10.0, 0.2}), f.value(p, {2.0, 10.0, 0.05})) << name;  // falls with alpha_s
  }
  // exp_blend: omega_1 at D = 1 and omega_inf far away at the reference point; exp_plateau when both limits
  // share a_ratio and b_alpha and c_alpha = 0
  const CorrectionForm& blend = correction_form("exp_blend");
  const std::vector<double> b{1.0, 0.6, 0.7, 0.4, 0.2, 0.1, 0.5, 0.05};
  EXPECT_NEAR(blend.value(b, {1.0, forms::ratio_ref, forms::alpha_ref}), 1.0, 1e-15);
  EXPECT_NEAR(blend.value(b, {1e6, forms::ratio_ref, forms::alpha_ref}), 0.6, 1e-15);
  EXPECT_NEAR(blend.value(b, {1.0, 15.0, 0.1}), std::pow(1.5, 0.4), 1e-15);  // small cells: a_1
  EXPECT_NEAR(blend.value(b, {1e6, 10.0, 0.2}), 0.6 * std::pow(2.0, -0.5) * std::exp(-0.05 * std::log(2.0) * std::log(2.0)),
              1e-15);  // the plateau: b_inf and the curvature
  const std::vector<double> nested{1.0, 0.6, 0.7, 0.4, 0.4, 0.3, 0.3, 0.0};
  for (const CorrectionPoint& x : {CorrectionPoint{1.3, 5.0, 0.03}, CorrectionPoint{2.5, 15.0, 0.25}}) {
    const double w = blend.value(nested, x);
    EXPECT_NEAR(w, correction_form("exp_plateau").value(p, x), 1e-14 * w);
  }
  // exp_blend_coupled: exp_blend when both curvatures are c_alpha and e_ratio = 0; e_ratio steepens the fall
  // with alpha_s at large r and flattens it at small r, and leaves r = r_ref alone
  const CorrectionForm& coupled = correction_form("exp_blend_coupled");
  const std::vector<double> as_blend{1.0, 0.6, 0.7, 0.4, 0.2, 0.1, 0.5, 0.05, 0.05, 0.0};
  for (const CorrectionPoint& x : {CorrectionPoint{1.3, 5.0, 0.03}, CorrectionPoint{2.5, 15.0, 0.25}}) {
    const double w = coupled.value(as_blend, x);
    EXPECT_NEAR(w, blend.value(b, x), 1e-14 * w);
  }
  std::vector<double> with_e = as_blend;
  with_e[9] = 0.2;
  const auto alpha_slope = [&](const std::vector<double>& t, double r) {  // d ln omega / d ln alpha_s
    return std::log(coupled.value(t, {2.0, r, 0.2}) / coupled.value(t, {2.0, r, 0.1})) / std::log(2.0);
  };
  EXPECT_LT(alpha_slope(with_e, 15.0), alpha_slope(as_blend, 15.0));
  EXPECT_GT(alpha_slope(with_e, 5.0), alpha_slope(as_blend, 5.0));
  EXPECT_NEAR(alpha_slope(with_e, 10.0), alpha_slope(as_blend, 10.0), 1e-14);
  std::vector<double> own_curvature = as_blend;  // c_inf alone: small cells keep exp_blend's value
  own_curvature[8] = 0.3;
  EXPECT_NEAR(coupled.value(own_curvature, {1.0, 15.0, 0.3}), blend.value(b, {1.0, 15.0, 0.3}), 1e-15);
  EXPECT_LT(coupled.value(own_curvature, {1e6, 15.0, 0.3}), blend.value(b, {1e6, 15.0, 0.3}));
  // filtered: exactly 1 at D = 1, bounded in (0, 1] for D >= 1
  const CorrectionForm& f = correction_form("filtered");
  const std::vector<double> q{0.0, 1.0, 0.5, 0.5};
  EXPECT_EQ(f.value(q, {1.0, 7.0, 0.2}), 1.0);
  for (double D : {1.5, 3.0, 100.0}) {
    const double w = f.value(q, {D, 7.0, 0.2});
    EXPECT_GT(w, 0.0);
    EXPECT_LT(w, 1.0);
  }
  // ... and keeps its relative precision where f h -> 1 (a corner inside the bounds: h_0 = 10, lambda = 0.05,
  // b_alpha = 5), in the scalar, gradient and batched paths; 40-digit values of 1 - f h.
  const std::vector<double> corner{10.0, 0.05, 0.0, 5.0};
  const std::vector<CorrectionPoint> xs{{3.0, 15.0, 0.5}, {2.0, 5.0, 0.3}};
  const std::vector<double> exact{1.45279773171813788135584080351e-8, 1.88892105008432596777918931974e-7};
  std::vector<double> grad(4);
  for (std::size_t i = 0; i < xs.size(); ++i) {
    EXPECT_NEAR(f.value(corner, xs[i]), exact[i], 1e-14 * exact[i]) << i;
    EXPECT_NEAR(f.value_and_gradient(corner, xs[i], grad), exact[i], 1e-14 * exact[i]) << i;
    double batched = 0.0;
    f.value_n(corner, xs[i].ratio, 1, &xs[i].delta_star, &xs[i].alpha_s, &batched);
    EXPECT_NEAR(batched, exact[i], 1e-14 * exact[i]) << i;
  }
}

TEST(CorrectionForms, AnalyticGradientMatchesCentralDifferences) {
  const std::vector<CorrectionPoint> points{{1.0, 5.0, 0.16}, {1.7, 10.0, 0.1}, {3.2, 15.0, 0.06}, {6.0, 7.5, 0.3}};
  for (const CorrectionForm* f : correction_forms()) {
    std::vector<double> theta(f->initial_guess().begin(), f->initial_guess().end());
    for (std::size_t k = 0; k < theta.size(); ++k) theta[k] = 0.6 * theta[k] + 0.4 * f->upper_bounds()[k] * 0.3 + 0.01 * static_cast<double>(k);
    for (const CorrectionPoint& x : points) {
      std::vector<double> grad(theta.size());
      const double v = f->value_and_gradient(theta, x, grad);
      EXPECT_NEAR(v, f->value(theta, x), 1e-14 * std::abs(v)) << f->name();
      for (std::size_t k = 0; k < theta.size(); ++k) {
        const double h = 1e-6 * std::max(1.0, std::abs(theta[k]));
        std::vector<double> tp = theta, tm = theta;
        tp[k] += h;
        tm[k] -= h;
        const double fd = (f->value(tp, x) - f->value(tm, x)) / (2 * h);
        EXPECT_NEAR(grad[k], fd, 1e-7 * std::max(1.0, std::abs(fd)))
            << f->name() << " d/d" << f->parameter_names()[k] << " at D=" << x.delta_star;
      }
    }
  }
}

TEST(CorrectionForms, BatchedAgreesWithScalar) {
  const std::size_t n = 777;
  std::vector<double> D(n), a(n), w(n);
  for (std::size_t i = 0; i < n; ++i) {
    D[i] = 1.0 + 5.0 * static_cast<double>(i) / static_cast<double>(n);
    a[i] = 0.01 + 0.4 * static_cast<double>((i * 37) % n) / static_cast<double>(n);
  }
  for (const CorrectionForm* f : correction_forms()) {
    std::vector<double> theta(f->initial_guess().begin(), f->initial_guess().end());
    for (std::size_t k = 0; k < theta.size(); ++k) theta[k] += 0.1 * static_cast<double>(k + 1) * (k % 2 ? -1 : 1);
    f->value_n(theta, 12.0, n, D.data(), a.data(), w.data());
    for (std::size_t i = 0; i < n; ++i)
      ASSERT_NEAR(w[i], f->value(theta, {D[i], 12.0, a[i]}), 4e-15 * std::abs(w[i])) << f->name() << " i=" << i;
  }
}

}  // namespace
}  // namespace ssdrag
