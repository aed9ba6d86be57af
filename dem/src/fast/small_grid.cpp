#include "small_grid.hpp"

#include <algorithm>
#include <cmath>

#include "dem/contact/history.hpp"

namespace ssdrag::dem::fast {

void SmallGrid::build(const std::vector<std::uint32_t>& ids, const double* x, const double* y, const double* z,
                      const double* radius_m, const double* half_skin_m, double r_max_m, double skin_m) {
  const std::size_t n = ids.size();
  items_.clear();
  start_.assign(2, 0);
  dim_[0] = dim_[1] = dim_[2] = 1;
  r_max_ = r_max_m;
  if (n == 0) return;
  double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
  for (const std::uint32_t i : ids) {
    const double q[3] = {x[i], y[i], z[i]};
    for (int a = 0; a < 3; ++a) { lo[a] = std::min(lo[a], q[a]); hi[a] = std::max(hi[a], q[a]); }
  }
  double hc = 2.0 * r_max_m + skin_m;
  const auto count_cells = [&]() {
    double c = 1.0;
    for (int a = 0; a < 3; ++a) c *= std::floor((hi[a] - lo[a]) / hc) + 1.0;
    return c;
  };
  // At most ~16 cells per particle: the non-cruisers of a build fill a small part of their box (d_b = 15 d_s:
  // ~3,000 in ~10^5 cells of the 64 n + 65,536 allowed until session 18), and the offsets of such a sparse grid
  // cost more to clear, sum and read (two per row of a query) than the few more candidates of wider cells:
  // one-thread d_b = 15 d_s, SmallGrid::build and ::pairs ~1,730 -> ~1,440 perf samples; d_b = 5 and 10 d_s
  // stay below the cap, the dense db15_f25 run the same. The cells only change the order in which pairs and
  // re-reference candidates are found (both sorted before use).
  while (count_cells() > 16.0 * static_cast<double>(n) + 4096.0) hc *= 1.5;
  cell_m_ = hc;
  inv_cell_m_ = 1.0 / hc;  // binning and queries: cell_clamped (dense_grid.hpp)
  for (int a = 0; a < 3; ++a) {
    lo_[a] = lo[a];
    dim_[a] = static_cast<std::int64_t>(std::floor((hi[a] - lo[a]) / hc)) + 1;
  }
  const auto coord = [&](double q, int a) { return bin(q, a); };
  cell_of_.resize(n);
  const auto ncell = static_cast<std::size_t>(dim_[0] * dim_[1] * dim_[2]);
  start_.assign(ncell + 1, 0);
  for (std::size_t k = 0; k < n; ++k) {
    const std::uint32_t i = ids[k];
    const std::int64_t c = (coord(z[i], 2) * dim_[1] + coord(y[i], 1)) * dim_[0] + coord(x[i], 0);
    cell_of_[k] = static_cast<std::uint32_t>(c);
    ++start_[static_cast<std::size_t>(c)];
  }
  // Counts in start_[c], summed in place to each cell's end (the running sum in a register: `start[c + 1] +=
  // start[c]` waits on the store of the step before), then every entry placed from the last particle back,
  // each cell's end counted down to its beginning: the CSR offsets and the order within a cell (ids order)
  // of a forward placement with a cursor copy, without the copy. Blocks of 16 empty cells (most of them: the
  // grid has up to ~60 cells per particle, ~30 at d_b = 15 d_s) are filled with the running sum at once
  // instead of summed one by one (the sum and the copy were ~4 % of a one-thread d_b = 15 d_s run).
  constexpr std::size_t kBlock = 16;
  std::uint32_t running = 0;
  std::size_t c = 0;
  for (; c + kBlock <= ncell; c += kBlock) {
    std::uint32_t any = 0;
    for (std::size_t b = 0; b < kBlock; ++b) any |= start_[c + b];
    if (any == 0) {
      for (std::size_t b = 0; b < kBlock; ++b) start_[c + b] = running;
    } else {
      for (std::size_t b = 0; b < kBlock; ++b) { running += start_[c + b]; start_[c + b] = running; }
    }
  }
  for (; c < ncell; ++c) { running += start_[c]; start_[c] = running; }
  start_[ncell] = static_cast<std::uint32_t>(n);
  items_.resize(n);
  for (std::size_t k = n; k-- > 0;) items_[--start_[cell_of_[k]]] = ids[k];
  x_.resize(n); y_.resize(n); z_.resize(n); r_.resize(n); h_.resize(n);
  h_top_ = 0.0;
  for (std::size_t e = 0; e < n; ++e) {
    const std::uint32_t j = items_[e];
    x_[e] = x[j]; y_[e] = y[j]; z_[e] = z[j]; r_[e] = radius_m[j]; h_[e] = half_skin_m[j];
    h_top_ = std::max(h_top_, h_[e]);
  }
}

// Each pair is found once, by its partner earlier in cell order (entry order): the rows from the query's own
// row on, in its own row only the entries after it. The cut no longer depends on which partner searches (and
// the query's reach covers every partner's h), so there is no ownership test per candidate and half the rows
// and candidates of the search by the larger h (session 18: SmallGrid::pairs was ~26 % of a one-thread
// d_b = 15 d_s run, ~9 rows and ~5 candidates per query for 0.16 pairs). The cut is summed in the order the
// partner with the larger h sums it in the other search, ((r_i + r_j) + max(h)) + min(h), and the squared
// distance does not depend on the sign of the difference: the same pairs, bit for bit.
void SmallGrid::pairs_half_stencil(std::vector<std::uint64_t>& keys, std::size_t q_begin, std::size_t q_end) const {
  const double pad = 1e-9 * cell_m_;
  const auto gap = [&](double v, std::int64_t c, int a) {  // distance from v to cell c's slab along axis a
    const double lo = lo_[a] + static_cast<double>(c) * cell_m_;
    return std::max({0.0, lo - v, v - (lo + cell_m_)});
  };
  for (std::size_t q = q_begin; q < std::min(q_end, items_.size()); ++q) {
    const std::uint32_t i = items_[q];
    const double xi = x_[q], yi = y_[q], zi = z_[q], ri = r_[q], hi_skin = h_[q];
    // Every partner's cut is at most r_i + r_max + h_i + h_top.
    const double cut_max = ri + r_max_ + hi_skin + h_top_;
    const double reach2 = (cut_max + pad) * (cut_max + pad);
    const std::int64_t x0 = std::max<std::int64_t>(0, cell(xi - cut_max - pad, 0));
    const std::int64_t x1 = std::min<std::int64_t>(dim_[0] - 1, cell(xi + cut_max + pad, 0));
    const std::int64_t y0 = std::max<std::int64_t>(0, cell(yi - cut_max - pad, 1));
    const std::int64_t y1 = std::min<std::int64_t>(dim_[1] - 1, cell(yi + cut_max + pad, 1));
    const std::int64_t z1 = std::min<std::int64_t>(dim_[2] - 1, cell(zi + cut_max + pad, 2));
    const std::int64_t yq = bin(yi, 1), zq = bin(zi, 2);  // the query's own row (as binned)
    const bool prune = y1 - y0 > 2 || z1 - zq > 1;
    for (std::int64_t z = zq; z <= z1; ++z) {
      const double gz = prune ? gap(zi, z, 2) : 0.0;
      for (std::int64_t y = z == zq ? yq : y0; y <= y1; ++y) {
        if (prune) {
          const double gy = gap(yi, y, 1);
          if (gy * gy + gz * gz >= reach2) continue;
        }
        const auto row = static_cast<std::size_t>((z * dim_[1] + y) * dim_[0]);
        const std::uint32_t end = start_[row + static_cast<std::size_t>(x1) + 1];
        // Own row: the entries after q (x0 <= q's cell <= x1); later rows: all of x0..x1.
        const std::uint32_t begin = z == zq && y == yq ? static_cast<std::uint32_t>(q + 1)
                                                       : start_[row + static_cast<std::size_t>(x0)];
        for (std::uint32_t e = begin; e < end; ++e) {
          const double hj = h_[e];
          const double ex = xi - x_[e], ey = yi - y_[e], ez = zi - z_[e];
          const double cut = ri + r_[e] + std::max(hi_skin, hj) + std::min(hi_skin, hj);
          if (ex * ex + ey * ey + ez * ez < cut * cut) {
            const std::uint32_t j = items_[e];
            keys.push_back(i < j ? contact::pair_key(i, j) : contact::pair_key(j, i));
          }
        }
      }
    }
  }
}

void SmallGrid::pairs(std::vector<std::uint64_t>& keys, const std::uint8_t* settled, double h_max_m,
                      std::size_t q_begin, std::size_t q_end) const {
  if (items_.size() < 2) return;
  if (settled == nullptr) {
    pairs_half_stencil(keys, q_begin, q_end);
    return;
  }
  // Queries in cell order: consecutive ones read the same rows of the grid and the same candidates.
  for (std::size_t q = q_begin; q < std::min(q_end, items_.size()); ++q) {
    const std::uint32_t i = items_[q];
    if (settled[i] != 0) continue;
    const double xi = x_[q], yi = y_[q], zi = z_[q], ri = r_[q], hi_skin = h_[q];
    // A pair is found by its partner with the larger h (ties: the lower index), whose cut is at most
    // r_i + r_max + 2 h_i; a settled partner is taken whatever its h: up to h_max. The cells and rows within
    // that cut of the particle (a row only if its y-z rectangle is; padded for the rounding of the binning).
    const double cut_max = ri + r_max_ + hi_skin + h_max_m;
    const double pad = 1e-9 * cell_m_;
    const double reach2 = (cut_max + pad) * (cut_max + pad);
    const std::int64_t x0 = std::max<std::int64_t>(0, cell(xi - cut_max - pad, 0));
    const std::int64_t x1 = std::min<std::int64_t>(dim_[0] - 1, cell(xi + cut_max + pad, 0));
    const std::int64_t y0 = std::max<std::int64_t>(0, cell(yi - cut_max - pad, 1));
    const std::int64_t y1 = std::min<std::int64_t>(dim_[1] - 1, cell(yi + cut_max + pad, 1));
    const std::int64_t z0 = std::max<std::int64_t>(0, cell(zi - cut_max - pad, 2));
    const std::int64_t z1 = std::min<std::int64_t>(dim_[2] - 1, cell(zi + cut_max + pad, 2));
    const auto gap = [&](double v, std::int64_t c, int a) {  // distance from v to cell c's slab along axis a
      const double lo = lo_[a] + static_cast<double>(c) * cell_m_;
      return std::max({0.0, lo - v, v - (lo + cell_m_)});
    };
    const bool prune = y1 - y0 > 2 || z1 - z0 > 2;  // only where corner rows can be skipped (a 3 x 3 block has none worth the test)
    for (std::int64_t z = z0; z <= z1; ++z) {
      const double gz = prune ? gap(zi, z, 2) : 0.0;
      for (std::int64_t y = y0; y <= y1; ++y) {
        if (prune) {
          const double gy = gap(yi, y, 1);
          if (gy * gy + gz * gz >= reach2) continue;
        }
        const auto row = static_cast<std::size_t>((z * dim_[1] + y) * dim_[0]);
        const std::uint32_t end = start_[row + static_cast<std::size_t>(x1) + 1];
        for (std::uint32_t e = start_[row + static_cast<std::size_t>(x0)]; e < end; ++e) {
          const double hj = h_[e];
          const std::uint32_t j = items_[e];
          if (settled[j] == 0) {
            if (hj > hi_skin) continue;
            if (hj == hi_skin && j <= i) continue;
          }
          const double ex = xi - x_[e], ey = yi - y_[e], ez = zi - z_[e];
          const double cut = ri + r_[e] + hi_skin + hj;
          if (ex * ex + ey * ey + ez * ez < cut * cut) keys.push_back(i < j ? contact::pair_key(i, j) : contact::pair_key(j, i));
        }
      }
    }
  }
}

}  // namespace ssdrag::dem::fast
