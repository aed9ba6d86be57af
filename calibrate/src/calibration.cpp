#include "calibrate/calibration.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <limits>
#include <sstream>

#include "calibrate/error.hpp"
#include "calibrate/nested_forms.hpp"
#include "ssdrag/correction_registry.hpp"
#include "ssdrag/error.hpp"

#ifndef SSDRAG_CALIBRATE_VERSION
#define SSDRAG_CALIBRATE_VERSION "unknown"
#endif

namespace ssdrag::calibrate {

std::string software_version() { return SSDRAG_CALIBRATE_VERSION; }

std::string utc_now() {
  const std::time_t t = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

Calibration calibrate(const Dataset& data, const FitSpec& spec) {
  std::vector<const CorrectionForm*> forms;
  if (spec.forms.empty()) {
    for (const CorrectionForm* f : correction_forms()) forms.push_back(f);
  } else {
    for (const std::string& name : spec.forms) {
      try {
        const CorrectionForm* f = &correction_form(name);
        if (std::find(forms.begin(), forms.end(), f) == forms.end()) forms.push_back(f);
      } catch (const ssdrag::UnknownName& e) {
        throw SpecError(e.what());
      }
    }
  }
  // Simpler forms first: each richer form also starts from the optima of the forms it contains.
  std::stable_sort(forms.begin(), forms.end(), [](const CorrectionForm* a, const CorrectionForm* b) {
    return a->parameter_count() < b->parameter_count();
  });
  const std::vector<Observation> obs = observations_of(data.points);
  Calibration cal;
  cal.rank_by = spec.rank_by;
  // With every registered form asked for, a form with more parameters than the data can fix (fit_form needs
  // p + 1 points) is left out and named; a form asked for by name is fitted, or its error stops the fit.
  for (const CorrectionForm* f : forms) {
    if (spec.forms.empty() && obs.size() <= f->parameter_count()) {
      cal.not_fitted.emplace_back(f->name());
      continue;
    }
    FormOutcome out;
    const FitOptions opt = spec.options_for(f->name());
    std::vector<std::vector<double>> nested_starts;
    std::vector<std::string> nested_origins;
    for (const FormOutcome& done : cal.ranked) {
      if (auto theta = embed_parameters(*done.fit.form, done.fit.theta, *f)) {
        nested_starts.push_back(std::move(*theta));
        nested_origins.push_back(done.fit.name() + " optimum");
      }
    }
    out.fit = fit_form(*f, obs, opt, nested_starts, nested_origins);
    if (spec.cross_validation) {
      out.cv_run = cross_validate(*f, data, opt, CvGrouping::run, &out.fit);
      out.cv_ratio = cross_validate(*f, data, opt, CvGrouping::ratio, &out.fit);
    }
    BootstrapOptions bo = spec.bootstrap;
    out.bootstrap = block_bootstrap(data, out.fit, opt, bo);
    cal.ranked.push_back(std::move(out));
  }
  if (cal.ranked.empty()) {
    throw FitError("no registered form can be fitted to " + std::to_string(obs.size()) + " data point" +
                   (obs.size() == 1 ? "" : "s") +
                   " (a form needs one more point than it has parameters: add runs, or CV edges to the cases)");
  }
  if (!cal.not_fitted.empty()) {
    cal.rank_note = "not fitted, too few points (" + std::to_string(obs.size()) + ") for their parameters:";
    for (std::size_t i = 0; i < cal.not_fitted.size(); ++i) {
      const std::size_t p = correction_form(cal.not_fitted[i]).parameter_count();
      cal.rank_note += (i == 0 ? " " : ", ") + cal.not_fitted[i] + " (" + std::to_string(p) + " parameters, needs " +
                       std::to_string(p + 1) + " points)";
    }
  }
  double min_aic = std::numeric_limits<double>::infinity();
  for (const auto& o : cal.ranked) min_aic = std::min(min_aic, o.fit.aic);
  bool by_cv = cal.rank_by == RankBy::cv_run || cal.rank_by == RankBy::cv_ratio;
  const auto cv_of = [&](const FormOutcome& o) -> const CvResult& {
    return cal.rank_by == RankBy::cv_run ? o.cv_run : o.cv_ratio;
  };
  std::size_t most_predicted = 0;  // held-out points of the form(s) that predicted the most
  if (by_cv) {
    for (const auto& o : cal.ranked) {
      if (cv_of(o).available) most_predicted = std::max(most_predicted, cv_of(o).n_predicted);
    }
    if (most_predicted == 0) {
      cal.rank_note += std::string(cal.rank_note.empty() ? "" : "; ") + to_string(cal.rank_by) +
                       " was asked for but cross-validation is not available for any form "
                      "(it needs two or more runs/ratios, and folds with more training points than parameters); "
                      "ranked by aic instead";
      cal.rank_by = RankBy::aic;
      by_cv = false;
    }
  }
  std::vector<std::string> last;  // forms whose criterion is undefined: ranked after every form that has one
  // What the closure checks of a model (its constructor), on the box make_model gives it, before anything is
  // ranked or written: a fit is free to make omega <= 0 where the data's box has no point.
  const ValidityBox box = data.range();
  for (auto& o : cal.ranked) {
    try {
      (void)CorrectionModel(*o.fit.form, o.fit.theta, box);
    } catch (const InvalidArgument& e) {
      o.unusable = e.what();
    }
  }
  for (auto& o : cal.ranked) {
    o.delta_aic = o.fit.aic - min_aic;
    switch (cal.rank_by) {
      case RankBy::aic: o.score = o.fit.aic; break;
      case RankBy::aicc: o.score = o.fit.aicc; break;
      case RankBy::bic: o.score = o.fit.bic; break;
      case RankBy::cv_run: o.score = o.cv_run.weighted_rms; break;
      case RankBy::cv_ratio: o.score = o.cv_ratio.weighted_rms; break;
    }
    if (cal.rank_by == RankBy::aicc && !std::isfinite(o.fit.aicc)) {
      last.push_back(o.fit.name() + " (AICc undefined: n = " + std::to_string(o.fit.n) + " <= p + 1 = " +
                     std::to_string(o.fit.p + 1) + ")");
    }
    // A form that skipped folds the others predicted is scored on fewer, other points: not comparable.
    if (by_cv && (!cv_of(o).available || cv_of(o).n_predicted < most_predicted)) {
      o.score = std::numeric_limits<double>::infinity();
      last.push_back(o.fit.name() + " (" + to_string(cv_of(o).grouping) + " CV predicted " +
                     std::to_string(cv_of(o).n_predicted) + " of the " + std::to_string(most_predicted) +
                     " held-out points that others did; its skipped folds say why)");
    }
  }
  std::vector<std::string> refused;
  for (auto& o : cal.ranked) {
    if (o.unusable.empty()) continue;
    o.score = std::numeric_limits<double>::infinity();
    refused.push_back(o.fit.name());
  }
  if (!last.empty()) {
    std::string note = "ranked last (no " + to_string(cal.rank_by) + " score):";
    for (std::size_t i = 0; i < last.size(); ++i) note += (i == 0 ? " " : ", ") + last[i];
    cal.rank_note += (cal.rank_note.empty() ? "" : "; ") + note;
  }
  if (!refused.empty()) {
    std::string note = "not usable as closure models, ranked last and not written:";
    for (std::size_t i = 0; i < refused.size(); ++i) note += (i == 0 ? " " : ", ") + refused[i];
    note += " (omega not positive in the data's box; see each form's note, or exclude points with --delta-min 1)";
    cal.rank_note += (cal.rank_note.empty() ? "" : "; ") + note;
  }
  // Among forms without a score, the one with the lower AIC first; unusable forms after every other.
  std::stable_sort(cal.ranked.begin(), cal.ranked.end(), [](const FormOutcome& a, const FormOutcome& b) {
    if (a.unusable.empty() != b.unusable.empty()) return a.unusable.empty();
    if (std::isinf(a.score) && std::isinf(b.score)) return a.fit.aic < b.fit.aic;
    return a.score < b.score;
  });
  return cal;
}

CorrectionModel make_model(const FormOutcome& outcome, const Dataset& data, const FitSpec& spec,
                           const std::string& rank_summary) {
  Provenance prov;
  prov.campaign = spec.campaign;
  prov.software_version = software_version();
  prov.created = utc_now();
  prov.residual = outcome.fit.weighted_rms;
  prov.runs = data.provenance_runs();
  prov.materials = data.materials();  // a model for sand says so, not only through its campaign's name
  prov.points = outcome.fit.n;
  if (std::isfinite(outcome.fit.reduced_chi2)) prov.reduced_chi2 = outcome.fit.reduced_chi2;
  if (outcome.cv_run.available && std::isfinite(outcome.cv_run.weighted_rms)) {
    prov.cv_leave_one_run_out = outcome.cv_run.weighted_rms;
  }
  if (outcome.cv_ratio.available && std::isfinite(outcome.cv_ratio.weighted_rms)) {
    prov.cv_leave_one_ratio_out = outcome.cv_ratio.weighted_rms;
  }
  std::ostringstream note;
  note.precision(4);
  note << "ssdrag-calibrate fit of form " << outcome.fit.name() << " on " << outcome.fit.n << " points from "
       << data.runs.size() << " runs; chi2 = " << outcome.fit.chi2 << ", reduced chi2 = " << outcome.fit.reduced_chi2
       << ", AIC = " << outcome.fit.aic << ", BIC = " << outcome.fit.bic;
  if (outcome.cv_run.available) note << "; CV leave-one-run-out weighted RMS = " << outcome.cv_run.weighted_rms
                                     << " (RMS " << outcome.cv_run.rms << ")";
  if (outcome.cv_ratio.available) note << "; CV leave-one-ratio-out weighted RMS = " << outcome.cv_ratio.weighted_rms
                                       << " (RMS " << outcome.cv_ratio.rms << ")";
  note << "; covariance = (J^T J)^-1" << (spec.fit.scale_covariance ? " x reduced chi2" : " (sems as exact)");
  if (!outcome.fit.covariance_ok) note << " [" << outcome.fit.covariance_note << "]";
  note << "; NLopt " << spec.fit.global_algorithm << " then " << spec.fit.local_algorithm << " from "
       << spec.fit.starts << (spec.fit.starts == 1 ? " start" : " starts");
  const std::vector<std::string>& from = outcome.fit.started_from;  // the optima of forms inside this one
  for (std::size_t i = 0; i < from.size(); ++i) {
    note << (i == 0 ? " plus the " : i + 1 == from.size() ? " and the " : ", the ") << from[i];
  }
  note << ", seed " << spec.fit.seed;
  if (!data.exclusions.empty()) note << "; " << data.exclusions.size() << " exclusions";
  if (!rank_summary.empty()) note << "; " << rank_summary;
  if (!spec.note.empty()) note << "; " << spec.note;
  prov.note = note.str();
  ValidityBox box = data.range();
  std::vector<CorrectionPoint> where;
  where.reserve(data.points.size());
  for (const DataPoint& p : data.points) where.push_back(p.x);
  return CorrectionModel(*outcome.fit.form, outcome.fit.theta, box, prov, outcome.fit.covariance,
                         Coverage::of_points(where));
}

}  // namespace ssdrag::calibrate
