#pragma once
/// \file verlet_list.hpp
/// \brief The reference neighbour search: a Verlet pair list with a skin, built from a cell list for the
/// small particles and a direct check of every large particle against every other particle, rebuilt when
/// any particle has moved more than half the skin since the last build.
///
/// Large particles (radius > 2 x the smallest radius) are kept out of the cells, so the cell edge follows
/// the small particles and a big particle of any size ratio is still paired with everything within
/// R_big + R + skin. The pair list is sorted by key (i << 32 | j, i < j internal indices), so anything
/// summed in pair order does not depend on when the list was built. Pairs of two fixed particles are left
/// out (neither can move).
#include <cstdint>
#include <vector>

#include "dem/neighbor/cell_list.hpp"
#include "dem/particles.hpp"

namespace ssdrag::dem::neighbor {

class VerletList {
 public:
  /// \param skin_m the skin [m] (> 0)
  explicit VerletList(double skin_m = 0.0) : skin_(skin_m) {}

  /// \brief Rebuilds the pair list and the per-particle incidence lists from the current positions.
  void build(const Particles& p, int threads);

  /// \brief True if some particle moved more than skin/2 since the last build (then a pair could have come
  /// within contact range without being listed).
  [[nodiscard]] bool needs_rebuild(const Particles& p, int threads) const;

  /// \brief After Particles::compact: drops pairs with a removed particle, renumbers the rest (order is kept,
  /// so the list stays sorted). kept_pairs receives the old pair index of every surviving pair.
  void remove_particles(const std::vector<std::uint32_t>& old_to_new, std::vector<std::uint32_t>& kept_pairs);

  [[nodiscard]] std::size_t size() const { return keys_.size(); }
  [[nodiscard]] const std::vector<std::uint64_t>& keys() const { return keys_; }
  [[nodiscard]] const std::vector<std::uint32_t>& first() const { return first_; }
  [[nodiscard]] const std::vector<std::uint32_t>& second() const { return second_; }
  /// Incidence (CSR): the pairs of particle k are inc_pair()[inc_offset()[k] .. inc_offset()[k+1]), in
  /// ascending pair order; inc_side() is 0 where k is the pair's first particle, 1 where it is the second.
  [[nodiscard]] const std::vector<std::uint32_t>& inc_offset() const { return inc_offset_; }
  [[nodiscard]] const std::vector<std::uint32_t>& inc_pair() const { return inc_pair_; }
  [[nodiscard]] const std::vector<std::uint8_t>& inc_side() const { return inc_side_; }
  [[nodiscard]] double skin_m() const { return skin_; }
  [[nodiscard]] std::uint64_t builds() const { return builds_; }
  [[nodiscard]] std::size_t large_count() const { return large_.size(); }

 private:
  void build_incidence(std::size_t n);

  double skin_;
  std::uint64_t builds_ = 0;
  std::vector<std::uint64_t> keys_;
  std::vector<std::uint32_t> first_, second_;
  std::vector<std::uint32_t> inc_offset_, inc_pair_;
  std::vector<std::uint8_t> inc_side_;
  std::vector<double> ref_x_, ref_y_, ref_z_;  ///< positions at the last build
  // scratch, kept to avoid allocation
  std::vector<std::uint32_t> small_, large_;
  std::vector<std::uint8_t> is_large_;
  std::vector<std::vector<std::uint64_t>> per_thread_;
  CellList cells_;
};

}  // namespace ssdrag::dem::neighbor
