// Fitting benchmark of issue 5: 100 synthetic points (3 ratios x 4 runs... see make_points), three forms
// (filtered, exp_plateau, power_plateau), NLopt GN_DIRECT_L then LD_SLSQP from 6 starts each, with the
// covariance. Cross-validation and the bootstrap are measured separately.
#include <benchmark/benchmark.h>

#include "calibrate/bootstrap.hpp"
#include "calibrate/dataset.hpp"
#include "calibrate/fit.hpp"
#include "calibrate/selection.hpp"
#include "calibrate/synthetic.hpp"
#include "ssdrag/correction_registry.hpp"

namespace cal = ssdrag::calibrate;

namespace {

/// 100 points: ratios 5, 7.5, 10, 12.5, 15, two runs each, ten CV edges per run.
const cal::Dataset& points100() {
  static const cal::Dataset d = [] {
    cal::SyntheticSpec s;
    s.form = "filtered";
    s.theta = {-0.5, 1.5, 0.8, 0.5};
    s.ratios = {5.0, 7.5, 10.0, 12.5, 15.0};
    s.stream_fraction = {0.16, 0.13, 0.10, 0.08, 0.06};
    s.replicates = 2;
    s.delta_star = {1.0, 1.25, 1.5, 1.75, 2.0, 2.5, 3.0, 3.5, 4.0, 5.0};
    s.exact_sem = true;
    return cal::build_dataset(cal::make_synthetic_runs(s), {});
  }();
  return d;
}

const char* kForms[] = {"filtered", "exp_plateau", "power_plateau"};

void BM_Fit100PointsThreeForms(benchmark::State& state) {
  const auto obs = cal::observations_of(points100().points);
  for (auto _ : state) {
    for (const char* name : kForms) {
      auto r = cal::fit_form(ssdrag::correction_form(name), obs, {});
      benchmark::DoNotOptimize(r.chi2);
    }
  }
  state.counters["points"] = static_cast<double>(obs.size());
}
BENCHMARK(BM_Fit100PointsThreeForms)->Unit(benchmark::kMillisecond);

void BM_Fit100PointsOneForm(benchmark::State& state) {
  const auto obs = cal::observations_of(points100().points);
  const auto& form = ssdrag::correction_form(kForms[state.range(0)]);
  for (auto _ : state) {
    auto r = cal::fit_form(form, obs, {});
    benchmark::DoNotOptimize(r.chi2);
  }
  state.SetLabel(std::string(form.name()));
}
BENCHMARK(BM_Fit100PointsOneForm)->DenseRange(0, 2)->Unit(benchmark::kMillisecond);

void BM_CrossValidateAndBootstrap100Points(benchmark::State& state) {
  const auto& d = points100();
  const auto obs = cal::observations_of(d.points);
  const auto& form = ssdrag::correction_form("filtered");
  const auto fit = cal::fit_form(form, obs, {});
  cal::BootstrapOptions bo;
  bo.replicates = 200;
  for (auto _ : state) {
    auto cv = cal::cross_validate(form, d, {}, cal::CvGrouping::run, &fit);
    auto b = cal::block_bootstrap(d, fit, {}, bo);
    benchmark::DoNotOptimize(cv.weighted_rms);
    benchmark::DoNotOptimize(b.sigma);
  }
}
BENCHMARK(BM_CrossValidateAndBootstrap100Points)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
