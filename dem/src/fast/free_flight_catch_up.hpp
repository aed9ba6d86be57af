#pragma once
/// \file free_flight_catch_up.hpp
/// \brief Brings lazy particles in free flight up to a step with the reference integrator's arithmetic: the
/// zero-force kicks (v += 0, w += 0: only turns -0 into +0), then one addition x += dt v per step and axis,
/// done as exact jumps within binades (detail/free_flight.hpp), lane by lane in vector registers: the cost per
/// particle does not grow with the steps caught up. Shared by the engine (FastSimulation) and the copy of the
/// stream's cruisers that a second thread samples (later_sampler.hpp): both give the bits of the reference
/// engine, whenever they catch up.
#include <cstddef>
#include <cstdint>
#include <vector>

namespace ssdrag::dem::fast {

/// Free-flight state by particle index: positions valid at step tp[i] [m, m/s, rad/s].
struct FreeFlightArrays {
  double *x, *y, *z, *vx, *vy, *vz, *wx, *wy, *wz;
  std::uint64_t* tp;
};

/// x[l] after n[l] additions x[l] += c[l] (each rounded: the loop's bits), for lanes l < m. Assumes the default
/// floating-point environment (round to nearest) and x not aliasing c; a NaN result may carry c's payload
/// where the loop keeps x's (IEEE leaves that open).
void repeated_add_lanes(double* x, const double* c, const std::uint64_t* n, std::size_t m);

/// Brings the particles `ids` (each listed once, every tp[i] < s) to step s, and sets their tp to s.
/// Returns the particle-steps advanced.
std::uint64_t advance_free_flight(const FreeFlightArrays& a, const std::vector<std::uint32_t>& ids, std::uint64_t s,
                                  double dt_s);
/// The same for ids[0, n) (a chunk of a longer list: caught up while its particles are in cache).
std::uint64_t advance_free_flight(const FreeFlightArrays& a, const std::uint32_t* ids, std::size_t n, std::uint64_t s,
                                  double dt_s);

}  // namespace ssdrag::dem::fast
