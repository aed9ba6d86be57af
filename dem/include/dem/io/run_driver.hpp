#pragma once
/// \file run_driver.hpp
/// \brief One DEM run from a case file to a run file: the loop behind `ssdrag-dem run`, with checkpoints,
/// resume and progress. Library code: never exits; errors are exceptions (CaseError, RunFileError,
/// ssdrag::InvalidArgument from the engine).
#include <cstdint>
#include <cstdio>
#include <optional>
#include <string>

#include "dem/case/build_case.hpp"
#include "dem/case/case_spec.hpp"
#include "dem/io/progress.hpp"

namespace ssdrag::dem::io {

struct RunOptions {
  std::string case_path;
  std::string output_path;
  int threads = 1;
  /// Continue from OUT.spool/checkpoint.bin if there is one (else start afresh, with a note).
  bool resume = false;
  /// Tests: stop after this many steps in total as if killed (spool left unsynced, no run file). 0: never.
  std::uint64_t stop_after_steps = 0;
  /// Overrides output.checkpoint_every.
  std::optional<std::uint64_t> checkpoint_every;
  ProgressMode progress = ProgressMode::automatic;
  std::FILE* log = stdout;          ///< case summary and notes (nullptr: silent)
  std::FILE* progress_out = stderr;
};

enum class RunResult { completed, stopped };

struct RunReport {
  RunResult result = RunResult::completed;
  std::uint64_t first_step = 0;  ///< 0, or the step resumed from
  std::uint64_t last_step = 0;
  double wall_s = 0.0;
  std::uint64_t particles = 0;   ///< at the start
};

/// The version string stored in run files.
[[nodiscard]] std::string software_version();

/// Prints what `ssdrag-dem check` prints: particle counts, achieved fraction, contact time and step check,
/// steps, removal box, memory estimate.
void print_case_summary(std::FILE* out, const CaseSpec& c, const BuiltCase& b);

/// Runs (or resumes) the case. The run file appears only when the run completes.
RunReport run_case(const RunOptions& options);

}  // namespace ssdrag::dem::io
