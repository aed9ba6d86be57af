/// \file progress.cpp
/// \brief Progress line formatting and pacing.
#include "dem/io/progress.hpp"

#include <algorithm>
#include <cmath>

#include <unistd.h>

namespace ssdrag::dem::io {

std::string format_duration(double seconds) {
  if (!(seconds >= 0.0) || !std::isfinite(seconds)) return "--";
  const auto s = static_cast<long long>(std::llround(seconds));
  char buf[64];
  if (s >= 3600) {
    std::snprintf(buf, sizeof buf, "%lldh %02lldm", s / 3600, (s % 3600) / 60);
  } else if (s >= 60) {
    std::snprintf(buf, sizeof buf, "%lldm %02llds", s / 60, s % 60);
  } else {
    std::snprintf(buf, sizeof buf, "%llds", s);
  }
  return buf;
}

std::string format_progress(std::uint64_t step, std::uint64_t total_steps, double time_s, double steps_per_s) {
  const double pct = total_steps > 0 ? 100.0 * static_cast<double>(step) / static_cast<double>(total_steps) : 100.0;
  char rate[32] = "--";
  std::string eta = "--";
  if (steps_per_s > 0.0) {
    std::snprintf(rate, sizeof rate, "%.0f", steps_per_s);
    eta = format_duration(static_cast<double>(total_steps - std::min(step, total_steps)) / steps_per_s);
  }
  char buf[256];
  std::snprintf(buf, sizeof buf, "%5.1f %%  t = %.5f s  step %llu/%llu  %s steps/s  ETA %s", pct, time_s,
                static_cast<unsigned long long>(step), static_cast<unsigned long long>(total_steps), rate, eta.c_str());
  return buf;
}

Progress::Progress(std::uint64_t first_step, std::uint64_t total_steps, ProgressMode mode, std::FILE* out,
                   double plain_interval_s)
    : first_step_(first_step), total_(total_steps), mode_(mode), out_(out), interval_s_(plain_interval_s) {
  if (mode_ == ProgressMode::automatic) {
    mode_ = (out_ != nullptr && ::isatty(::fileno(out_)) != 0) ? ProgressMode::terminal : ProgressMode::plain;
  }
  if (out_ == nullptr) mode_ = ProgressMode::none;
  start_ = last_ = clock::now();
}

void Progress::print(std::uint64_t step, double time_s, bool final_line) {
  const double elapsed = std::chrono::duration<double>(clock::now() - start_).count();
  const double rate = elapsed > 0.0 ? static_cast<double>(step - first_step_) / elapsed : 0.0;
  const std::string line = format_progress(step, total_, time_s, rate);
  if (mode_ == ProgressMode::terminal) {
    std::fprintf(out_, "\r%s\033[K%s", line.c_str(), final_line ? "\n" : "");
  } else {
    std::fprintf(out_, "%s\n", line.c_str());
  }
  std::fflush(out_);
}

void Progress::update(std::uint64_t step, double time_s) {
  if (mode_ == ProgressMode::none) return;
  if ((++calls_ & 63U) != 0) return;
  const auto now = clock::now();
  const double since = std::chrono::duration<double>(now - last_).count();
  const double wanted = mode_ == ProgressMode::terminal ? 0.25 : interval_s_;
  if (since < wanted) return;
  last_ = now;
  print(step, time_s, false);
}

void Progress::finish(std::uint64_t step, double time_s) {
  if (mode_ == ProgressMode::none) return;
  print(step, time_s, true);
}

}  // namespace ssdrag::dem::io
