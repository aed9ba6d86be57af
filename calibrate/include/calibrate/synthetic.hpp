#pragma once
/// \file synthetic.hpp
/// \brief Synthetic run files drawn from a known correction form, for tests and for trying the tool
/// before any DEM output exists. They follow the issue-4 layout and carry a case TOML text in the issue-3
/// format, so the reader takes the same paths as for real runs.
///
/// Per run (one per size ratio and replicate): CV edges Delta*_j (L = Delta*_j (d_s + d_b)); the CV's mean
/// small-phase fraction <alpha_s>_j = alpha_stream(r) / (1 + alpha_decay (Delta*_j - 1)) (the stream fills
/// less of a larger cube); `windows` windows of which the first `transient_windows` are transient (omega
/// raised by transient_factor, steady = 0) and the rest steady. Steady window values are
/// omega_true (1 + relative_noise e_t), e_t an AR(1) series with unit variance and lag-one correlation phi,
/// independent between edges, and not shared between runs. omega_mean is the steady mean, omega_sem the
/// block-averaging standard error (blocks of `sem_block` windows) or, with exact_sem, the exact standard
/// error of the mean of the AR(1) series.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "calibrate/run_file.hpp"

namespace ssdrag::calibrate {

struct SyntheticSpec {
  std::string form = "filtered";                 ///< registered form to draw from
  std::vector<double> theta;                     ///< its parameters (empty: the form's initial guess)
  std::vector<double> ratios{5.0, 10.0, 15.0};
  std::vector<double> stream_fraction{0.16, 0.10, 0.06};  ///< alpha_stream per ratio (last one repeats)
  double alpha_decay = 0.1;
  std::vector<double> delta_star{1.0, 1.25, 1.5, 2.0, 2.5, 3.0, 4.0, 5.0};
  std::size_t replicates = 1;                    ///< runs per ratio (different stream seeds)
  double d_small_m = 5.0e-4;
  std::size_t windows = 40;
  std::size_t transient_windows = 6;
  double transient_factor = 3.0;
  double window_s = 2.5e-3;
  double relative_noise = 0.05;
  double phi = 0.3;
  std::size_t sem_block = 4;
  bool exact_sem = false;
  std::uint64_t seed = 1;
  std::string material = "glass";                ///< material name in the case text
};

/// The runs of `spec`, in memory (path set to "synthetic_r<r>_<k>.h5"). Throws SpecError for a bad spec.
std::vector<RunData> make_synthetic_runs(const SyntheticSpec& spec);

/// The files write_synthetic_runs() writes into `directory` (one per ratio and replicate, in its order), for
/// checking them before any is written.
std::vector<std::filesystem::path> synthetic_run_files(const SyntheticSpec& spec,
                                                       const std::filesystem::path& directory);

/// make_synthetic_runs() then write_run_file() into `directory`; returns the paths written.
std::vector<std::string> write_synthetic_runs(const SyntheticSpec& spec, const std::string& directory);

}  // namespace ssdrag::calibrate
