#pragma once
/// \file dataset.hpp
/// \brief Calibration data: one point per (run, CV edge) with steady windows, after the exclusion rules.
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "calibrate/run_file.hpp"
#include "ssdrag/correction.hpp"

namespace ssdrag::calibrate {

/// One measured omega.
struct DataPoint {
  std::size_t run = 0;     ///< index into Dataset::runs
  std::size_t edge = 0;    ///< CV edge index in the run file
  CorrectionPoint x;       ///< Delta*, r, <alpha_s>
  double omega = 0.0;      ///< steady-period mean omega (/summary/omega_mean)
  double sem = 0.0;        ///< its standard error as fitted (/summary/omega_sem, raised to the floor), > 0
  double sem_measured = 0.0;  ///< the run file's standard error before any floor
  std::vector<double> window_omega;  ///< the steady windows' omega, in time order (for the block bootstrap)
};

/// Rules that remove runs or points before fitting. Every removal is recorded as an Exclusion.
struct ExclusionRules {
  std::vector<std::string> runs;          ///< exclude runs whose path contains any of these substrings
  std::vector<double> ratios;             ///< exclude runs with r within 1e-6 (relative) of any of these
  std::optional<double> delta_star_min;   ///< exclude points with Delta* below
  std::optional<double> delta_star_max;   ///< ... above
  std::optional<double> alpha_s_min;      ///< exclude points with <alpha_s> below
  std::optional<double> alpha_s_max;      ///< ... above
  std::optional<double> max_relative_sem; ///< exclude points with sem / omega above
  /// Exclude points whose CV edge L exceeds this multiple of the stream's width (runs whose case text gives
  /// [stream].width): such a CV is not filled by the stream, the inhomogeneous situation of section 3.4 of
  /// Shah & Jalali (2020), which omega(Delta*, r, alpha_s) for a soaked big particle does not describe.
  std::optional<double> max_edge_over_stream_width;
  /// Raise each sem to at least this fraction of its omega (guards against a block-averaging sem that came
  /// out tiny from few blocks and would dominate the weights); every raise is recorded. Off when empty.
  std::optional<double> sem_floor_relative;
  std::size_t min_steady_windows = 2;     ///< a run with fewer steady windows is an error, not an exclusion
  bool require_same_materials = true;     ///< runs with different material descriptions are an error
  /// Turn the point errors (NaN or non-positive omega or sem, non-finite steady window, alpha_s outside
  /// [0, 1)) into exclusions with the same message. Off by default: bad data stop the fit.
  bool skip_invalid_points = false;
};

/// A run or point removed by a rule.
struct Exclusion {
  std::string run;                 ///< run file
  std::optional<std::size_t> edge; ///< empty when the whole run was excluded
  double delta_star = 0.0;         ///< the point's Delta* (0 for a whole run)
  std::string reason;              ///< the rule, with the value that triggered it
};

/// How Dataset::materials() names the materials of a run file that does not give them.
inline constexpr const char* unknown_materials = "unknown (the run file does not say)";
/// A run's material description as Dataset::materials() lists it (unknown_materials when it has none).
inline std::string material_description(const RunData& run) {
  return run.materials.empty() ? std::string(unknown_materials) : run.materials;
}

struct Dataset {
  std::vector<RunData> runs;
  std::vector<DataPoint> points;
  std::vector<Exclusion> exclusions;
  std::vector<Exclusion> adjustments;  ///< points kept but changed (sem raised to the floor), with the reason
  std::vector<std::string> notes;      ///< rules that could not be applied to a run, and why

  /// "file (edge k, Delta* = x)" for messages.
  [[nodiscard]] std::string describe(const DataPoint& p) const;
  /// The runs as a model's provenance names them ("file sha256:..."), in order: what a fit records and what
  /// tells whether a model is evaluated on the runs it was fitted to.
  [[nodiscard]] std::vector<std::string> provenance_runs() const;
  /// The runs' distinct material descriptions (RunData::materials), in the order the runs give them: one when
  /// they agree, more only when the rules allowed mixed materials; a run without one counts as
  /// unknown_materials. Empty when no run has one. What a fit records in its model file's provenance.
  [[nodiscard]] std::vector<std::string> materials() const;
  /// Distinct size ratios of the points, ascending (equal within 1e-6 relative).
  [[nodiscard]] std::vector<double> ratios() const;
  /// The validity box: the range of the points' Delta*, r and <alpha_s>.
  [[nodiscard]] ValidityBox range() const;
};

/// Builds the points from runs: applies the rules (recording each exclusion), then checks what is left.
/// Throws DataError naming the file and point for: a run without `min_steady_windows` steady windows; runs
/// whose materials differ when `require_same_materials`; NaN, infinite or non-positive omega or sem; a
/// non-finite steady window value; <alpha_s> outside [0, 1); no points left.
Dataset build_dataset(std::vector<RunData> runs, const ExclusionRules& rules);

/// read_run_file() on each path, then build_dataset().
Dataset load_dataset(const std::vector<std::string>& paths, const ExclusionRules& rules);

/// Equal size ratios (relative 1e-6).
bool same_ratio(double a, double b);

}  // namespace ssdrag::calibrate
