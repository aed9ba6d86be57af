/// \file stream.cpp
/// \brief Random sequential addition of equal spheres with a cell grid (see stream.hpp for the exact recipe).
#include "dem/case/stream.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include "placement.hpp"

namespace ssdrag::dem {

std::uint64_t stream_count(const StreamBox& box) {
  const Vec3 e = box.hi_m - box.lo_m;
  const double volume = e.x * e.y * e.z;
  const double sphere = std::numbers::pi / 6.0 * box.diameter_m * box.diameter_m * box.diameter_m;
  return static_cast<std::uint64_t>(std::llround(box.solid_fraction * volume / sphere));
}

StreamResult place_stream(const StreamBox& box, const std::vector<Obstacle>& obstacles) {
  StreamResult res;
  res.requested_count = stream_count(box);
  const double d = box.diameter_m;
  const double r = 0.5 * d;
  const Vec3 lo{box.lo_m.x + r, box.lo_m.y + r, box.lo_m.z + r};
  const Vec3 hi{box.hi_m.x - r, box.hi_m.y - r, box.hi_m.z - r};
  const Vec3 span = hi - lo;

  const std::vector<Obstacle> near = placement::obstacles_near(obstacles, lo, hi, d);
  placement::SphereGrid grid(lo, hi, d, static_cast<std::size_t>(res.requested_count));
  std::mt19937_64 rng(box.seed);
  const double d2 = d * d;
  res.centres_m.reserve(static_cast<std::size_t>(res.requested_count));
  res.complete = true;
  while (res.centres_m.size() < res.requested_count) {
    bool placed = false;
    for (std::uint64_t attempt = 0; attempt < box.max_attempts; ++attempt) {
      ++res.attempts;
      const double ux = unit_interval(rng());
      const double uy = unit_interval(rng());
      const double uz = unit_interval(rng());
      const Vec3 p{lo.x + ux * span.x, lo.y + uy * span.y, lo.z + uz * span.z};
      if (grid.overlaps(p, -1, res.centres_m, d2) || placement::hits_obstacle(p, near, d)) continue;
      grid.insert(static_cast<int>(res.centres_m.size()), p);
      res.centres_m.push_back(p);
      placed = true;
      break;
    }
    if (!placed) { res.complete = false; break; }
  }
  placement::sort_by_height(res.centres_m);
  res.achieved_solid_fraction = placement::achieved_fraction(box, res.centres_m.size());
  return res;
}

}  // namespace ssdrag::dem
