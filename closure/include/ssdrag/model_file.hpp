#pragma once
/// \file model_file.hpp
/// \brief Correction-model files (TOML) and the built-in default model.
///
/// Format (every key is required unless marked optional; unknown keys are errors):
/// \code{.toml}
/// [model]
/// form = "constant"                 # a registered correction form
/// parameters = [1.0]                # one number per form parameter, in the form's order
/// parameter_names = ["omega"]       # optional; if present must equal the form's names
/// covariance = [[0.0]]              # optional; n x n, row-major rows
/// [validity]                        # closed intervals [lo, hi]
/// delta_star = [1.0, 6.0]
/// ratio = [5.0, 15.0]
/// alpha_s = [0.0, 0.6]
/// [coverage]                        # optional: where in the box the fit had data (ssdrag/coverage.hpp)
/// delta_star = [1.0, 2.0, 6.0]      # nodes, strictly ascending; one entry per node in each array below
/// alpha_s_min = [0.03, 0.06, 0.07]
/// alpha_s_max = [0.09, 0.17, 0.17]
/// ratio_min = [5.0, 5.0, 5.0]
/// ratio_max = [15.0, 15.0, 10.0]
/// [provenance]
/// campaign = "paper-2020"
/// software_version = "0.1.0"
/// residual = 0.0
/// created = "2026-12-13T00:00:00Z"  # optional
/// note = "..."                      # optional
/// runs = ["run_r5.h5 sha256:..."]   # optional
/// \endcode
/// Errors throw ModelFileError naming the file (or "<built-in default>") and the key.
#include <filesystem>
#include <span>
#include <string>
#include <string_view>

#include "ssdrag/correction.hpp"

namespace ssdrag {

/// Parses model-file text; `origin` names it in error messages.
CorrectionModel parse_model(std::string_view toml_text, std::string_view origin);
/// Reads and parses a model file.
CorrectionModel load_model(const std::filesystem::path& path);
/// How format_model's text begins (then " (written by ssdrag VERSION)"): tells ssdrag's model files from others.
inline constexpr std::string_view model_file_header = "# ssdrag correction model";
/// The model-file text of a model (round-trips through parse_model). ModelFileError for a validity box from
/// delta_star = 0 (the default ValidityBox's open end), which a model file cannot hold.
std::string format_model(const CorrectionModel& model);
/// Writes a model file atomically (temporary file in the same directory, fsync, rename); ModelFileError naming
/// the file and the system's reason if it cannot, or format_model's.
void save_model(const CorrectionModel& model, const std::filesystem::path& path);

/// The model built into the library from data/models/default.toml (parsed once, thread-safe).
const CorrectionModel& default_model();
/// The text of the built-in default model file.
std::string_view default_model_text();

/// The names of the models built into the library: "default" (default_model()) and "dense"
/// (data/models/dense.toml: the reference and dense DEM campaigns fitted together, for cells up to
/// alpha_s = 0.47, where the default clamps at 0.27; data/models/README.md).
std::span<const std::string_view> built_in_model_names();
/// A built-in model by name (parsed once, thread-safe); UnknownName naming the valid ones otherwise.
const CorrectionModel& built_in_model(std::string_view name);
/// The text of the built-in dense model file.
std::string_view dense_model_text();

}  // namespace ssdrag
