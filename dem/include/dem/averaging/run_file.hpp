#pragma once
/// \file run_file.hpp
/// \brief The averaging's part of the run file (HDF5): writing /averaging, /summary and /cv_samples, and
/// recomputing them from a finished run file with other windows, edges or rules (`ssdrag-dem average`).
/// The layout is documented in docs/averaging.md, the one place that describes it.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "dem/averaging/options.hpp"
#include "dem/averaging/windows.hpp"

namespace ssdrag::dem::averaging {

/// Where the CV fields of a recomputation come from.
enum class SampleSource {
  automatic,  ///< /cv_samples when it exists and has the requested edges, else the snapshots
  samples,    ///< /cv_samples (written by the on-the-fly averaging); error if absent or other edges
  snapshots,  ///< /snapshots/<k> (each snapshot is one sample)
};

/// How a refusal names the options that would avoid it, in the terms of the caller who gets it.
enum class OptionNaming {
  read_raw_series_parameters,  ///< read_raw_series' parameters (edges_m in metres, source), for its direct caller
  recompute_options,           ///< RecomputeOptions' members (edges in units of d_s + d_b), for recompute_from_run_file's
  flags,                       ///< `ssdrag-dem average`'s flags (--edges, --source snapshots)
};

/// Writes the results into an open HDF5 file (hid_t). Replaces /averaging and /summary if present (the new
/// groups are built under temporary names and then moved in); with `store_samples`, also writes the raw CV
/// samples as /cv_samples unless the file has them already; sets the root attributes d_s, d_b, ratio.
/// `source` is stored as the /averaging attribute `source`. RunFileError on failure.
void write_results(std::int64_t h5_file, const Config& config, const Results& results, const RawSeries& raw,
                   const std::string& source, bool store_samples);

/// Options of `ssdrag-dem average RUN.h5`; unset values come from the case stored in the run file.
struct RecomputeOptions {
  std::optional<double> window_s;
  std::optional<std::vector<double>> edges;  ///< units of d_s + d_b
  std::optional<std::uint64_t> sample_every; ///< thin /cv_samples to every n-th sample's step multiple
  std::optional<ForceNormalization> normalization;
  std::optional<double> steady_tolerance;
  std::optional<std::uint64_t> steady_trim;
  std::optional<std::uint64_t> block_min;
  SampleSource source = SampleSource::automatic;
  /// Refuse (InvalidArgument, before anything is written) a result for which the automatic source fell back
  /// to the snapshots because /cv_samples holds other edges, and in which no CV has a finite steady-mean
  /// omega: `ssdrag-dem average` sets it, so that such a run is not reported as all NaN with exit 0.
  bool refuse_fallback_without_omega = false;
  /// Name the options in messages as `ssdrag-dem average`'s flags (--window, --edges, --sample-every, --source),
  /// which it sets; else as these members (RecomputeOptions::window_s, ...), for a caller in code.
  bool named_as_flags = false;
  /// Write the result to this file (a copy of the run file with the new averaging) instead of in place.
  std::string output;
};

struct RecomputeReport {
  Config config;
  Results results;
  std::string source;          ///< "cv_samples" or "snapshots"
  std::uint64_t samples = 0;   ///< CV samples used
  std::vector<std::string> notes;  ///< warnings worth printing (few snapshots, partial windows, ...)
};

/// Reads the raw series of a run file: the force from /force/big and /force/contacts (interval means times
/// their step counts), the CV samples from /cv_samples or the snapshots, for `edges_m`. Its refusals (samples
/// asked for, absent or of other edges) name what would do as its own parameters by default ("edges_m =
/// [0.005, 0.01] m", the stored edges in metres, or "source = SampleSource::snapshots"); recompute_from_run_file
/// passes `naming` to have them named as its RecomputeOptions or as `ssdrag-dem average`'s flags. Edges in a
/// hint read back as the stored ones, so following it works.
[[nodiscard]] RawSeries read_raw_series(const std::string& path, const Config& config,
                                        const std::vector<double>& edges_m, SampleSource source,
                                        std::string& used_source,
                                        OptionNaming naming = OptionNaming::read_raw_series_parameters);

/// The configuration stored in a run file: its case text (root attribute case_toml) parsed by the case parser,
/// the time step and step count of the root attributes. CaseError / RunFileError on failure.
[[nodiscard]] Config config_from_run_file(const std::string& path);

/// Recomputes the averaging of a run file and writes it atomically: the run file is copied to
/// OUT.averaging-tmp, the new /averaging and /summary are written there, the copy is flushed, fsync'ed and
/// renamed over OUT (= options.output, or the run file itself). A crash leaves the old file intact.
RecomputeReport recompute_from_run_file(const std::string& path, const RecomputeOptions& options);

}  // namespace ssdrag::dem::averaging
