#pragma once
/// \file cruiser_grid_view.hpp
/// \brief What the epoch builds read of the cruisers' co-moving grid (built by the engine's regrid: cells of
/// cruisers in the frame moving with v0, CSR in cell order with the positions copied per entry), and the
/// build's pairs of a non-cruiser with the cruisers. Shared by the engine and the lazy half of the next build
/// done ahead (build_ahead.hpp), so that both list the very same pairs.
#include <algorithm>
#include <cmath>
#include <cstdint>

#include "dense_grid.hpp"

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace ssdrag::dem::fast {

struct CruiserGridView {
  const std::uint32_t* start = nullptr;  ///< CSR offsets per cell (cells + 1)
  const std::uint32_t* items = nullptr;  ///< particle index per entry
  const double *x = nullptr, *y = nullptr, *z = nullptr, *r = nullptr;  ///< co-moving position, radius per entry
  const std::uint8_t* live = nullptr;  ///< per entry: still a cruiser; null: every entry is taken
  /// Per cell, a bit: the cell holds a live entry (null: not known, every row is read). Only with `live`.
  const std::uint64_t* live_cells = nullptr;
  double lo[3] = {0, 0, 0};
  double cell_m = 1.0;
  double inv_cell_m = 1.0;  ///< 1 / cell_m: the cell of a coordinate is floor((q - lo) inv_cell_m), as binned
  std::int64_t dim[3] = {1, 1, 1};
  bool empty = true;

  [[nodiscard]] std::int64_t cell(double q, int a) const {
    return cell_clamped(q, lo[a], inv_cell_m, dim[a]);  // callers clamp to [0, dim - 1]: as unclamped
  }

  /// f(j, x_j, y_j, z_j, r_j) for every (live) entry in the cells that the box (x, y, z) +- cut touches.
  template <class F>
  void for_near(double qx, double qy, double qz, double cut, F&& f) const {
    const double q[3] = {qx, qy, qz};
    std::int64_t c0[3], c1[3];
    if (cells_near(q, cut, c0, c1)) for_in_cells(c0, c1, f);
  }

  /// The cells c0..c1 (inclusive, per axis, clamped into the grid) that the box q +- cut touches; false when it
  /// touches none (or the grid is empty).
  bool cells_near(const double q[3], double cut, std::int64_t c0[3], std::int64_t c1[3]) const {
    if (empty) return false;
    for (int a = 0; a < 3; ++a) {
      c0[a] = std::max<std::int64_t>(0, cell(q[a] - cut, a));
      c1[a] = std::min<std::int64_t>(dim[a] - 1, cell(q[a] + cut, a));
      if (c0[a] > c1[a]) return false;
    }
    return true;
  }

  /// for_near's visit of the cells c0..c1 (inclusive, per axis, all within the grid; for_near's range).
  template <class F>
  void for_in_cells(const std::int64_t c0[3], const std::int64_t c1[3], F&& f) const {
    if (live_cells == nullptr) {
      for_entries_in_cells(start, dim, c0, c1, [&](std::uint32_t e) {
        if (live == nullptr || live[e] != 0) f(items[e], x[e], y[e], z[e], r[e]);
      });
      return;
    }
    // The rows whose cells c0..c1 hold no live entry are skipped (their entries would all be skipped): a grid
    // built once holds the stream's whole block, and what the builds query is mostly where the stream was
    // deflected or left (session 18, d_b = 15 d_s: 4.8 entries per query, 0.9 of them live, in 8.9 rows).
    for (std::int64_t zc = c0[2]; zc <= c1[2]; ++zc)
      for (std::int64_t yc = c0[1]; yc <= c1[1]; ++yc) {
        const auto row = static_cast<std::size_t>((zc * dim[1] + yc) * dim[0]);
        if (!any_bit(live_cells, row + static_cast<std::size_t>(c0[0]), row + static_cast<std::size_t>(c1[0]))) continue;
        const std::uint32_t end = start[row + static_cast<std::size_t>(c1[0]) + 1];
        for (std::uint32_t e = start[row + static_cast<std::size_t>(c0[0])]; e < end; ++e) {
          if (live[e] != 0) f(items[e], x[e], y[e], z[e], r[e]);
        }
      }
  }

  /// Whether any bit a..b (inclusive, a <= b) of the bit set `w` is set.
  [[nodiscard]] static bool any_bit(const std::uint64_t* w, std::size_t a, std::size_t b) {
    const std::size_t wa = a >> 6, wb = b >> 6;
    const std::uint64_t first = w[wa] & (~std::uint64_t{0} << (a & 63));
    const std::uint64_t last_mask = ~std::uint64_t{0} >> (63 - (b & 63));
    if (wa == wb) return (first & last_mask) != 0;
    if (first != 0) return true;
    for (std::size_t k = wa + 1; k < wb; ++k) if (w[k] != 0) return true;
    return (w[wb] & last_mask) != 0;
  }
};

/// The epoch build's pairs of non-cruiser a with the cruisers in the cells c0..c1 (cruiser_pairs_of's cells for
/// a's query, all within the grid: found here or beforehand, kernels::query_cells): the pair test and calls.
template <class Add>
void cruiser_pairs_in_cells(const CruiserGridView& g, const std::int64_t c0[3], const std::int64_t c1[3],
                            const double q[3], double r_a, double h_a, double skin_m, double margin_m, Add&& add) {
  const double skin_a = h_a + 0.5 * skin_m;
  g.for_in_cells(c0, c1, [&](std::uint32_t j, double jx, double jy, double jz, double rj) {
    const double ex = q[0] - jx, ey = q[1] - jy, ez = q[2] - jz;
    const double c2 = r_a + rj + skin_a + margin_m;
    if (ex * ex + ey * ey + ez * ez < c2 * c2) add(j);
  });
}

/// The epoch build's pairs of non-cruiser a (co-moving position q [m], radius r_a, half-skin h_a) with the
/// cruisers (h = skin/2; their grid positions are approximate: + margin): add(j) for each.
template <class Add>
void cruiser_pairs_of(const CruiserGridView& g, const double q[3], double r_a, double h_a, double skin_m,
                      double margin_m, double r_cruiser_max_m, Add&& add) {
  const double cut = r_a + r_cruiser_max_m + (h_a + 0.5 * skin_m) + margin_m;
  std::int64_t c0[3], c1[3];
  if (g.cells_near(q, cut, c0, c1)) cruiser_pairs_in_cells(g, c0, c1, q, r_a, h_a, skin_m, margin_m, add);
}

/// exit_step_from's step from its time t [steps] (negative: outside now, the step s itself).
inline std::uint64_t exit_step_of_time(double t, std::uint64_t s) {
  if (t > 1e18) return UINT64_MAX / 2;
  const auto k_steps = static_cast<std::uint64_t>(std::max(0.0, std::floor(t)));
  return s + (k_steps > 2 ? k_steps - 2 : 0);
}

/// Conservative: the first step at or after which a centre at x (step s) moving with constant velocity v
/// could be outside the box [lo, hi], minus a safety of 2 steps (s itself if it is outside now).
inline std::uint64_t exit_step_from(const double x[3], const double v[3], std::uint64_t s, const double lo[3],
                                    const double hi[3], double dt_s) {
  double t = 1e300;
  for (int a = 0; a < 3; ++a) {
    if (!(x[a] >= lo[a] && x[a] <= hi[a])) return s;
  }
#if defined(__SSE2__)
  // Branch-free (the signs of a deflected stream's velocities are a coin toss per particle, and the compiler
  // turns selects into branches): the face ahead and whether the axis counts (v > 0 or v < 0; not 0, -0 or
  // NaN) as bit masks, min_sd(ta, t) = ta < t ? ta : t = std::min(t, ta). The same quotients and minima.
  __m128d tt = _mm_set_sd(t);
  const __m128d zero = _mm_setzero_pd(), dtv = _mm_set_sd(dt_s);
  for (int a = 0; a < 3; ++a) {
    const __m128d va = _mm_set_sd(v[a]), xa = _mm_set_sd(x[a]);
    const __m128d pos = _mm_cmpgt_sd(va, zero), neg = _mm_cmplt_sd(va, zero);
    const __m128d face = _mm_or_pd(_mm_and_pd(pos, _mm_set_sd(hi[a])), _mm_andnot_pd(pos, _mm_set_sd(lo[a])));
    const __m128d ta = _mm_div_sd(_mm_sub_sd(face, xa), _mm_mul_sd(va, dtv));
    const __m128d use = _mm_or_pd(pos, neg);
    tt = _mm_or_pd(_mm_and_pd(use, _mm_min_sd(ta, tt)), _mm_andnot_pd(use, tt));
  }
  t = _mm_cvtsd_f64(tt);
#else
  for (int a = 0; a < 3; ++a) {
    if (v[a] > 0.0) t = std::min(t, (hi[a] - x[a]) / (v[a] * dt_s));
    if (v[a] < 0.0) t = std::min(t, (lo[a] - x[a]) / (v[a] * dt_s));
  }
#endif
  return exit_step_of_time(t, s);
}

}  // namespace ssdrag::dem::fast
