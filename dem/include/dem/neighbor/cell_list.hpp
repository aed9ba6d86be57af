#pragma once
/// \file cell_list.hpp
/// \brief A cell list on an unbounded domain: cubic cells of edge h, stored in a hash table sized to the
/// number of members, so memory does not depend on how far particles have scattered. Hash collisions only
/// add candidates (every candidate is distance-checked), so the query is a superset of the 27 neighbour
/// cells and never misses a member.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <span>
#include <vector>

namespace ssdrag::dem::neighbor {

class CellList {
 public:
  /// \brief Bins members (indices into x, y, z) into cells of edge cell_size_m [m].
  void build(std::span<const double> x, std::span<const double> y, std::span<const double> z,
             std::span<const std::uint32_t> members, double cell_size_m);

  /// \brief Calls f(j) once for every member j in the 3x3x3 cells around the point (x, y, z) (plus members
  /// of colliding cells). Each member is visited at most once.
  template <class F>
  void for_each_near(double x, double y, double z, F&& f) const {
    if (members_.empty()) return;
    const std::int64_t cx = cell_coord(x), cy = cell_coord(y), cz = cell_coord(z);
    std::array<std::uint32_t, 27> buckets{};
    int nb = 0;
    for (std::int64_t dx = -1; dx <= 1; ++dx)
      for (std::int64_t dy = -1; dy <= 1; ++dy)
        for (std::int64_t dz = -1; dz <= 1; ++dz) buckets[nb++] = bucket(cx + dx, cy + dy, cz + dz);
    std::sort(buckets.begin(), buckets.end());
    for (int b = 0; b < 27; ++b) {
      if (b > 0 && buckets[b] == buckets[b - 1]) continue;
      const std::uint32_t s = start_[buckets[b]], e = start_[buckets[b] + 1];
      for (std::uint32_t k = s; k < e; ++k) f(members_[k]);
    }
  }

  [[nodiscard]] double cell_size_m() const { return h_; }

 private:
  [[nodiscard]] std::int64_t cell_coord(double v) const {
    // Clamp far-away coordinates (a clamped cell only gathers more candidates, never fewer).
    const double c = std::floor(v * inv_h_);
    constexpr double kLimit = 4.0e18;
    if (!(c > -kLimit)) return static_cast<std::int64_t>(-kLimit);
    if (!(c < kLimit)) return static_cast<std::int64_t>(kLimit);
    return static_cast<std::int64_t>(c);
  }
  [[nodiscard]] std::uint32_t bucket(std::int64_t cx, std::int64_t cy, std::int64_t cz) const {
    std::uint64_t h = static_cast<std::uint64_t>(cx) * 0x9E3779B97F4A7C15ull;
    h ^= static_cast<std::uint64_t>(cy) * 0xC2B2AE3D27D4EB4Full + (h << 6) + (h >> 2);
    h ^= static_cast<std::uint64_t>(cz) * 0x165667B19E3779F9ull + (h << 6) + (h >> 2);
    h ^= h >> 29;
    return static_cast<std::uint32_t>(h & mask_);
  }

  double h_ = 1.0, inv_h_ = 1.0;
  std::uint64_t mask_ = 0;
  std::vector<std::uint32_t> start_;    ///< bucket b holds members_[start_[b] .. start_[b+1])
  std::vector<std::uint32_t> members_;
  std::vector<std::uint32_t> bucket_of_;
};

}  // namespace ssdrag::dem::neighbor
