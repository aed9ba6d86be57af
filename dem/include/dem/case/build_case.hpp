#pragma once
/// \file build_case.hpp
/// \brief From a checked case (case_spec.hpp) to the engine's SimulationSetup: particles in a fixed order,
/// the stream placed, the removal box, and the time-step check against the Hertz contact time.
///
/// Particle order and ids: the big particle (id 0), then the `[[particles]]` in file order (ids 1..P), then
/// the stream (ids P+1, ...). Fixed particles are therefore recorded big first, then the fixed `[[particles]]`
/// in file order.
#include <cstdint>
#include <string>
#include <vector>

#include "dem/case/case_spec.hpp"
#include "dem/setup.hpp"

namespace ssdrag::dem {

/// The time-step check: shortest Hertz contact time among the case's particle kinds at the largest expected
/// impact speed, and the largest step allowed (time.dt_fraction of it).
struct TimeStepCheck {
  double contact_time_s = 0.0;
  double impact_speed_m_s = 0.0;
  double allowed_step_s = 0.0;
  std::string pair;   ///< which pair of kinds gives the shortest contact, for messages
  bool ok = false;    ///< time.step <= allowed_step_s
  std::string message;  ///< when !ok: what is wrong and what step would do
};

/// Computes the check without throwing (Simulation::hertz_contact_time_s, Johnson 1985).
/// Throws CaseError only if no impact speed can be inferred (nothing moves and time.max_impact_speed is absent).
[[nodiscard]] TimeStepCheck check_time_step(const CaseSpec& c);

struct BuiltCase {
  SimulationSetup setup;
  std::vector<std::string> fixed_names;  ///< "big", "particles[3]", ... in recording order
  std::vector<std::uint64_t> fixed_ids;
  std::uint64_t stream_count = 0;        ///< 0 without a stream
  double stream_target_fraction = 0.0;
  double stream_achieved_fraction = 0.0;  ///< count * sphere volume / box volume
  Vec3 stream_lo_m{}, stream_hi_m{};
  TimeStepCheck time_step;
  std::uint64_t steps = 0;                     ///< round(end / step)
  std::vector<std::uint64_t> snapshot_steps;   ///< round(t / step) for each output.snapshot_times entry
};

/// Builds the setup. Throws CaseError (naming file and key) when the stream cannot reach its fraction, when
/// explicit particles overlap each other or the big one, when a particle lies outside an explicit
/// [domain] box, or when time.step is too large (the message says what step would do).
/// `threads` goes to SimulationSetup::threads.
[[nodiscard]] BuiltCase build_case(const CaseSpec& c, int threads = 1);

/// Rough peak memory of a run with n particles [bytes] (state, forces, neighbour lists, one snapshot copy and
/// the bare process), for `ssdrag-dem check`.
[[nodiscard]] double estimate_memory_bytes(std::uint64_t n_particles);

}  // namespace ssdrag::dem
