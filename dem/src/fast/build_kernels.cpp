#include "build_kernels.hpp"

#include <cmath>
#include <limits>

#include "active_kernels.hpp"  // SSDRAG_DEM_CLONES

namespace ssdrag::dem::fast::kernels {

namespace {

/// cell_clamped (dense_grid.hpp) as selects on doubles and one conversion: (q - lo) inv below 0 (or NaN) is -1,
/// else the truncation of min(c, dim) -- the same integers (dim < 2^31, so int32 holds them).
[[gnu::always_inline]] inline std::int32_t cell32(double q, double lo, double inv, double dim) {
  const double c = (q - lo) * inv;
  const double m = c >= 0.0 ? (dim < c ? dim : c) : -1.0;
  return static_cast<std::int32_t>(m);
}

}  // namespace

SSDRAG_DEM_CLONES
void query_cells(std::size_t n, const double* __restrict qx, const double* __restrict qy,
                 const double* __restrict qz, const double* __restrict cut, const QueryGrid& g,
                 std::int32_t* __restrict c0, std::int32_t* __restrict c1, std::uint8_t* __restrict meets) {
  const double lo0 = g.lo[0], lo1 = g.lo[1], lo2 = g.lo[2], inv = g.inv_cell_m;
  const double d0 = static_cast<double>(g.dim[0]), d1 = static_cast<double>(g.dim[1]),
               d2 = static_cast<double>(g.dim[2]);
  const auto m0 = static_cast<std::int32_t>(g.dim[0] - 1), m1 = static_cast<std::int32_t>(g.dim[1] - 1),
             m2 = static_cast<std::int32_t>(g.dim[2] - 1);
  for (std::size_t k = 0; k < n; ++k) {
    const double c = cut[k];
    std::int32_t a0 = cell32(qx[k] - c, lo0, inv, d0), b0 = cell32(qx[k] + c, lo0, inv, d0);
    std::int32_t a1 = cell32(qy[k] - c, lo1, inv, d1), b1 = cell32(qy[k] + c, lo1, inv, d1);
    std::int32_t a2 = cell32(qz[k] - c, lo2, inv, d2), b2 = cell32(qz[k] + c, lo2, inv, d2);
    a0 = a0 > 0 ? a0 : 0; a1 = a1 > 0 ? a1 : 0; a2 = a2 > 0 ? a2 : 0;
    b0 = b0 < m0 ? b0 : m0; b1 = b1 < m1 ? b1 : m1; b2 = b2 < m2 ? b2 : m2;
    c0[3 * k] = a0; c0[3 * k + 1] = a1; c0[3 * k + 2] = a2;
    c1[3 * k] = b0; c1[3 * k + 1] = b1; c1[3 * k + 2] = b2;
    meets[k] = static_cast<std::uint8_t>((a0 <= b0) & (a1 <= b1) & (a2 <= b2));
  }
}

SSDRAG_DEM_CLONES
void exit_times(std::size_t n, const double* __restrict x, const double* __restrict y, const double* __restrict z,
                const double* __restrict vx, const double* __restrict vy, const double* __restrict vz,
                const double lo[3], const double hi[3], double dt_s, double* __restrict t) {
  const double lx = lo[0], ly = lo[1], lz = lo[2], hx = hi[0], hy = hi[1], hz = hi[2];
  for (std::size_t k = 0; k < n; ++k) {
    const bool inside = (x[k] >= lx && x[k] <= hx) & (y[k] >= ly && y[k] <= hy) & (z[k] >= lz && z[k] <= hz);
    double tt = 1e300;
    // exit_step_from's axes in its order: the face ahead, its quotient, the minimum where v > 0 or v < 0.
    {
      const double v = vx[k], q = (v > 0.0 ? hx : lx) - x[k], ta = q / (v * dt_s);
      tt = (v > 0.0 || v < 0.0) ? (ta < tt ? ta : tt) : tt;
    }
    {
      const double v = vy[k], q = (v > 0.0 ? hy : ly) - y[k], ta = q / (v * dt_s);
      tt = (v > 0.0 || v < 0.0) ? (ta < tt ? ta : tt) : tt;
    }
    {
      const double v = vz[k], q = (v > 0.0 ? hz : lz) - z[k], ta = q / (v * dt_s);
      tt = (v > 0.0 || v < 0.0) ? (ta < tt ? ta : tt) : tt;
    }
    t[k] = inside ? tt : -1.0;
  }
}

SSDRAG_DEM_CLONES
void speeds_relative(std::size_t n, const double* __restrict vx, const double* __restrict vy,
                     const double* __restrict vz, double v0x, double v0y, double v0z, double* __restrict u) {
  for (std::size_t k = 0; k < n; ++k) {
    const double dx = vx[k] - v0x, dy = vy[k] - v0y, dz = vz[k] - v0z;
    u[k] = std::sqrt(dx * dx + dy * dy + dz * dz);
  }
}

namespace {
constexpr std::size_t kLanes = 8;
}  // namespace

SSDRAG_DEM_CLONES
double min_value(std::size_t n, const double* __restrict x) {
  double m[kLanes];
  for (double& v : m) v = std::numeric_limits<double>::infinity();
  std::size_t k = 0;
  for (; k + kLanes <= n; k += kLanes) {
    for (std::size_t j = 0; j < kLanes; ++j) m[j] = x[k + j] < m[j] ? x[k + j] : m[j];
  }
  for (; k < n; ++k) m[0] = x[k] < m[0] ? x[k] : m[0];
  double r = m[0];
  for (std::size_t j = 1; j < kLanes; ++j) r = m[j] < r ? m[j] : r;
  return r;
}

SSDRAG_DEM_CLONES
double half_skins(std::size_t n, const double* __restrict u, const std::uint8_t* __restrict fixed, double dt_s,
                  double target_steps, double h_lo, double h_hi, double h_fixed, double h_start,
                  double* __restrict h) {
  double m[kLanes];
  for (double& v : m) v = h_start;
  const auto one = [&](std::size_t k) {
    const double v = u[k] * dt_s * target_steps;
    const double c = v < h_lo ? h_lo : (h_hi < v ? h_hi : v);  // std::clamp
    h[k] = fixed[k] != 0 ? h_fixed : c;
    return fixed[k] != 0 ? h_start : c;  // a fixed one does not count
  };
  std::size_t k = 0;
  for (; k + kLanes <= n; k += kLanes) {
    for (std::size_t j = 0; j < kLanes; ++j) {
      const double c = one(k + j);
      m[j] = m[j] < c ? c : m[j];  // std::max(m, c)
    }
  }
  for (; k < n; ++k) {
    const double c = one(k);
    m[0] = m[0] < c ? c : m[0];
  }
  double r = m[0];
  for (std::size_t j = 1; j < kLanes; ++j) r = r < m[j] ? m[j] : r;
  return r;
}

SSDRAG_DEM_CLONES
double min_deadline_steps(std::size_t n, const double* __restrict h, const double* __restrict u,
                          const std::uint8_t* __restrict use, double margin_m, double dt_s) {
  double m[kLanes];
  for (double& v : m) v = std::numeric_limits<double>::infinity();
  const auto one = [&](std::size_t k) {
    const double kf = std::floor((h[k] - margin_m) / (u[k] * dt_s));
    const double k1 = kf >= 1.0 ? kf : 1.0;
    const double kk = 1e15 < k1 ? 1e15 : k1;  // std::min(k, 1e15)
    return use[k] != 0 && u[k] > 0.0 ? kk : std::numeric_limits<double>::infinity();
  };
  std::size_t k = 0;
  for (; k + kLanes <= n; k += kLanes) {
    for (std::size_t j = 0; j < kLanes; ++j) {
      const double c = one(k + j);
      m[j] = c < m[j] ? c : m[j];
    }
  }
  for (; k < n; ++k) {
    const double c = one(k);
    m[0] = c < m[0] ? c : m[0];
  }
  double r = m[0];
  for (std::size_t j = 1; j < kLanes; ++j) r = m[j] < r ? m[j] : r;
  return r;
}

}  // namespace ssdrag::dem::fast::kernels
