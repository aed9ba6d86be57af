#pragma once
/// \file progress.hpp
/// \brief The progress line of long runs: percent, simulated time, steps/s, ETA.
///
/// On a terminal the line is redrawn in place with a carriage return a few times a second; otherwise (a log
/// file, CI) a plain line is written every `plain_interval_s` seconds of wall time.
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <string>

namespace ssdrag::dem::io {

enum class ProgressMode { automatic, terminal, plain, none };

/// "1h 02m", "3m 05s", "42s", "--" for unknown.
[[nodiscard]] std::string format_duration(double seconds);

/// One progress line (no newline), e.g. " 42.0 %  t = 0.08400 s  step 336000/800000  5123 steps/s  ETA 1m 31s".
/// steps_per_s <= 0 prints "--" for the rate and the ETA.
[[nodiscard]] std::string format_progress(std::uint64_t step, std::uint64_t total_steps, double time_s,
                                          double steps_per_s);

class Progress {
 public:
  /// `first_step`: the step the run starts (or resumes) from, for the rate.
  Progress(std::uint64_t first_step, std::uint64_t total_steps, ProgressMode mode, std::FILE* out = stderr,
           double plain_interval_s = 30.0);
  /// Cheap when called every step: looks at the clock every 64 calls.
  void update(std::uint64_t step, double time_s);
  /// The last line (ends the carriage-return line on a terminal).
  void finish(std::uint64_t step, double time_s);
  [[nodiscard]] bool terminal() const { return mode_ == ProgressMode::terminal; }

 private:
  using clock = std::chrono::steady_clock;
  void print(std::uint64_t step, double time_s, bool final_line);
  std::uint64_t first_step_, total_;
  ProgressMode mode_;
  std::FILE* out_;
  double interval_s_;
  clock::time_point start_, last_;
  std::uint64_t calls_ = 0;
};

}  // namespace ssdrag::dem::io
