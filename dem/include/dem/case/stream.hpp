#pragma once
/// \file stream.hpp
/// \brief The paper's stream: random non-overlapping placement of equal spheres in a box, reproducible from a
/// seed on every platform.
///
/// Random sequential addition: candidate centres are drawn uniformly in the box shrunk by one radius (every
/// sphere lies wholly inside the box) and accepted when they overlap no sphere placed before and no obstacle.
/// A cell grid of edge d makes each test look at 27 cells, so 60k spheres take a fraction of a second.
///
/// Randomness: std::mt19937_64 seeded with the seed, each coordinate from one 64-bit draw as
/// u = (draw >> 11) * 2^-53 in [0, 1), then lo + u * (hi - lo). Draw order: x, y, z per candidate. This
/// mapping is written out (std::uniform_real_distribution is implementation-defined), so a seed gives the
/// same stream with every standard library. The accepted centres are returned sorted by z (ties by y, then
/// x): particles at similar heights are near each other in the engines' arrays.
#include <cstdint>
#include <vector>

#include "dem/vec3.hpp"

namespace ssdrag::dem {

/// A sphere the stream must not overlap (the big particle, explicit particles).
struct Obstacle {
  Vec3 centre_m{};
  double diameter_m = 0.0;
};

struct StreamBox {
  Vec3 lo_m{}, hi_m{};  ///< the stream's box; spheres lie wholly inside
  double diameter_m = 0.0;
  double solid_fraction = 0.0;  ///< target: count = round(fraction * box volume / sphere volume)
  std::uint64_t seed = 1;
  std::uint64_t max_attempts = 100000;  ///< consecutive rejected candidates for one sphere before giving up
};

struct StreamResult {
  std::vector<Vec3> centres_m;
  double achieved_solid_fraction = 0.0;  ///< count * sphere volume / box volume
  std::uint64_t requested_count = 0;
  std::uint64_t attempts = 0;            ///< candidates drawn in all
  bool complete = false;                 ///< false: gave up after max_attempts rejections in a row
};

/// Number of spheres of diameter d for a fraction of a box of volume V: round(phi V / (pi d^3 / 6)).
[[nodiscard]] std::uint64_t stream_count(const StreamBox& box);

/// Places the stream. Never throws for an unreachable fraction: returns complete = false with the spheres
/// placed so far (the case builder turns that into a CaseError naming stream.solid_fraction).
[[nodiscard]] StreamResult place_stream(const StreamBox& box, const std::vector<Obstacle>& obstacles = {});

/// The uniform [0, 1) mapping used by place_stream (exposed for tests).
[[nodiscard]] constexpr double unit_interval(std::uint64_t draw) {
  return static_cast<double>(draw >> 11) * 0x1.0p-53;
}

}  // namespace ssdrag::dem
