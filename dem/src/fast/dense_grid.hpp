#pragma once
/// \file dense_grid.hpp
/// \brief The layout both build grids share (the cruisers' co-moving grid, cruiser_grid_view.hpp, and the
/// small non-cruisers' grid, small_grid.hpp): cells numbered (z * ny + y) * nx + x, their entries contiguous
/// in cell order (CSR offsets `start`, cells + 1), so that a row of cells x0..x1 is one range of entries.
#include <cmath>
#include <cstddef>
#include <cstdint>

namespace ssdrag::dem::fast {

/// A coordinate's cell along one axis, floor((q - lo) inv_cell_m), as a double (callers clamp it before the
/// conversion): the one expression both grids bin with and query with. A multiplication (the divisions were
/// ~6 % of a d_b = 15 d_s run) and monotone in q, so a query's cell range holds every entry within its reach.
[[nodiscard]] inline double cell_coordinate(double q, double lo, double inv_cell_m) {
  return std::floor((q - lo) * inv_cell_m);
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
