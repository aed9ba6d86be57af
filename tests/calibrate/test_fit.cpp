#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>

#include "calibrate/bootstrap.hpp"
#include "calibrate/dataset.hpp"
#include "calibrate/error.hpp"
#include "calibrate/fit.hpp"
#include "helpers.hpp"
#include "ssdrag/correction_registry.hpp"

using namespace ssdrag::calibrate;

namespace {

Dataset synthetic_dataset(const SyntheticSpec& s) { return build_dataset(make_synthetic_runs(s), {}); }

}  // namespace

// One noisy draw: every parameter within 3 reported sigmas of the truth.
TEST(Fit, RecoversFilteredParametersWithinReportedUncertainty) {
  const SyntheticSpec spec = test::filtered_spec(11);
  const Dataset d = synthetic_dataset(spec);
  const auto obs = observations_of(d.points);
  const FitResult f = fit_form(ssdrag::correction_form("filtered"), obs, {});
  ASSERT_EQ(f.theta.size(), 4u);
  EXPECT_TRUE(f.covariance_ok) << f.covariance_note;
  for (std::size_t k = 0; k < 4; ++k) {
    std::printf("  %-8s truth %+.4f fit %+.4f sigma %.4f\n", std::string(f.form->parameter_names()[k]).c_str(),
                spec.theta[k], f.theta[k], f.sigma[k]);
    EXPECT_LT(std::abs(f.theta[k] - spec.theta[k]), 3.0 * f.sigma[k]) << f.form->parameter_names()[k];
  }
  EXPECT_GT(f.reduced_chi2, 0.4);
  EXPECT_LT(f.reduced_chi2, 2.0);
  EXPECT_FALSE(f.stages.empty());
  EXPECT_EQ(f.stages.front().stage, "global");
  EXPECT_EQ(f.stages.front().algorithm, "GN_DIRECT_L");
  EXPECT_GT(f.evaluations, 0);
}

// 50 draws: the empirical spread of each parameter matches the mean reported sigma within a factor 1.5,
// and the 1-sigma coverage is near 68 %.
TEST(Fit, CovarianceMatchesScatterOverRepeatedDraws) {
  const auto& form = ssdrag::correction_form("filtered");
  const std::size_t draws = 50, p = 4;
  std::vector<std::vector<double>> theta;
  std::vector<double> mean_sigma(p, 0.0);
  std::vector<std::size_t> covered(p, 0);
  const SyntheticSpec base = test::filtered_spec(0);
  FitOptions opt;
  opt.starts = 2;
  for (std::size_t i = 0; i < draws; ++i) {
    SyntheticSpec s = base;
    s.seed = 1000 + i;
    const Dataset d = synthetic_dataset(s);
    const FitResult f = fit_form(form, observations_of(d.points), opt);
    theta.push_back(f.theta);
    for (std::size_t k = 0; k < p; ++k) {
      mean_sigma[k] += f.sigma[k] / static_cast<double>(draws);
      if (std::abs(f.theta[k] - base.theta[k]) <= f.sigma[k]) ++covered[k];
    }
  }
  for (std::size_t k = 0; k < p; ++k) {
    double m = 0.0, v = 0.0;
    for (const auto& t : theta) m += t[k] / static_cast<double>(draws);
    for (const auto& t : theta) v += (t[k] - m) * (t[k] - m) / static_cast<double>(draws - 1);
    const double sd = std::sqrt(v);
    const double cover = static_cast<double>(covered[k]) / static_cast<double>(draws);
    std::printf("  %-8s truth %+.4f mean %+.4f empirical sd %.4f mean reported sigma %.4f ratio %.3f 1-sigma "
                "coverage %.2f\n",
                std::string(form.parameter_names()[k]).c_str(), base.theta[k], m, sd, mean_sigma[k],
                sd / mean_sigma[k], cover);
    EXPECT_GT(sd / mean_sigma[k], 1.0 / 1.5);
    EXPECT_LT(sd / mean_sigma[k], 1.5);
    EXPECT_LT(std::abs(m - base.theta[k]), 3.0 * sd / std::sqrt(static_cast<double>(draws)) + 0.2 * sd);
    EXPECT_GT(cover, 0.45);
    EXPECT_LT(cover, 0.90);
  }
}

// Every registered form can be fitted; on data drawn from itself the optimum is at least as good as the truth.
TEST(Fit, EveryRegisteredFormFitsItsOwnData) {
  for (const auto* form : ssdrag::correction_forms()) {
    SyntheticSpec s = test::filtered_spec(21);
    s.form = std::string(form->name());
    s.theta.assign(form->initial_guess().begin(), form->initial_guess().end());
    // Move away from the initial guess (which may be degenerate, e.g. no Delta* dependence).
    if (s.form == "constant") s.theta = {0.8};
    if (s.form == "exp_plateau") s.theta = {1.0, 0.65, 1.2, 0.2, 0.1};
    if (s.form == "power_plateau") s.theta = {1.0, 0.55, 1.1, 0.2, 0.1};
    if (s.form == "exp_blend") s.theta = {1.0, 0.6, 1.0, 0.2, 0.1, 0.1, 0.3, 0.05};
    const Dataset d = synthetic_dataset(s);
    const auto obs = observations_of(d.points);
    const FitResult f = fit_form(*form, obs, {});
    const double at_truth = chi_square(*form, obs, s.theta);
    EXPECT_LE(f.chi2, at_truth * (1.0 + 1e-9)) << form->name();
    EXPECT_LT(f.reduced_chi2, 2.5) << form->name();
    for (std::size_t k = 0; k < f.p; ++k) {
      EXPECT_LT(std::abs(f.theta[k] - s.theta[k]), 4.0 * f.sigma[k] + 1e-12)
          << form->name() << "." << form->parameter_names()[k];
    }
  }
}

TEST(Fit, DeterministicForAFixedSeed) {
  const Dataset d = synthetic_dataset(test::filtered_spec(4));
  const auto obs = observations_of(d.points);
  const auto& form = ssdrag::correction_form("exp_plateau");
  FitOptions opt;
  opt.seed = 7;
  const FitResult a = fit_form(form, obs, opt);
  const FitResult b = fit_form(form, obs, opt);
  EXPECT_EQ(a.theta, b.theta);
  EXPECT_EQ(a.covariance, b.covariance);
  EXPECT_EQ(a.evaluations, b.evaluations);
  BootstrapOptions bo;
  bo.replicates = 30;
  bo.seed = 7;
  const BootstrapResult ba = block_bootstrap(d, a, opt, bo);
  const BootstrapResult bb = block_bootstrap(d, b, opt, bo);
  EXPECT_EQ(ba.theta, bb.theta);
  bo.seed = 8;
  const BootstrapResult bc = block_bootstrap(d, a, opt, bo);
  EXPECT_NE(ba.theta, bc.theta);
}

TEST(Fit, MlslAndBobyqaAgreeWithDirectAndSlsqp) {
  const Dataset d = synthetic_dataset(test::filtered_spec(9));
  const auto obs = observations_of(d.points);
  const auto& form = ssdrag::correction_form("filtered");
  const FitResult ref = fit_form(form, obs, {});
  FitOptions mlsl;
  mlsl.global_algorithm = "GN_MLSL_LDS";
  mlsl.local_algorithm = "LD_LBFGS";
  const FitResult a = fit_form(form, obs, mlsl);
  EXPECT_EQ(a.stages.front().algorithm, "GN_MLSL_LDS+LD_LBFGS");
  FitOptions bob;
  bob.global_algorithm = "none";
  bob.local_algorithm = "LN_BOBYQA";
  const FitResult b = fit_form(form, obs, bob);
  EXPECT_NEAR(a.chi2, ref.chi2, 1e-6 * ref.chi2);
  EXPECT_NEAR(b.chi2, ref.chi2, 1e-6 * ref.chi2);
  for (std::size_t k = 0; k < 4; ++k) {
    EXPECT_NEAR(a.theta[k], ref.theta[k], 1e-3 * ref.sigma[k] + 1e-8);
    EXPECT_NEAR(b.theta[k], ref.theta[k], 1e-2 * ref.sigma[k] + 1e-8);
  }
}

TEST(Fit, BootstrapSpreadComparableToCovariance) {
  const Dataset d = synthetic_dataset(test::filtered_spec(13));
  const auto& form = ssdrag::correction_form("filtered");
  const FitResult f = fit_form(form, observations_of(d.points), {});
  BootstrapOptions bo;
  bo.replicates = 150;
  const BootstrapResult b = block_bootstrap(d, f, {}, bo);
  EXPECT_EQ(b.theta.size() + b.failed, 150u);
  EXPECT_EQ(b.failed, 0u);
  for (std::size_t k = 0; k < 4; ++k) {
    std::printf("  %-8s jacobian sigma %.4f bootstrap sigma %.4f\n", std::string(form.parameter_names()[k]).c_str(),
                f.sigma[k], b.sigma[k]);
    EXPECT_GT(b.sigma[k] / f.sigma[k], 0.4);
    EXPECT_LT(b.sigma[k] / f.sigma[k], 2.5);
  }
  const std::vector<ssdrag::CorrectionPoint> xs{{1.0, 10.0, 0.1}, {3.0, 10.0, 0.08}};
  const auto band = omega_band(f, b, xs);
  EXPECT_NEAR(band[0].lo, 1.0, 1e-12);  // f(1) = 0: omega = 1 exactly for every replicate
  EXPECT_NEAR(band[0].hi, 1.0, 1e-12);
  EXPECT_LT(band[1].lo, f.omega(xs[1]));
  EXPECT_GT(band[1].hi, f.omega(xs[1]));
}

TEST(Fit, OptionErrors) {
  const Dataset d = synthetic_dataset(test::filtered_spec(2));
  const auto obs = observations_of(d.points);
  const auto& form = ssdrag::correction_form("filtered");
  FitOptions o;
  o.local_algorithm = "LD_NOPE";
  EXPECT_THROW((void)fit_form(form, obs, o), FitError);
  o = {};
  o.bounds = {{"tau", {0.0, 1.0}}};
  EXPECT_THROW((void)fit_form(form, obs, o), FitError);
  o.bounds = {{"lambda", {0.01, 1.0}}};  // below the form's lower bound 0.05
  EXPECT_THROW((void)fit_form(form, obs, o), FitError);
  o.bounds = {{"lambda", {0.1, 1.0}}};
  const FitResult f = fit_form(form, obs, o);
  EXPECT_LE(f.theta[1], 1.0);
  EXPECT_TRUE(f.at_bound[1]);  // the truth, 1.5, is outside
  EXPECT_NE(f.covariance_note.find("at a bound"), std::string::npos);
}

// The small-sample AIC has no value with n <= p + 1 points: +inf, never the plain AIC (which would drop the
// correction exactly where it is largest).
TEST(Fit, SmallSampleAiccIsInfiniteWithTooFewPoints) {
  EXPECT_DOUBLE_EQ(small_sample_aicc(10.0, 100, 4), 10.0 + 40.0 / 95.0);
  EXPECT_DOUBLE_EQ(small_sample_aicc(10.0, 10, 8), 10.0 + 144.0);  // n - p - 1 = 1
  EXPECT_EQ(small_sample_aicc(10.0, 9, 8), std::numeric_limits<double>::infinity());
  EXPECT_EQ(small_sample_aicc(10.0, 5, 8), std::numeric_limits<double>::infinity());

  // A fit on p + 1 points (the fewest fit_form accepts) and on p + 2.
  SyntheticSpec s = test::filtered_spec(3);
  s.ratios = {5.0};
  s.stream_fraction = {0.16};
  s.replicates = 1;
  s.delta_star = {1.0, 1.5, 2.0, 3.0, 4.0};
  const auto& form = ssdrag::correction_form("filtered");
  const FitResult five = fit_form(form, observations_of(synthetic_dataset(s).points), {});
  ASSERT_EQ(five.n, 5u);
  EXPECT_DOUBLE_EQ(five.aic, five.chi2 + 8.0);
  EXPECT_EQ(five.aicc, std::numeric_limits<double>::infinity());
  s.delta_star.push_back(5.0);
  const FitResult six = fit_form(form, observations_of(synthetic_dataset(s).points), {});
  ASSERT_EQ(six.n, 6u);
  EXPECT_DOUBLE_EQ(six.aicc, six.aic + 40.0);  // 2 p (p + 1) / (n - p - 1) = 40 / 1
}
