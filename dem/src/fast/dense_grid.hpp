#pragma once
/// \file dense_grid.hpp
/// \brief The layout both build grids share (the cruisers' co-moving grid, cruiser_grid_view.hpp, and the
/// small non-cruisers' grid, small_grid.hpp): cells numbered (z * ny + y) * nx + x, their entries contiguous
/// in cell order (CSR offsets `start`, cells + 1), so that a row of cells x0..x1 is one range of entries.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>

namespace ssdrag::dem::fast {

/// A coordinate's cell along one axis, floor((q - lo) inv_cell_m) clamped to [-1, dim]: the one expression both
/// grids bin with and query with. A multiplication (the divisions were ~6 % of a d_b = 15 d_s run) and monotone
/// in q, so a query's cell range holds every entry within its reach. Without std::floor (session 18: its
/// inlined SSE2 sequence, a conversion, a conversion back and a fix-up, was ~8 % of a one-thread d_b = 15 d_s
/// run): at or above 0 the conversion's truncation is the floor, and every value below 0 clamps to -1 -- the
/// same integers as the clamped floor, so the same cells.
[[nodiscard]] inline std::int64_t cell_clamped(double q, double lo, double inv_cell_m, std::int64_t dim) {
  const double c = (q - lo) * inv_cell_m;
  if (!(c >= 0.0)) return -1;
  return static_cast<std::int64_t>(std::min(c, static_cast<double>(dim)));
}

/// f(e) for every entry of the cells c0..c1 (inclusive, per axis; all within the grid), row by row.
template <class F>
void for_entries_in_cells(const std::uint32_t* start, const std::int64_t dim[3], const std::int64_t c0[3],
                          const std::int64_t c1[3], F&& f) {
  for (std::int64_t z = c0[2]; z <= c1[2]; ++z)
    for (std::int64_t y = c0[1]; y <= c1[1]; ++y) {
      const auto row = static_cast<std::size_t>((z * dim[1] + y) * dim[0]);
      const std::uint32_t end = start[row + static_cast<std::size_t>(c1[0]) + 1];
      for (std::uint32_t e = start[row + static_cast<std::size_t>(c0[0])]; e < end; ++e) f(e);
    }
}

}  // namespace ssdrag::dem::fast
