/// \file averaging_observer.cpp
/// \brief The averaging as a run observer (see averaging_observer.hpp).
#include "averaging_observer.hpp"

#include <sstream>

#include "dem/averaging/options.hpp"
#include "dem/case/case_error.hpp"

namespace ssdrag::dem::apps {

std::optional<AveragingObserver> AveragingObserver::for_case(const CaseSpec& c, int threads) {
  std::optional<averaging::Config> cfg = averaging::config_from_case(c);
  if (!cfg) return std::nullopt;
  // A run that would end with no window is refused before it starts (here, not in config_from_case: a run
  // file of such a case can still be averaged again with a shorter window).
  if (cfg->window_count() == 0) {
    std::ostringstream where;
    where << c.file;
    if (c.averaging && c.averaging->window_line > 0) where << ":" << c.averaging->window_line;
    throw CaseError(where.str() + ": " +
                    averaging::window_longer_than_run(*cfg, "averaging.window", "", "averaging.window"));
  }
  // CV samples further apart than a window leave windows without one (omega NaN): refused here too, so that a
  // run file of such a case can still be averaged with another window or sampling.
  if (cfg->options.sample_every > cfg->window_steps()) {
    const int every_line = c.averaging ? c.averaging->sample_every_line : 0;
    const int line = every_line > 0 ? every_line : (c.averaging ? c.averaging->window_line : 0);
    throw CaseError(c.file + (line > 0 ? ":" + std::to_string(line) : std::string()) + ": " +
                    averaging::sample_every_longer_than_window(
                        *cfg, every_line > 0 ? "averaging.sample_every" : "averaging.sample_every (the default)",
                        "averaging.window"));
  }
  return std::optional<AveragingObserver>(std::in_place, std::move(*cfg), threads);
}

void AveragingObserver::after_step(std::uint64_t step, const io::EngineView& sim) {
  if (pipelined_ && !worker_) {
    // Samples the worker takes itself queue up to kLaterSamples (~1 MB each at most for the paper's cases):
    // the engine's thread waits only when the worker is that far behind.
    worker_ = std::make_unique<averaging::AveragingWorker>(*averager_, sim.samples_later() ? kLaterSamples : 2);
  }
  // config_from_case needs [big]: it is the first fixed particle (build_case's order).
  const Vec3 force = sim.fixed_force_N(0);
  const std::size_t contacts = sim.fixed_contacts(0);
  if (worker_) {
    worker_->add_step(step, force, contacts);
  } else {
    averager_->add_step(step, force, contacts);
  }
  // sample_due and config() read only the configuration, fixed at construction: safe while the worker runs.
  if (averager_->sample_due(step)) {
    // Only particles that can reach into the largest CV contribute (ControlVolumes::accumulate skips the
    // others), so the sample equals the one over all particles, bit for bit.
    const auto& cfg = averager_->config();
    const double half = 0.5 * cfg.edges_m().back();
    if (worker_ && sim.samples_later()) {
      // The worker takes the sample too (the fast engine leaves it the lazy particles): the engine's thread
      // goes on stepping.
      worker_->add_sample_later(step, sim.particles_near_later(cfg.centre_m, half));
      return;
    }
    if (worker_) {
      worker_->add_sample(step, sim.particles_near(cfg.centre_m, half));  // the worker keeps it
    } else {
      sim.particles_near(cfg.centre_m, half, near_);  // into the last sample's buffers
      averager_->add_sample(step, near_);
    }
  }
}

}  // namespace ssdrag::dem::apps
