// Which correction forms contain which (calibrate/nested_forms.hpp), and what calibrate() makes of it.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

#include "calibrate/calibration.hpp"
#include "calibrate/fit.hpp"
#include "calibrate/nested_forms.hpp"
#include "helpers.hpp"
#include "ssdrag/correction_registry.hpp"

using namespace ssdrag::calibrate;

namespace {

/// A point of every form's parameter box, drawn uniformly.
std::vector<double> random_theta(const ssdrag::CorrectionForm& f, std::mt19937_64& rng) {
  std::vector<double> t(f.parameter_count());
  for (std::size_t k = 0; k < t.size(); ++k) {
    t[k] = std::uniform_real_distribution<double>(f.lower_bounds()[k], f.upper_bounds()[k])(rng);
  }
  return t;
}

}  // namespace

// Every inclusion the fit uses gives the very function of the inner form, at random parameters and over the
// whole range the closure is used in; forms that do not contain each other have no embedding.
TEST(NestedForms, AnEmbeddedFormIsTheSameFunctionEverywhere) {
  const std::vector<std::pair<std::string, std::string>> expected{
      {"constant", "exp_plateau"},   {"constant", "power_plateau"},      {"constant", "exp_blend"},
      {"constant", "exp_blend_coupled"}, {"exp_plateau", "exp_blend"}, {"exp_plateau", "exp_blend_coupled"},
      {"exp_blend", "exp_blend_coupled"}};
  std::mt19937_64 rng(7);
  int inclusions = 0;
  for (const ssdrag::CorrectionForm* from : ssdrag::correction_forms()) {
    for (const ssdrag::CorrectionForm* into : ssdrag::correction_forms()) {
      const bool nested = std::find(expected.begin(), expected.end(),
                                    std::pair{std::string(from->name()), std::string(into->name())}) != expected.end();
      const std::vector<double> theta = random_theta(*from, rng);
      const auto embedded = embed_parameters(*from, theta, *into);
      ASSERT_EQ(embedded.has_value(), nested) << from->name() << " in " << into->name();
      if (!embedded) continue;
      ++inclusions;
      ASSERT_EQ(embedded->size(), into->parameter_count()) << from->name() << " in " << into->name();
      for (int draw = 0; draw < 4; ++draw) {
        const std::vector<double> t = draw == 0 ? theta : random_theta(*from, rng);
        const std::vector<double> e = *embed_parameters(*from, t, *into);
        for (double r : {2.0, 5.0, 10.0, 15.0, 30.0}) {
          for (double d : {0.5, 1.0, 1.3, 2.0, 4.0, 10.0}) {
            for (double a : {1.0e-4, 0.01, 0.1, 0.3, 0.6}) {
              const ssdrag::CorrectionPoint x{d, r, a};
              const double want = from->value(t, x), got = into->value(e, x);
              ASSERT_NEAR(got, want, 1.0e-13 * std::abs(want))
                  << from->name() << " in " << into->name() << " at Delta* " << d << ", r " << r << ", alpha_s " << a;
            }
          }
        }
      }
    }
  }
  EXPECT_EQ(inclusions, static_cast<int>(expected.size()));
}

// With an optimiser that can do next to nothing (no global stage, one start, a handful of evaluations) a richer
// form still fits at least as well as each form it contains: it starts from their optima, and no start ends
// above its own chi^2. The stage labels say which start came from where.
TEST(NestedForms, ARicherFormNeverFitsWorseThanAFormItContains) {
  SyntheticSpec truth;
  truth.form = "exp_blend_coupled";
  truth.theta = {0.78, 0.36, 0.4, -0.5, -0.3, 0.45, 0.65, 0.03, 0.1, 0.17};
  truth.seed = 3;
  truth.exact_sem = true;
  const Dataset data = build_dataset(make_synthetic_runs(truth), {});
  FitSpec spec;
  spec.forms = {"exp_blend_coupled", "exp_blend", "exp_plateau", "constant"};  // the richest asked for first
  spec.fit.global_algorithm = "none";
  spec.fit.starts = 1;
  spec.fit.local_max_evals = 20;
  spec.bootstrap.replicates = 0;
  spec.cross_validation = false;
  const Calibration cal = calibrate(data, spec);
  const auto chi2_of = [&](const std::string& name) {
    for (const FormOutcome& o : cal.ranked) {
      if (o.fit.name() == name) return o.fit.chi2;
    }
    ADD_FAILURE() << name << " not fitted";
    return 0.0;
  };
  std::printf("  chi2 (20 evaluations per start): constant %.1f, exp_plateau %.1f, exp_blend %.1f, coupled %.1f\n",
              chi2_of("constant"), chi2_of("exp_plateau"), chi2_of("exp_blend"), chi2_of("exp_blend_coupled"));
  EXPECT_LE(chi2_of("exp_plateau"), chi2_of("constant"));
  EXPECT_LE(chi2_of("exp_blend"), chi2_of("exp_plateau"));
  EXPECT_LE(chi2_of("exp_blend_coupled"), chi2_of("exp_blend"));
  for (const FormOutcome& o : cal.ranked) {
    if (o.fit.name() != "exp_blend_coupled") continue;
    std::string labels;
    for (const StageReport& s : o.fit.stages) labels += s.stage + "; ";
    EXPECT_NE(labels.find("(exp_blend optimum)"), std::string::npos) << labels;
    EXPECT_NE(labels.find("(exp_plateau optimum)"), std::string::npos) << labels;
    EXPECT_NE(labels.find("(constant optimum)"), std::string::npos) << labels;
    // and the model file's provenance says where its fit started
    const std::string note = make_model(o, data, spec, "").provenance().note;
    EXPECT_NE(note.find("from 1 start plus the constant optimum, the exp_plateau optimum and the exp_blend optimum"),
              std::string::npos) << note;
  }
}

// fit_form on its own: a start at another form's optimum bounds the result even when the local optimiser
// is given a single evaluation.
TEST(NestedForms, AStartBoundsTheFitWhateverTheOptimiserDoes) {
  const Dataset data = build_dataset(make_synthetic_runs(test::filtered_spec(5)), {});
  const auto obs = observations_of(data.points);
  const auto& plateau = ssdrag::correction_form("exp_plateau");
  const auto& blend = ssdrag::correction_form("exp_blend");
  const FitResult p = fit_form(plateau, obs, {});
  FitOptions starved;
  starved.global_algorithm = "none";
  starved.starts = 1;
  starved.local_max_evals = 1;
  const std::vector<std::vector<double>> start{*embed_parameters(plateau, p.theta, blend)};
  const FitResult b = fit_form(blend, obs, starved, start);
  EXPECT_LE(b.chi2, p.chi2 * (1.0 + 1.0e-12));
  EXPECT_NEAR(b.chi2, chi_square(blend, obs, b.theta), 1.0e-9 * b.chi2);  // the chi^2 of the theta it reports
}
