#pragma once
/// \file placement.hpp
/// \brief What both stream placements (stream.cpp, relaxed_stream.cpp) do alike: a grid of the spheres, the
/// obstacles that can touch the box and the test against them, numbering by height, the fraction reached.
/// Internal to dem/src/case.
#include <algorithm>
#include <cmath>
#include <cstddef>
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

/// Cells of edge >= min_cell (d: 27 cells hold every sphere that can overlap one) over the region of the
/// centres, with doubly linked lists of sphere indices, so that a sphere can also change cells; never many
/// more cells than spheres (a large, sparse box allocates no huge grid).
class SphereGrid {
 public:
  SphereGrid(const Vec3& lo, const Vec3& hi, double min_cell, std::size_t n) : lo_(lo) {
    const Vec3 e = hi - lo;
    const double ext[3] = {e.x, e.y, e.z};
    // Never many more cells than spheres; sized with IEEE arithmetic only, no libm (the cells decide the order
    // in which a sphere's neighbours push it, hence the last bits of its position).
    const double max_cells = 8.0 * static_cast<double>(n) + 4096.0;
    double cell = min_cell;
    const auto cells = [&](double c) {
      double k = 1.0;
      for (const double x : ext) k *= std::max(1.0, std::floor(x / c));
      return k;
    };
    while (cells(cell) > max_cells) cell *= 1.5;
    for (int a = 0; a < 3; ++a) {
      dim_[a] = std::max<long>(1, static_cast<long>(std::floor(ext[a] / cell)));
      inv_[a] = ext[a] > 0.0 ? static_cast<double>(dim_[a]) / ext[a] : 0.0;  // cells >= `cell` wide
    }
    head_.assign(static_cast<std::size_t>(dim_[0] * dim_[1] * dim_[2]), -1);
    next_.assign(n, -1);
    prev_.assign(n, -1);
    cell_.assign(n, 0);
  }

  [[nodiscard]] std::size_t cell_index(const Vec3& p, long c[3]) const {
    const double q[3] = {(p.x - lo_.x) * inv_[0], (p.y - lo_.y) * inv_[1], (p.z - lo_.z) * inv_[2]};
    for (int a = 0; a < 3; ++a) c[a] = std::clamp(static_cast<long>(q[a]), 0L, dim_[a] - 1);
    return static_cast<std::size_t>((c[2] * dim_[1] + c[1]) * dim_[0] + c[0]);
  }

  void insert(int i, const Vec3& p) {
    long c[3];
    const std::size_t to = cell_index(p, c);
    const auto k = static_cast<std::size_t>(i);
    cell_[k] = to;
    prev_[k] = -1;
    next_[k] = head_[to];
    if (head_[to] >= 0) prev_[static_cast<std::size_t>(head_[to])] = i;
    head_[to] = i;
  }

  /// Sphere i now sits at p: relinked if its cell changed.
  void moved(int i, const Vec3& p) {
    long c[3];
    const auto k = static_cast<std::size_t>(i);
    if (cell_index(p, c) == cell_[k]) return;
    if (prev_[k] >= 0) next_[static_cast<std::size_t>(prev_[k])] = next_[k];
    else head_[cell_[k]] = next_[k];
    if (next_[k] >= 0) prev_[static_cast<std::size_t>(next_[k])] = prev_[k];
    insert(i, p);
  }

  /// True if a sphere of diameter sqrt(d2) at p overlaps one of the grid other than `self` (-1: none); stops
  /// at the first (most RSA candidates fail).
  [[nodiscard]] bool overlaps(const Vec3& p, int self, const std::vector<Vec3>& centres, double d2) const {
    return any_near(p, [&](int q) {
      const Vec3 r = centres[static_cast<std::size_t>(q)] - p;
      return q != self && dot(r, r) < d2;
    });
  }

  /// f(j) for every sphere j in the 27 cells around p (p's own sphere included: callers skip it).
  template <class F>
  void for_near(const Vec3& p, F&& f) const {
    (void)any_near(p, [&](int q) {
      f(q);
      return false;
    });
  }

  /// pred(j) for the spheres j in the 27 cells around p until one returns true; whether one did.
  template <class Pred>
  [[nodiscard]] bool any_near(const Vec3& p, Pred&& pred) const {
    long c[3];
    (void)cell_index(p, c);
    for (long z = std::max(0L, c[2] - 1); z <= std::min(dim_[2] - 1, c[2] + 1); ++z)
      for (long y = std::max(0L, c[1] - 1); y <= std::min(dim_[1] - 1, c[1] + 1); ++y)
        for (long x = std::max(0L, c[0] - 1); x <= std::min(dim_[0] - 1, c[0] + 1); ++x)
          for (int q = head_[static_cast<std::size_t>((z * dim_[1] + y) * dim_[0] + x)]; q >= 0;
               q = next_[static_cast<std::size_t>(q)])
            if (pred(q)) return true;
    return false;
  }

 private:
  Vec3 lo_;
  double inv_[3] = {0, 0, 0};
  long dim_[3] = {1, 1, 1};
  std::vector<int> head_, next_, prev_;
  std::vector<std::size_t> cell_;
};

/// count x sphere volume / box volume.
inline double achieved_fraction(const StreamBox& box, std::size_t count) {
  const Vec3 e = box.hi_m - box.lo_m;
  const double d = box.diameter_m;
  return static_cast<double>(count) * (std::numbers::pi / 6.0 * d * d * d) / (e.x * e.y * e.z);
}

}  // namespace ssdrag::dem::placement
