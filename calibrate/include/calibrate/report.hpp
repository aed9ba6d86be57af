#pragma once
/// \file report.hpp
/// \brief The calibration report: CSV tables, a Markdown summary, and PNG + SVG figures drawn by
/// calibrate/report/plot_report.py (Debian's /usr/bin/python3 with matplotlib).
///
/// Files in the report directory:
///   summary.md      ranking (AIC, AICc, BIC, CV), parameters with Jacobian and bootstrap sigmas, CV folds,
///                   NLopt stages, exclusions, runs
///   points.csv      one row per data point, with each form's prediction and normalised residual
///   curves.csv      per form and size ratio: omega on a Delta* grid with its band (bootstrap quantiles, or the
///                   delta method from the covariance when there is no bootstrap). Along a curve <alpha_s> is
///                   interpolated linearly in Delta* between that ratio's points (averaged over its runs), so
///                   the curve passes through the conditions the data were taken at.
///   forms.csv       the ranking
///   parameters.csv  every form's parameters with Jacobian and bootstrap sigmas, bounds, at-bound flag
///   omega_vs_delta.{png,svg}  omega_vs_alpha.{png,svg}  residuals.{png,svg}  parity.{png,svg}
#include <filesystem>
#include <string>
#include <vector>

#include "calibrate/calibration.hpp"
#include "ssdrag/correction.hpp"

namespace ssdrag::calibrate {

struct ReportOptions {
  bool figures = true;     ///< run the plotting script
  std::string python;      ///< interpreter; empty: $SSDRAG_PYTHON, else /usr/bin/python3
  /// Plotting script; empty: $SSDRAG_REPORT_SCRIPT, else <exe>/../share/ssdrag/plot_report.py, else the
  /// configured install path, else the source tree's calibrate/report/plot_report.py.
  std::string script;
  std::string model_file;  ///< the model file written, mentioned in the summary
  std::size_t grid = 60;   ///< curve points per ratio
};

struct ReportStatus {
  std::vector<std::string> files;  ///< files written
  bool figures_ok = false;
  std::string figures_message;     ///< the plotting command and, on failure, why
};

/// Writes the report of `cal` on `data` into `directory` (created). Throws OutputError (naming the file and the
/// system's reason) if a file cannot be written; a failing plotting script is reported in the status, its exit
/// code or signal decoded (the tables and summary are still written).
ReportStatus write_report(const std::filesystem::path& directory, const Dataset& data, const Calibration& cal,
                          const FitSpec& spec, const ReportOptions& options);

/// Every file write_report may write into `directory` (the figures, plot.log included when `figures`), to check
/// before any work that none of them is an input.
std::vector<std::filesystem::path> report_files(const std::filesystem::path& directory, bool figures);

/// A Calibration holding one model evaluated on `data` (no refit; bands from its covariance), for
/// `ssdrag-calibrate report MODEL.toml RUN.h5...`: omega as the closure gives it with the default policy,
/// clamped into the model's validity box (FitResult::clamp_to).
Calibration evaluate_model(const CorrectionModel& model, const Dataset& data);

/// The ranking as a text table (also printed by the command line). An undefined AICc (n <= p + 1) is shown as
/// "inf (n <= p + 1)", with a line after the table naming the forms.
std::string ranking_table(const Calibration& cal);

/// One line for the model file's provenance note: "ranked by aicc: filtered constant exp_blend (AICc undefined:
/// n = 9 <= p + 1 = 9)" -- the criterion, the forms best first, and why a form without a score is last.
std::string ranking_summary(const Calibration& cal);

/// When a sem floor raised sems: how many, the best form's chi2/dof with the measured sems, and what the floor
/// does -- stands for a model discrepancy when that chi2/dof exceeds 1 + 3 sqrt(2/dof) (chi2/dof near 1 as
/// fitted is then partly its doing), else only keeps the most precise points from dominating. Empty when
/// nothing was raised. For a model evaluated from its file (evaluate_model) the numbers are said to be on these
/// runs, against the chi2/dof with the raised sems, and as chi2/n on runs it was not fitted to.
std::string sem_floor_summary(const Dataset& data, const Calibration& cal);

}  // namespace ssdrag::calibrate
