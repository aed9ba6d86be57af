#pragma once
/// \file selection.hpp
/// \brief Model selection: leave-one-group-out cross-validation and the ranking of forms.
///
/// Cross-validation holds out every run in turn ("run"), or every size ratio in turn ("ratio": all runs of
/// that r, which tests extrapolation in r), fits on the rest (global + local, as the full fit, with the
/// full-data optimum as an extra start) and predicts the held-out points. Scores, pooled over all held-out
/// points: weighted RMS of (omega_pred - omega) / sem, and plain RMS of omega_pred - omega. A fold whose
/// training set has no more points than parameters is skipped and reported.
#include <cstddef>
#include <string>
#include <vector>

#include "calibrate/dataset.hpp"
#include "calibrate/fit.hpp"

namespace ssdrag::calibrate {

enum class CvGrouping { run, ratio };

struct CvFold {
  std::string held_out;    ///< run file, or "r = 10"
  std::size_t n_test = 0;
  std::size_t n_train = 0;
  double weighted_rms = 0.0;
  double rms = 0.0;
  bool skipped = false;
  std::string note;        ///< why skipped
};

struct CvResult {
  CvGrouping grouping = CvGrouping::run;
  std::vector<CvFold> folds;
  bool available = false;  ///< at least two groups and one fold done
  double weighted_rms = 0.0;
  double rms = 0.0;
  std::size_t n_predicted = 0;
};

/// Cross-validates `form` on `data`. `full` (optional) is the full-data fit, used as an extra start.
CvResult cross_validate(const CorrectionForm& form, const Dataset& data, const FitOptions& options, CvGrouping grouping,
                        const FitResult* full = nullptr);

/// Ranking criteria. Lower is better for all.
enum class RankBy { aic, aicc, bic, cv_run, cv_ratio };
RankBy rank_by_from_string(const std::string& name);  ///< throws SpecError listing the valid names
std::string to_string(RankBy r);
std::string to_string(CvGrouping g);

}  // namespace ssdrag::calibrate
