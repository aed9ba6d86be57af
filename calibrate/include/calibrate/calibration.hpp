#pragma once
/// \file calibration.hpp
/// \brief The whole calibration: fit every requested form, cross-validate, bootstrap, rank, and turn the
/// best fit into the closure's CorrectionModel (with validity box and provenance).
#include <optional>
#include <string>
#include <vector>

#include "calibrate/bootstrap.hpp"
#include "calibrate/dataset.hpp"
#include "calibrate/fit.hpp"
#include "calibrate/fit_spec.hpp"
#include "calibrate/selection.hpp"
#include "ssdrag/correction.hpp"

namespace ssdrag::calibrate {

struct FormOutcome {
  FitResult fit;
  CvResult cv_run;
  CvResult cv_ratio;
  BootstrapResult bootstrap;
  double score = 0.0;     ///< the ranking criterion's value (lower is better)
  double delta_aic = 0.0; ///< AIC minus the smallest AIC
  /// Why the fit cannot be a closure model (empty if it can): the closure refuses it, e.g. omega <= 0 at a
  /// point of the data's box where no point is (a box reaching below Delta* = 1). Ranked last, never written.
  std::string unusable;
};

struct Calibration {
  std::vector<FormOutcome> ranked;  ///< best first
  RankBy rank_by = RankBy::aic;
  std::string rank_note;            ///< e.g. that cv_run was asked for but not available and AIC was used
  std::vector<std::string> not_fitted;  ///< registered forms left out: as many parameters as points, or more
  [[nodiscard]] const FormOutcome& best() const { return ranked.front(); }
};

/// Fits spec.forms (every registered form when empty) to `data`. Throws FitError (e.g. too few points for a
/// named form's parameters, naming the form), SpecError for an unknown form (listing the valid names). With
/// every registered form, those with as many parameters as points or more are left out, named in rank_note
/// (FitError only when no form is left).
/// A form whose criterion is undefined ranks last, after every form that has one (and such forms by AIC),
/// with a rank_note naming it: under aicc a form with n <= p + 1 (AICc infinite); under cv_* a form whose
/// cross-validation predicted fewer held-out points than another form's (folds skipped for too few training
/// points: its score would be on other points). A cv_* criterion that no form has (one run or ratio only, or
/// --no-cv) falls back to AIC, with a note. A fit the closure would refuse as a model (FormOutcome::unusable)
/// ranks after all of them.
Calibration calibrate(const Dataset& data, const FitSpec& spec);

/// The closure model of one outcome: parameters, covariance, validity box = range of the data, provenance
/// (campaign, version, UTC date, residual = weighted RMS, runs with case hashes, their materials
/// (Dataset::materials), a note with the CV errors, algorithms and ranking).
CorrectionModel make_model(const FormOutcome& outcome, const Dataset& data, const FitSpec& spec,
                           const std::string& rank_summary = {});

/// The software version compiled in (the project version).
std::string software_version();
/// Current UTC time, ISO 8601 ("2026-12-13T05:00:00Z").
std::string utc_now();

}  // namespace ssdrag::calibrate
