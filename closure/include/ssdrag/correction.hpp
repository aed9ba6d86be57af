#pragma once
/// \file correction.hpp
/// \brief The coarse-grid correction factor omega(Delta*, r, alpha_s) of eq. (12): <F_DEM> = omega <F_Sy>.
///
/// Inputs: Delta* = Delta / (d_s + d_b) with Delta the cell (or averaging-volume) edge [m];
/// r = d_b / d_s; alpha_s the cell's small-phase volume fraction.
///
/// A *form* is a functional shape omega(x; theta) registered by name (see correction_forms.hpp for the
/// formulas and correction_registry.hpp for the registry). A *model* is a form, its parameter vector theta,
/// its validity box, where in the box it had data (coverage.hpp) and the provenance of the fit; model files
/// are TOML (see model_file.hpp).
#include <array>
#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "ssdrag/correction_point.hpp"
#include "ssdrag/coverage.hpp"

namespace ssdrag {

/// \brief A functional form of omega with a named parameter vector. Stateless and thread-safe.
///
/// Implementations live in correction_forms.cpp, one class per form, and are registered in
/// correction_registry.cpp. Forms must be smooth in their parameters (calibration uses the gradient).
class CorrectionForm {
 public:
  virtual ~CorrectionForm() = default;
  /// Registry name, e.g. "constant".
  [[nodiscard]] virtual std::string_view name() const = 0;
  /// The formula in plain text, for documentation, reports and model files.
  [[nodiscard]] virtual std::string_view formula() const = 0;
  /// Parameter names, in the order of the parameter vector.
  [[nodiscard]] virtual std::span<const std::string_view> parameter_names() const = 0;
  /// Bounds on each parameter that keep omega positive and finite over any validity box with
  /// delta_star >= 1, ratio >= 1 and alpha_s > 0: calibration's default fit bounds (a fit stays inside
  /// them), and what every CorrectionModel of the form is checked against (check_parameters; the part of a box
  /// below delta_star = 1 is checked on a grid of its points by the CorrectionModel constructor). Up to
  /// rounding: at extreme corners of the bounds a form can round to omega = 0.
  [[nodiscard]] virtual std::span<const double> lower_bounds() const = 0;
  [[nodiscard]] virtual std::span<const double> upper_bounds() const = 0;
  /// A sensible starting point for a fit (the uncorrected model where the form can express it).
  [[nodiscard]] virtual std::span<const double> initial_guess() const = 0;

  /// omega at one point. `theta` has parameter_count() entries (not checked here).
  [[nodiscard]] virtual double value(std::span<const double> theta, const CorrectionPoint& x) const = 0;
  /// omega and d omega / d theta_k at one point; `gradient` has parameter_count() entries.
  virtual double value_and_gradient(std::span<const double> theta, const CorrectionPoint& x,
                                    std::span<double> gradient) const = 0;
  /// omega over n cells sharing one size ratio; default loops over value(). No allocation.
  virtual void value_n(std::span<const double> theta, double ratio, std::size_t n, const double* delta_star,
                       const double* alpha_s, double* omega) const;

  [[nodiscard]] std::size_t parameter_count() const { return parameter_names().size(); }
};

/// The box of (Delta*, r, alpha_s) a model was fitted on. Closed intervals [lo, hi].
struct ValidityBox {
  std::array<double, 2> delta_star{0.0, 1.0e300};
  std::array<double, 2> ratio{1.0, 1.0e300};
  std::array<double, 2> alpha_s{0.0, 1.0};

  [[nodiscard]] bool contains(const CorrectionPoint& x) const;
  /// The point moved to the nearest point of the box; `clamped` is set when it moved.
  [[nodiscard]] CorrectionPoint clamp(const CorrectionPoint& x, bool* clamped = nullptr) const;
  /// What of x lies outside the box, e.g. "alpha_s = 0.5 not in [0.0166412, 0.269891]" (every coordinate
  /// outside, "; "-separated; 6 significant digits); empty when x is inside.
  [[nodiscard]] std::string outside(const CorrectionPoint& x) const;
};

/// \brief Throws InvalidArgument unless theta has the form's parameter count and every entry is finite and
/// inside the form's bounds [lower_bounds()[k], upper_bounds()[k]] (bounds included), outside which omega
/// may be zero, negative or NaN (e.g. lambda = 0 in exp_plateau). The message names the parameter, its value
/// and the allowed range.
void check_parameters(const CorrectionForm& form, std::span<const double> theta);

/// What to do with a point outside the validity box.
enum class ValidityPolicy {
  clamp,   ///< evaluate on the box edge (default); the caller can ask whether it happened
  strict,  ///< throw OutOfValidity naming the coordinate, its value and the box
};

/// Where a model came from. Free text fields are stored as given.
struct Provenance {
  std::string campaign;          ///< campaign or data set the fit used ("none" for placeholders)
  std::string software_version;  ///< ssdrag version that produced the model
  std::string created;           ///< ISO 8601 date-time of the fit, or empty
  std::string note;              ///< anything a reader must know (e.g. "uncalibrated placeholder")
  double residual = 0.0;         ///< fit residual: weighted RMS of (omega_fit - omega_data) / sem [-]
  std::vector<std::string> runs; ///< run files (with case hashes) the fit used
  /// The distinct material descriptions of those runs, as ssdrag-calibrate reads them (the cases' particle
  /// materials and contact law): one entry when the runs agree, more only for a fit that allowed mixed
  /// materials. Empty when not known (hand-written models, older model files).
  std::vector<std::string> materials;
  // How good the fit is, for programs comparing models (empty when not known, e.g. a hand-written model):
  std::optional<std::size_t> points;           ///< data points fitted
  std::optional<double> reduced_chi2;          ///< chi^2 / (points - parameters)
  std::optional<double> cv_leave_one_run_out;  ///< weighted RMS of held-out residuals (in sems), runs left out
  std::optional<double> cv_leave_one_ratio_out;  ///< the same, size ratios left out
};

/// \brief A correction form with its parameters, validity box and provenance. Immutable after construction
/// apart from the policy; evaluation is const and thread-safe.
class CorrectionModel {
 public:
  /// Throws InvalidArgument if theta does not pass check_parameters (length, finite, inside the form's
  /// bounds), or if the box is empty or not finite where it matters.
  /// A coverage, when given, must be valid (Coverage::validate) and lie inside the box.
  CorrectionModel(const CorrectionForm& form, std::vector<double> theta, ValidityBox box,
                  Provenance provenance = {}, std::vector<double> covariance = {},
                  std::optional<Coverage> coverage = std::nullopt);

  [[nodiscard]] const CorrectionForm& form() const { return *form_; }
  [[nodiscard]] std::span<const double> parameters() const { return theta_; }
  [[nodiscard]] const ValidityBox& validity() const { return box_; }
  [[nodiscard]] const Provenance& provenance() const { return provenance_; }
  /// Row-major parameter covariance (parameter_count()^2 entries), or empty when not known.
  [[nodiscard]] std::span<const double> covariance() const { return covariance_; }
  /// Where in the box the fit had data; empty for a model that does not say (e.g. hand-written).
  [[nodiscard]] const std::optional<Coverage>& coverage() const { return coverage_; }

  [[nodiscard]] ValidityPolicy policy() const { return policy_; }
  void set_policy(ValidityPolicy policy) { policy_ = policy; }

  /// \brief omega at a point, with the model's validity policy applied.
  /// Throws InvalidArgument for NaN or impossible inputs (delta_star <= 0, ratio < 1, alpha_s outside
  /// [0, 1)), OutOfValidity in strict mode outside the box. `clamped` (optional) reports a clamp.
  [[nodiscard]] double omega(const CorrectionPoint& x, bool* clamped = nullptr) const;

  /// \brief Whether omega at x rests on the model's data: for a model with a coverage Coverage::covers(x)
  /// (which lies inside the validity box; a Delta* within 1e-9 of its first or last node counts, although
  /// omega there is clamped by that much), for a model without one whether x is inside the box. Inputs
  /// checked as by omega(); the policy does not apply (strict mode does not throw here).
  [[nodiscard]] bool covers(const CorrectionPoint& x) const;

 private:
  const CorrectionForm* form_;
  std::vector<double> theta_;
  ValidityBox box_;
  Provenance provenance_;
  std::vector<double> covariance_;
  std::optional<Coverage> coverage_;
  ValidityPolicy policy_ = ValidityPolicy::clamp;
};

}  // namespace ssdrag
