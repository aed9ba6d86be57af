#pragma once
/// \file run_file.hpp
/// \brief What calibration reads from one DEM run file (the HDF5 layout of issue 4), and a writer of the same
/// layout for synthetic runs (tests, and trying the tool before any DEM output exists).
///
/// Datasets read (shapes: w windows, m CV edges):
///   /averaging/edge [m] (CV edge L, metres; or in units of d_s + d_b when its `units` attribute is
///                    "1" or "d_s+d_b"; Delta* outside (0.1, 100] is an error pointing at the units)
///   /averaging/steady [w] (0/1, any integer or float type)
///   /averaging/omega [w,m]                          /averaging/alpha_s [w,m] (optional)
///   /averaging/t_start, /averaging/t_end [w] (optional)
///   /summary/omega_mean [m], /summary/omega_sem [m], /summary/alpha_s_mean [m]
///
/// The particle diameters (for Delta* = L / (d_s + d_b) and r = d_b / d_s) and the materials come from the
/// first of these that exists (all the metadata logic is in run_file.cpp, read_metadata()):
///   1. root attributes `d_s` and `d_b` [m] (aliases `diameter_small`, `diameter_big`), with optional string
///      attribute `materials` (any text identifying the materials; compared across runs verbatim);
///   2. the same attributes on a group `/case`;
///   3. the case TOML text stored as a root string attribute (`case`, aliases `case_toml`, `case_text`):
///      d_b = [big].diameter, d_s = [stream].diameter; the materials are the [materials.<name>] tables of
///      [big].material and [stream].material plus the [contact] table, as a canonical text.
/// The case hash is the SHA-256 of the case text when present, else of the whole file.
#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace ssdrag::calibrate {

/// The content of one run file that calibration uses.
struct RunData {
  std::string path;                 ///< file name as given (used in messages and provenance)
  std::string case_text;            ///< case TOML text, or empty when the file has none
  std::string case_hash;            ///< "sha256:<hex>" of the case text (or of the file when no case text)
  std::string metadata_source;      ///< where d_s, d_b came from ("root attributes", "/case group", "case TOML")
  std::string materials;            ///< canonical material description ("" when unknown)
  double d_small_m = 0.0;           ///< d_s [m]
  double d_big_m = 0.0;             ///< d_b [m]
  /// The stream's cross-section width [m] ([stream].width of the case text); empty when the file has none.
  std::optional<double> stream_width_m;
  std::vector<double> edge_m;       ///< CV edges L [m], size m
  std::vector<int> steady;          ///< per window, 0/1, size w
  std::vector<double> omega;        ///< per window and edge, row-major [w][m]
  std::vector<double> alpha_s;      ///< per window and edge [w][m]; empty when the file has none
  std::vector<double> t_start;      ///< [w] s; empty when absent
  std::vector<double> t_end;        ///< [w] s; empty when absent
  std::vector<double> omega_mean;   ///< steady-period mean omega per edge [m]
  std::vector<double> omega_sem;    ///< its standard error [m]
  std::vector<double> alpha_s_mean; ///< steady-period mean alpha_s per edge [m]

  [[nodiscard]] std::size_t windows() const { return steady.size(); }
  [[nodiscard]] std::size_t edges() const { return edge_m.size(); }
  [[nodiscard]] double ratio() const { return d_big_m / d_small_m; }
  [[nodiscard]] double delta_star(std::size_t edge) const { return edge_m[edge] / (d_small_m + d_big_m); }
};

/// Reads a run file. Throws DataError naming the file and the missing or malformed dataset or attribute.
/// Content checks (steady windows, finite omega) are made later by build_dataset(), which knows the
/// exclusion rules.
RunData read_run_file(const std::filesystem::path& path);

/// How write_run_file() writes a run.
struct RunWriteOptions {
  std::string note;                ///< root attribute `synthetic` when not empty (what generated the file)
  bool diameter_attributes = true; ///< root attributes `d_s`, `d_b`, `materials` (else only the case text)
  bool full_layout = true;         ///< also /averaging/alpha_b, u_s, u_b, F_dem, F_sy (placeholders, see below)
};

/// Writes `run` in the issue-4 layout with units attributes: the datasets listed above, the root attribute
/// `case` when case_text is not empty, and the options' extras. With full_layout, /averaging/F_sy is set to
/// 1 N/m^3 along -z and F_dem = omega F_sy, u_s = (0,0,-0.5) m/s, u_b = 0, alpha_b from the diameters'
/// big-particle volume over the cube (so the file is self-consistent, not physical). Overwrites the file.
void write_run_file(const RunData& run, const std::filesystem::path& path, const RunWriteOptions& options = {});

}  // namespace ssdrag::calibrate
