/// \file averaging_observer.cpp
/// \brief The averaging as a run observer (see averaging_observer.hpp).
#include "averaging_observer.hpp"

#include "dem/averaging/options.hpp"

namespace ssdrag::dem::apps {

std::optional<AveragingObserver> AveragingObserver::for_case(const CaseSpec& c) {
  std::optional<averaging::Config> cfg = averaging::config_from_case(c);
  if (!cfg) return std::nullopt;
  return AveragingObserver(std::move(*cfg));
}

void AveragingObserver::after_step(std::uint64_t step, const io::EngineView& sim) {
  // config_from_case needs [big]: it is the first fixed particle (build_case's order).
  averager_.add_step(step, sim.fixed_force_N(0), sim.fixed_contacts(0));
  if (averager_.sample_due(step)) {
    // Only particles that can reach into the largest CV contribute (ControlVolumes::accumulate skips the
    // others), so the sample equals the one over all particles, bit for bit.
    const auto& cfg = averager_.config();
    averager_.add_sample(step, sim.particles_near(cfg.centre_m, 0.5 * cfg.edges_m().back()));
  }
}

}  // namespace ssdrag::dem::apps
