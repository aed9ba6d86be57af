#pragma once
/// \file free_flight_catch_up.hpp
/// \brief Brings lazy particles in free flight up to a step with the reference integrator's arithmetic: the
/// zero-force kicks (v += 0, w += 0: only turns -0 into +0), then one addition x += dt v per step and axis. A
/// vectorised loop of additions for short gaps, exact jumps within binades (detail/free_flight.hpp) for long
/// ones. Shared by the engine (FastSimulation) and the copy of the stream's cruisers that a second thread
/// samples (later_sampler.hpp): both give the bits of the reference engine, whenever they catch up.
#include <cstdint>
#include <vector>

namespace ssdrag::dem::fast {

/// Free-flight state by particle index: positions valid at step tp[i] [m, m/s, rad/s].
struct FreeFlightArrays {
  double *x, *y, *z, *vx, *vy, *vz, *wx, *wy, *wz;
  std::uint64_t* tp;
};

class FreeFlightCatchUp {
 public:
  /// Brings the particles `ids` (each listed once, every tp[i] < s; the list is reordered) to step s, and sets
  /// their tp to s. threads > 1 is used only for long catch-ups (>= 2^24 additions: a fork/join costs more
  /// than short ones). Returns the particle-steps advanced.
  std::uint64_t run(const FreeFlightArrays& a, std::vector<std::uint32_t>& ids, std::uint64_t s, double dt_s,
                    int threads);

 private:
  std::vector<std::uint32_t> gap_count_, sorted_gap_;  // scratch of the counting sort by gap
};

}  // namespace ssdrag::dem::fast
