#pragma once
/// \file relaxed_stream.hpp
/// \brief Dense streams (`stream.placement = "relaxed"`): random spheres placed too small, pushed apart until
/// none overlaps, then shaken by hard-sphere Monte Carlo -- for solid fractions that random sequential
/// addition (stream.hpp) cannot reach (it jams near 0.38 in the bulk, and a lattice melts far too slowly).
///
/// Recipe (reproducible from the seed on every platform: only +, -, *, /, sqrt and comparisons):
/// 1. Random sequential addition (place_stream, the same seed) of the requested count of spheres of a smaller
///    diameter d' = d min(1, (0.25 / fraction)^(1/3)), a fraction it reaches easily even in small boxes,
///    centres in the same region as the d spheres' (the box shrunk by d / 2) and kept d / 2 clear of the
///    obstacles' surfaces.
/// 2. Relaxation sweeps at diameter d: each sphere in turn is moved by each overlap it has with a neighbour
///    along their line of centres (the whole overlap at once: 3.4x fewer sweeps than half of it at 0.45),
///    pushed out of the obstacles, and clamped into the box, until no pair is closer than d.
/// 3. `sweeps` hard-sphere Monte Carlo sweeps: each sphere in turn is moved by a uniform random displacement in
///    a cube of half-edge delta, accepted if it overlaps nothing and stays in the box; delta adapts after each
///    sweep towards 30-50 % acceptance. They loosen the contacts the relaxation leaves (a shell of
///    neighbours at ~d: the pair distribution's first 0.02 d bin ~16 at fraction 0.45 after relaxation, ~8
///    after 200 sweeps; an equilibrium hard-sphere fluid has ~4.5, Carnahan-Starling).
/// The result is random, homogeneous and isotropic but not an equilibrium hard-sphere fluid; it is sorted by z
/// (ties y, x) like place_stream's. Randomness: the RSA's, then one std::mt19937_64(seed + 1) for the Monte
/// Carlo (x, y, z per proposal, unit_interval of stream.hpp).
#include <cstdint>
#include <string>
#include <vector>

#include "dem/case/stream.hpp"

namespace ssdrag::dem {

/// The largest fraction the relaxed placement accepts: above it the relaxed spheres touch in a near-rigid
/// network (the Monte Carlo step shrinks to ~0 at 0.55 in tests) and relaxing takes thousands of sweeps.
inline constexpr double max_relaxed_solid_fraction = 0.50;
/// Monte Carlo sweeps by default.
inline constexpr std::uint64_t default_relaxed_sweeps = 200;

struct RelaxationStats {
  double rsa_diameter_m = 0.0;       ///< d' of step 1
  std::uint64_t relaxation_sweeps = 0;
  std::uint64_t proposals = 0, accepted = 0;
  double final_step_m = 0.0;         ///< delta after the last Monte Carlo sweep
  std::string failure;               ///< why it did not complete (empty if it did)
};

/// Places the stream as described above. Never throws for an unreachable fraction: returns complete = false
/// (the case builder names stream.solid_fraction) if step 1 or 2 does not finish.
[[nodiscard]] StreamResult place_relaxed_stream(const StreamBox& box, const std::vector<Obstacle>& obstacles,
                                                std::uint64_t sweeps, RelaxationStats* stats = nullptr);

}  // namespace ssdrag::dem
