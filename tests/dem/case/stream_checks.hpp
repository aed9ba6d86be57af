#pragma once
/// \file stream_checks.hpp
/// \brief What every placed stream must satisfy, checked by brute force (all pairs): each sphere wholly
/// inside the box, no two overlapping, none overlapping an obstacle. Shared by the stream placement tests.
#include <gtest/gtest.h>

#include <vector>

#include "dem/case/stream.hpp"

namespace ssdrag::dem::test {

inline void expect_valid(const StreamBox& box, const StreamResult& r, const std::vector<Obstacle>& obstacles = {}) {
  const double d = box.diameter_m, rad = 0.5 * d;
  for (std::size_t i = 0; i < r.centres_m.size(); ++i) {
    const Vec3& p = r.centres_m[i];
    ASSERT_GE(p.x - rad, box.lo_m.x); ASSERT_LE(p.x + rad, box.hi_m.x);
    ASSERT_GE(p.y - rad, box.lo_m.y); ASSERT_LE(p.y + rad, box.hi_m.y);
    ASSERT_GE(p.z - rad, box.lo_m.z); ASSERT_LE(p.z + rad, box.hi_m.z);
    for (std::size_t j = i + 1; j < r.centres_m.size(); ++j) {
      const Vec3 q = r.centres_m[j] - p;
      ASSERT_GE(dot(q, q), d * d) << "spheres " << i << " and " << j << " overlap";
    }
    for (const auto& o : obstacles) {
      const double reach = 0.5 * (o.diameter_m + d);
      const Vec3 q = o.centre_m - p;
      ASSERT_GE(dot(q, q), reach * reach) << "sphere " << i << " overlaps an obstacle";
    }
  }
}

}  // namespace ssdrag::dem::test
