#include "calibrate/selection.hpp"

#include <cmath>
#include <sstream>

#include "calibrate/error.hpp"

namespace ssdrag::calibrate {

CvResult cross_validate(const CorrectionForm& form, const Dataset& data, const FitOptions& options, CvGrouping grouping,
                        const FitResult* full) {
  CvResult out;
  out.grouping = grouping;
  // Group index of each point.
  std::vector<std::size_t> group(data.points.size());
  std::vector<std::string> labels;
  if (grouping == CvGrouping::run) {
    for (const RunData& r : data.runs) labels.push_back(r.path);
    for (std::size_t i = 0; i < data.points.size(); ++i) group[i] = data.points[i].run;
  } else {
    const std::vector<double> ratios = data.ratios();
    for (double r : ratios) {
      std::ostringstream os;
      os << "r = " << r;
      labels.push_back(os.str());
    }
    for (std::size_t i = 0; i < data.points.size(); ++i) {
      for (std::size_t g = 0; g < ratios.size(); ++g) {
        if (same_ratio(ratios[g], data.points[i].x.ratio)) group[i] = g;
      }
    }
  }
  std::vector<std::size_t> count(labels.size(), 0);
  for (std::size_t g : group) ++count[g];
  std::size_t nonempty = 0;
  for (std::size_t c : count) nonempty += c > 0 ? 1 : 0;
  if (nonempty < 2) return out;

  std::vector<std::vector<double>> extra;
  if (full != nullptr && !full->theta.empty()) extra.push_back(full->theta);
  FitOptions fold_options = options;
  fold_options.starts = std::min<std::size_t>(options.starts, 3);

  double sum_z2 = 0.0, sum_d2 = 0.0;
  for (std::size_t g = 0; g < labels.size(); ++g) {
    if (count[g] == 0) continue;
    CvFold fold;
    fold.held_out = labels[g];
    std::vector<Observation> train, test;
    for (std::size_t i = 0; i < data.points.size(); ++i) {
      const DataPoint& p = data.points[i];
      (group[i] == g ? test : train).push_back({p.x, p.omega, p.sem});
    }
    fold.n_test = test.size();
    fold.n_train = train.size();
    if (train.size() <= form.parameter_count()) {
      fold.skipped = true;
      fold.note = std::to_string(train.size()) + " training points for " + std::to_string(form.parameter_count()) +
                  " parameters";
      out.folds.push_back(fold);
      continue;
    }
    try {
      const FitResult fr = fit_form(form, train, fold_options, extra);
      double z2 = 0.0, d2 = 0.0;
      for (const Observation& o : test) {
        const double d = fr.omega(o.x) - o.omega;
        z2 += (d / o.sem) * (d / o.sem);
        d2 += d * d;
      }
      fold.weighted_rms = std::sqrt(z2 / static_cast<double>(test.size()));
      fold.rms = std::sqrt(d2 / static_cast<double>(test.size()));
      sum_z2 += z2;
      sum_d2 += d2;
      out.n_predicted += test.size();
    } catch (const FitError& e) {
      fold.skipped = true;
      fold.note = e.what();
    }
    out.folds.push_back(fold);
  }
  if (out.n_predicted > 0) {
    out.available = true;
    out.weighted_rms = std::sqrt(sum_z2 / static_cast<double>(out.n_predicted));
    out.rms = std::sqrt(sum_d2 / static_cast<double>(out.n_predicted));
  }
  return out;
}

RankBy rank_by_from_string(const std::string& name) {
  if (name == "aic") return RankBy::aic;
  if (name == "aicc") return RankBy::aicc;
  if (name == "bic") return RankBy::bic;
  if (name == "cv_run") return RankBy::cv_run;
  if (name == "cv_ratio") return RankBy::cv_ratio;
  throw SpecError("unknown ranking criterion '" + name + "'; valid: aic, aicc, bic, cv_run, cv_ratio");
}

std::string to_string(RankBy r) {
  switch (r) {
    case RankBy::aic: return "aic";
    case RankBy::aicc: return "aicc";
    case RankBy::bic: return "bic";
    case RankBy::cv_run: return "cv_run";
    case RankBy::cv_ratio: return "cv_ratio";
  }
  return "?";
}

std::string to_string(CvGrouping g) { return g == CvGrouping::run ? "leave-one-run-out" : "leave-one-ratio-out"; }

}  // namespace ssdrag::calibrate
