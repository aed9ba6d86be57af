#pragma once
/// \file small_grid.hpp
/// \brief The small free non-cruisers of an epoch build in a dense grid (cells 2 r_max + skin wide, counting
/// sort, positions copied in cell order so that queries read them contiguously): the pairs whose gap is
/// below h_i + h_j at the build, and, for re-references during the epoch, the particles near a point. Used
/// by the engine's builds and by the lazy half of the next build done ahead on another thread
/// (build_ahead.hpp).
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "dense_grid.hpp"

namespace ssdrag::dem::fast {

class SmallGrid {
 public:
  /// Bins the particles `ids`; x, y, z [m], radius_m and half_skin_m are indexed by particle (setup) index.
  /// r_max_m: the largest radius among them; skin_m: the epoch skin. Empty `ids`: an empty grid.
  void build(const std::vector<std::uint32_t>& ids, const double* x, const double* y, const double* z,
             const double* radius_m, const double* half_skin_m, double r_max_m, double skin_m);

  /// Appends the key (contact::pair_key, i < j) of every pair of the grid with
  /// |x_i - x_j| < r_i + r_j + h_i + h_j, each once. Without `settled`: found by the partner earlier in cell
  /// order (a half stencil), with the cut summed as ((r_i + r_j) + max(h)) + min(h), the order in which the
  /// partner with the larger h sums it below. With `settled` (by particle index): found by the partner with
  /// the larger h (ties: the lower index); a settled particle does not search, pairs of two settled ones are
  /// left out (their owner has them), and a settled partner is taken by the unsettled one whatever the two h;
  /// h_max_m must then be at least every particle's h. Either way the same pairs.
  void pairs(std::vector<std::uint64_t>& keys, const std::uint8_t* settled, double h_max_m) const {
    pairs(keys, settled, h_max_m, 0, size());
  }
  /// The same for the queries of the entries [q_begin, q_end) only (in cell order; the pairs of all ranges
  /// together are pairs()'s): so that two threads can share one search.
  void pairs(std::vector<std::uint64_t>& keys, const std::uint8_t* settled, double h_max_m, std::size_t q_begin,
             std::size_t q_end) const;
  /// Particles in the grid.
  [[nodiscard]] std::size_t size() const { return items_.size(); }

  /// Calls f(index) for every particle in the cells that the box q +- reach_m touches.
  template <class F>
  void for_near(const double q[3], double reach_m, F&& f) const {
    if (items_.empty()) return;
    std::int64_t lo[3], hi[3];
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::max<std::int64_t>(0, cell(q[a] - reach_m, a));
      hi[a] = std::min<std::int64_t>(dim_[a] - 1, cell(q[a] + reach_m, a));
      if (lo[a] > hi[a]) return;
    }
    for_entries_in_cells(start_.data(), dim_, lo, hi, [&](std::uint32_t e) { f(items_[e]); });
  }

  [[nodiscard]] double r_max_m() const { return r_max_; }

 private:
  /// The cell of coordinate q along axis a, clamped to [-1, dim] (a cast beyond int64's range is undefined).
  [[nodiscard]] std::int64_t cell(double q, int a) const {
    return cell_clamped(q, lo_[a], inv_cell_m_, dim_[a]);  // as build() bins
  }

  /// The cell a particle at coordinate q is binned in along axis a (build's expression; its queries use cell()).
  [[nodiscard]] std::int64_t bin(double q, int a) const {
    return std::min<std::int64_t>(dim_[a] - 1, cell_clamped(q, lo_[a], inv_cell_m_, dim_[a]));
  }
  void pairs_half_stencil(std::vector<std::uint64_t>& keys, std::size_t q_begin, std::size_t q_end) const;

  double cell_m_ = 1.0, inv_cell_m_ = 1.0, r_max_ = 0.0, h_top_ = 0.0, lo_[3] = {0, 0, 0};
  std::int64_t dim_[3] = {1, 1, 1};
  std::vector<std::uint32_t> start_, items_;   ///< CSR by cell; particle per entry
  std::vector<double> x_, y_, z_, r_, h_;      ///< per entry, in cell order
  std::vector<std::uint32_t> cell_of_;  ///< build scratch
};

}  // namespace ssdrag::dem::fast
