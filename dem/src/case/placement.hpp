#pragma once
/// \file placement.hpp
/// \brief What both stream placements (stream.cpp, relaxed_stream.cpp) do alike: find the obstacles that can
/// touch the box, test a sphere against them, number the spheres by height, and state the fraction reached.
/// Internal to dem/src/case.
#include <algorithm>
#include <numbers>
#include <vector>

#include "dem/case/stream.hpp"

namespace ssdrag::dem::placement {

/// The obstacles a sphere of diameter d with its centre in [lo, hi] can touch (checked by brute force later;
/// there are few).
inline std::vector<Obstacle> obstacles_near(const std::vector<Obstacle>& obstacles, const Vec3& lo, const Vec3& hi,
                                            double d) {
  std::vector<Obstacle> near;
  for (const auto& o : obstacles) {
    const double reach = 0.5 * (o.diameter_m + d);
    if (o.centre_m.x + reach > lo.x && o.centre_m.x - reach < hi.x && o.centre_m.y + reach > lo.y &&
        o.centre_m.y - reach < hi.y && o.centre_m.z + reach > lo.z && o.centre_m.z - reach < hi.z) {
      near.push_back(o);
    }
  }
  return near;
}

/// True if a sphere of diameter d at p overlaps one of `near`.
inline bool hits_obstacle(const Vec3& p, const std::vector<Obstacle>& near, double d) {
  for (const auto& o : near) {
    const Vec3 q = o.centre_m - p;
    const double reach = 0.5 * (o.diameter_m + d);
    if (dot(q, q) < reach * reach) return true;
  }
  return false;
}

/// Numbered by height (ties, practically never, by y, x): whatever visits a range of heights of the stream (a
/// control volume, the neighbourhood of the big sphere) touches a few stretches of the arrays instead of all.
inline void sort_by_height(std::vector<Vec3>& centres) {
  std::sort(centres.begin(), centres.end(), [](const Vec3& a, const Vec3& b) {
    return a.z != b.z ? a.z < b.z : a.y != b.y ? a.y < b.y : a.x < b.x;
  });
}

/// count x sphere volume / box volume.
inline double achieved_fraction(const StreamBox& box, std::size_t count) {
  const Vec3 e = box.hi_m - box.lo_m;
  const double d = box.diameter_m;
  return static_cast<double>(count) * (std::numbers::pi / 6.0 * d * d * d) / (e.x * e.y * e.z);
}

}  // namespace ssdrag::dem::placement
