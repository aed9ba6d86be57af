#pragma once
/// \file history.hpp
/// \brief Per-contact history storage, keyed by particle pair, kept contiguous and aligned with the
/// neighbour pair list (LAMMPS keeps its shear history beside the neighbour list in the same way).
///
/// Keys are (i << 32) | j with internal indices i < j, sorted ascending. When the pair list is rebuilt,
/// values are carried over by one merge pass over the two sorted key lists; when particles are removed,
/// keys are remapped through the (order-preserving) index map, so they stay sorted.
#include <cstdint>
#include <span>
#include <vector>

#include "dem/vec3.hpp"

namespace ssdrag::dem::contact {

constexpr std::uint64_t pair_key(std::uint32_t i, std::uint32_t j) {
  return (static_cast<std::uint64_t>(i) << 32) | static_cast<std::uint64_t>(j);
}
constexpr std::uint32_t key_first(std::uint64_t k) { return static_cast<std::uint32_t>(k >> 32); }
constexpr std::uint32_t key_second(std::uint64_t k) { return static_cast<std::uint32_t>(k & 0xffffffffu); }

class ContactHistory {
 public:
  /// Spring per pair, aligned with the pair list.
  [[nodiscard]] std::vector<Vec3>& spring() { return spring_; }
  [[nodiscard]] const std::vector<Vec3>& spring() const { return spring_; }

  /// Sets size n with zero springs.
  void reset(std::size_t n) { spring_.assign(n, Vec3{}); }

  /// \brief Moves the values from the old sorted key list to the new sorted key list; new pairs start at 0.
  void carry_over(std::span<const std::uint64_t> old_keys, std::span<const std::uint64_t> new_keys);

 private:
  std::vector<Vec3> spring_;
  std::vector<Vec3> scratch_;
};

}  // namespace ssdrag::dem::contact
