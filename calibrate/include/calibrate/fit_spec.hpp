#pragma once
/// \file fit_spec.hpp
/// \brief A fit spec: everything that controls a calibration, from a TOML file and/or the command line.
///
/// \code{.toml}
/// [fit]
/// forms = ["filtered", "exp_plateau"]   # default: every registered form
/// seed = 1
/// starts = 6                            # local starts (global optimum, initial guess, random)
/// global = "GN_DIRECT_L"                # or "GN_MLSL_LDS" (with the local algorithm inside), or "none"
/// local = "LD_SLSQP"                    # or "LD_LBFGS", "LN_BOBYQA"
/// global_max_evals = 0                  # 0: 400 x parameters
/// local_max_evals = 4000
/// scale_covariance = true               # covariance times reduced chi-square
/// rank_by = "aic"                       # aic, aicc, bic, cv_run, cv_ratio
/// cross_validation = true
/// [fit.bounds.filtered]                 # per-form bound overrides, inside the form's own bounds
/// lambda = [0.1, 5.0]
/// [bootstrap]
/// replicates = 200                      # 0: no bootstrap (bands from the covariance instead)
/// block_length = 0                      # 0: round(w^(1/3))
/// level = 0.95
/// [exclude]
/// runs = ["r15_a.h5"]                   # substrings of run paths
/// ratios = [15.0]
/// delta_star_min = 1.0                  # also delta_star_max, alpha_s_min, alpha_s_max
/// max_relative_sem = 0.5
/// max_edge_over_stream_width = 1.0      # CV edges wider than the stream ([stream].width) are excluded
/// min_steady_windows = 2
/// require_same_materials = true
/// skip_invalid_points = false           # true: bad points become exclusions instead of errors
/// sem_floor_relative = 0.01             # optional: sem >= 0.01 omega (each raise is reported)
/// [provenance]
/// campaign = "paper-cases-2026"
/// note = "..."
/// \endcode
/// Unknown keys and wrong types are errors naming the file and key.
#include <filesystem>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "calibrate/bootstrap.hpp"
#include "calibrate/dataset.hpp"
#include "calibrate/fit.hpp"
#include "calibrate/selection.hpp"

namespace ssdrag::calibrate {

struct FitSpec {
  std::vector<std::string> forms;  ///< empty: every registered form
  FitOptions fit;                  ///< bounds here are ignored; see form_bounds
  std::map<std::string, std::vector<std::pair<std::string, std::pair<double, double>>>> form_bounds;
  BootstrapOptions bootstrap;
  ExclusionRules exclude;
  RankBy rank_by = RankBy::aic;
  bool cross_validation = true;
  std::string campaign = "ssdrag-calibrate";
  std::string note;

  /// The fit options for one form (its bound overrides applied).
  [[nodiscard]] FitOptions options_for(std::string_view form) const;
};

/// Parses spec text into `spec` (keys present override what is there). Throws SpecError.
void parse_fit_spec(std::string_view toml_text, std::string_view origin, FitSpec& spec);
/// Reads a spec file into `spec`.
void load_fit_spec(const std::filesystem::path& path, FitSpec& spec);

}  // namespace ssdrag::calibrate
