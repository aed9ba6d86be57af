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

namespace {

/// Cells of edge >= d over the box; head/next linked lists of accepted sphere indices.
class CellGrid {
 public:
  CellGrid(const Vec3& lo, const Vec3& hi, double cell) : lo_(lo) {
    const Vec3 e = hi - lo;
    nx_ = std::max<long>(1, static_cast<long>(std::floor(e.x / cell)));
    ny_ = std::max<long>(1, static_cast<long>(std::floor(e.y / cell)));
    nz_ = std::max<long>(1, static_cast<long>(std::floor(e.z / cell)));
    inv_ = {static_cast<double>(nx_) / e.x, static_cast<double>(ny_) / e.y, static_cast<double>(nz_) / e.z};
    head_.assign(static_cast<std::size_t>(nx_ * ny_ * nz_), -1);
  }
  void cell_of(const Vec3& p, long& i, long& j, long& k) const {
    i = std::clamp(static_cast<long>((p.x - lo_.x) * inv_.x), 0L, nx_ - 1);
    j = std::clamp(static_cast<long>((p.y - lo_.y) * inv_.y), 0L, ny_ - 1);
    k = std::clamp(static_cast<long>((p.z - lo_.z) * inv_.z), 0L, nz_ - 1);
  }
  void insert(const Vec3& p, int index) {
    long i = 0, j = 0, k = 0;
    cell_of(p, i, j, k);
    const auto c = static_cast<std::size_t>((k * ny_ + j) * nx_ + i);
    if (next_.size() <= static_cast<std::size_t>(index)) next_.resize(static_cast<std::size_t>(index) + 1, -1);
    next_[static_cast<std::size_t>(index)] = head_[c];
    head_[c] = index;
  }
  /// True if a sphere of the grid's diameter at p overlaps one already inserted.
  [[nodiscard]] bool overlaps(const Vec3& p, const std::vector<Vec3>& centres, double d2) const {
    long i = 0, j = 0, k = 0;
    cell_of(p, i, j, k);
    for (long kk = std::max(0L, k - 1); kk <= std::min(nz_ - 1, k + 1); ++kk) {
      for (long jj = std::max(0L, j - 1); jj <= std::min(ny_ - 1, j + 1); ++jj) {
        for (long ii = std::max(0L, i - 1); ii <= std::min(nx_ - 1, i + 1); ++ii) {
          for (int q = head_[static_cast<std::size_t>((kk * ny_ + jj) * nx_ + ii)]; q >= 0;
               q = next_[static_cast<std::size_t>(q)]) {
            const Vec3 r = centres[static_cast<std::size_t>(q)] - p;
            if (dot(r, r) < d2) return true;
          }
        }
      }
    }
    return false;
  }

 private:
  Vec3 lo_;
  Vec3 inv_{};
  long nx_ = 1, ny_ = 1, nz_ = 1;
  std::vector<int> head_;
  std::vector<int> next_;
};

}  // namespace

StreamResult place_stream(const StreamBox& box, const std::vector<Obstacle>& obstacles) {
  StreamResult res;
  res.requested_count = stream_count(box);
  const double d = box.diameter_m;
  const double r = 0.5 * d;
  const Vec3 lo{box.lo_m.x + r, box.lo_m.y + r, box.lo_m.z + r};
  const Vec3 hi{box.hi_m.x - r, box.hi_m.y - r, box.hi_m.z - r};
  const Vec3 span = hi - lo;

  const std::vector<Obstacle> near = placement::obstacles_near(obstacles, lo, hi, d);

  // Cells of edge >= d (so 27 cells hold every possible neighbour), but never many more cells than spheres, so
  // that a large, sparse box does not allocate a huge grid.
  const Vec3 extent = box.hi_m - box.lo_m;
  const double max_cells = 8.0 * static_cast<double>(res.requested_count) + 4096.0;
  const double cell = std::max(d, std::cbrt(extent.x * extent.y * extent.z / max_cells));
  CellGrid grid(box.lo_m, box.hi_m, cell);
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
      if (grid.overlaps(p, res.centres_m, d2) || placement::hits_obstacle(p, near, d)) continue;
      grid.insert(p, static_cast<int>(res.centres_m.size()));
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
