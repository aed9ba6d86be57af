#pragma once
/// \file fit.hpp
/// \brief Weighted least squares of one correction form with NLopt: a global stage, then local refinements
/// from several starts, then the covariance from the Jacobian at the optimum.
///
/// Objective: chi^2(theta) = sum_i ((omega(x_i; theta) - omega_i) / sem_i)^2, weights 1/sem_i^2, within the
/// form's bounds (or the spec's). The gradient is analytic (CorrectionForm::value_and_gradient).
///
/// Covariance: C = s^2 (J^T J)^-1 with J_ik = (d omega(x_i)/d theta_k) / sem_i at the optimum and, by default,
/// s^2 = chi^2 / (n - p), the reduced chi-square. Scaling is the default because the sems are themselves
/// estimates from block averaging and because model error shows up as extra scatter; with
/// scale_covariance = false the sems are taken as exact (s^2 = 1). When J^T J is singular (a parameter
/// the data cannot determine, e.g. lambda when omega_1 = omega_inf) the pseudo-inverse is used and
/// covariance_ok is false, with a note naming the weakest direction.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "calibrate/dataset.hpp"
#include "ssdrag/correction.hpp"

namespace ssdrag::calibrate {

/// What a fit uses of a data point.
struct Observation {
  CorrectionPoint x;
  double omega = 0.0;
  double sem = 1.0;
};

struct FitOptions {
  std::string global_algorithm = "GN_DIRECT_L";  ///< NLopt name: GN_DIRECT_L, GN_MLSL_LDS, ..., or "none"
  std::string local_algorithm = "LD_SLSQP";      ///< NLopt name: LD_SLSQP, LD_LBFGS, LN_BOBYQA, ...
  std::size_t starts = 6;             ///< local starts: global optimum, initial guess, then seeded random points
  std::size_t global_max_evals = 0;   ///< 0: 400 x parameter count
  std::size_t local_max_evals = 4000; ///< per start
  double xtol_rel = 1.0e-10;          ///< local stage
  double ftol_rel = 1.0e-13;          ///< local stage
  std::uint64_t seed = 1;             ///< random starts and NLopt's own generator (MLSL)
  bool scale_covariance = true;       ///< multiply (J^T J)^-1 by the reduced chi-square
  /// Per-parameter bound overrides (name, [lo, hi]); must lie inside the form's own bounds.
  std::vector<std::pair<std::string, std::pair<double, double>>> bounds;
};

/// One NLopt run.
struct StageReport {
  std::string stage;        ///< "global" or "local #k"
  std::string algorithm;    ///< NLopt name, e.g. "LD_SLSQP" (with the local optimiser of MLSL after '+')
  std::string termination;  ///< NLopt result name, e.g. "XTOL_REACHED"
  int evaluations = 0;      ///< objective evaluations
  double chi2 = 0.0;        ///< objective at the end of the stage
};

struct FitResult {
  const CorrectionForm* form = nullptr;
  std::vector<double> theta;       ///< best parameters
  std::vector<double> lower, upper;  ///< bounds used
  std::vector<double> covariance;  ///< p x p row-major
  std::vector<double> sigma;       ///< sqrt of the covariance diagonal (NaN for a parameter the data do not determine)
  std::vector<bool> at_bound;      ///< parameter within 1e-6 of the bound range of a bound
  bool covariance_ok = true;
  std::string covariance_note;
  double chi2 = 0.0;
  std::size_t n = 0;               ///< points
  std::size_t p = 0;               ///< parameters
  double dof = 0.0;                ///< degrees of freedom: n - p for a fit (n for a model on data it was not fitted to)
  double reduced_chi2 = 0.0;       ///< chi2 / dof (NaN when dof <= 0)
  double weighted_rms = 0.0;       ///< sqrt(chi2 / n): RMS of (omega_fit - omega) / sem
  double rms = 0.0;                ///< RMS of omega_fit - omega
  double aic = 0.0;                ///< chi2 + 2 p
  double aicc = 0.0;               ///< small_sample_aicc(aic, n, p): +inf when n <= p + 1 (undefined)
  double bic = 0.0;                ///< chi2 + p ln n
  std::vector<StageReport> stages;
  std::vector<std::string> started_from;  ///< the named extra starts tried (e.g. "exp_blend optimum")
  int evaluations = 0;             ///< all stages

  /// Set when a model file is evaluated (report on a model, evaluate_model): its validity box, so that omega
  /// is the model's as the closure gives it with its default policy -- the form at x clamped into the box.
  /// Empty for a fit (the form's own values, no clamp).
  std::optional<ValidityBox> clamp_to;

  [[nodiscard]] std::string name() const;
  /// omega at x with the fitted parameters (clamped into `clamp_to` when set).
  [[nodiscard]] double omega(const CorrectionPoint& x) const;
};

/// AICc = aic + 2 p (p + 1) / (n - p - 1), the small-sample AIC (Hurvich & Tsai, Biometrika 76, 1989).
/// Undefined when n <= p + 1: returns +infinity then, never the plain AIC -- the correction grows without
/// bound as n approaches p + 1, and dropping it would favour exactly the form with too many parameters.
double small_sample_aicc(double aic, std::size_t n, std::size_t p);

/// Observations of a set of points (weights from their sems).
std::vector<Observation> observations_of(const std::vector<DataPoint>& points);

/// Fits `form` to `data`. `extra_starts` are tried as local starts too (e.g. a previous optimum, or a simpler
/// form's optimum embedded in this form: nested_forms.hpp); `extra_start_origins` names them in the stage
/// labels ("local #2 (exp_blend optimum)"). NLopt returns the best point it evaluated, the start first, so
/// the best start bounds the fit's chi^2.
/// Deterministic for given data and options. Not to be called from several threads at once when the global
/// algorithm uses NLopt's random generator (MLSL): nlopt_srand() seeds process-wide state.
/// Throws FitError when data.size() <= parameter count, when a bound override names an unknown parameter
/// or lies outside the form's bounds, or when no local start returns a finite chi^2.
FitResult fit_form(const CorrectionForm& form, std::span<const Observation> data, const FitOptions& options,
                   std::span<const std::vector<double>> extra_starts = {},
                   std::span<const std::string> extra_start_origins = {});

/// Local refinement only, from `start` (bootstrap replicates, cross-validation folds). Returns theta and chi2.
std::pair<std::vector<double>, double> refine(const CorrectionForm& form, std::span<const Observation> data,
                                              const FitOptions& options, std::span<const double> start,
                                              std::span<const double> lower, std::span<const double> upper);

/// chi^2 of theta on data.
double chi_square(const CorrectionForm& form, std::span<const Observation> data, std::span<const double> theta);

/// Covariance from the Jacobian at theta (see the file comment); fills covariance, sigma, covariance_ok
/// and covariance_note of `result`.
void compute_covariance(FitResult& result, std::span<const Observation> data, bool scale);

}  // namespace ssdrag::calibrate
