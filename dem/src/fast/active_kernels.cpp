#include "active_kernels.hpp"

#include <algorithm>

namespace ssdrag::dem::fast::kernels {

namespace {

/// kick_drift_check for a fixed value of p.pending_kick (a template, so the vectorised loop has no select).
/// Inlined into each instruction-set version of kick_drift_check.
template <bool kPendingKick>
[[gnu::always_inline]] inline FirstHalf first_half(const ActiveArrays& a, const FirstHalfParams& p) {
  const std::size_t n = a.n;
  double* __restrict x = a.x; double* __restrict y = a.y; double* __restrict z = a.z;
  double* __restrict vx = a.vx; double* __restrict vy = a.vy; double* __restrict vz = a.vz;
  double* __restrict wx = a.wx; double* __restrict wy = a.wy; double* __restrict wz = a.wz;
  const double* __restrict fx = a.fx; const double* __restrict fy = a.fy; const double* __restrict fz = a.fz;
  const double* __restrict tx = a.tx; const double* __restrict ty = a.ty; const double* __restrict tz = a.tz;
  const double* __restrict im = a.inv_mass; const double* __restrict ii = a.inv_inertia;
  const double* __restrict fr = a.free_flag; const double* __restrict cr = a.cruiser_flag;
  const double* __restrict rx = a.refx; const double* __restrict ry = a.refy; const double* __restrict rz = a.refz;
  const double h = p.half_dt_s, dt = p.dt_s;
  const double gx = p.g_m_s2.x, gy = p.g_m_s2.y, gz = p.g_m_s2.z;
  const double sx = p.shift_m.x, sy = p.shift_m.y, sz = p.shift_m.z;
  const double ux = p.v0_m_s.x, uy = p.v0_m_s.y, uz = p.v0_m_s.z;
  const double lox = p.lo_m.x, loy = p.lo_m.y, loz = p.lo_m.z, hix = p.hi_m.x, hiy = p.hi_m.y, hiz = p.hi_m.z;
  const double* __restrict al = a.allow2;
  const double* __restrict qx = a.rvx; const double* __restrict qy = a.rvy; const double* __restrict qz = a.rvz;
  const double* __restrict dv2 = a.dev2;
  const double tau = p.tau_s, max_step2 = p.max_step2 / (dt * dt);
  int outside = 0, far = 0, deflected = 0, deviated = 0, fast = 0;
  std::uint8_t* __restrict dev_block = a.deviated_block;
  std::uint8_t* __restrict out_block = a.outside_block;
  std::uint8_t* __restrict defl_block = a.deflected_block;
  // In blocks, so that a re-heat (a scan of every active particle for deviations) visits only the blocks
  // where one occurred: with ~10^4 active particles in dense streams that scan was ~10 % of a run. Per block
  // two loops, the kick and drift, then the checks on the block's new x and v (still in L1): one loop over
  // all ~30 arrays spilled vector registers (the split: 3-4 % faster on the paper's cases, 8-15 % dense).
  for (std::size_t b0 = 0; b0 < n; b0 += kDeviationBlock) {
    const std::size_t b1 = std::min(n, b0 + kDeviationBlock);
    int dev = 0, leaving = 0, defl = 0;
#pragma omp simd reduction(| : leaving)
    for (std::size_t i = b0; i < b1; ++i) {
      // integrate::half_kick (twice with a pending kick: the previous step's second half kick, then this
      // step's first, both with the same force -- the same two roundings), then integrate::drift.
      const double kx = h * (fx[i] * im[i] + gx * fr[i]), ky = h * (fy[i] * im[i] + gy * fr[i]),
                   kz = h * (fz[i] * im[i] + gz * fr[i]);
      const double kwx = h * tx[i] * ii[i], kwy = h * ty[i] * ii[i], kwz = h * tz[i] * ii[i];
      const double vxi = (kPendingKick ? vx[i] + kx : vx[i]) + kx;
      const double vyi = (kPendingKick ? vy[i] + ky : vy[i]) + ky;
      const double vzi = (kPendingKick ? vz[i] + kz : vz[i]) + kz;
      vx[i] = vxi; vy[i] = vyi; vz[i] = vzi;
      wx[i] = (kPendingKick ? wx[i] + kwx : wx[i]) + kwx;
      wy[i] = (kPendingKick ? wy[i] + kwy : wy[i]) + kwy;
      wz[i] = (kPendingKick ? wz[i] + kwz : wz[i]) + kwz;
      const double xi = x[i] + dt * vxi, yi = y[i] + dt * vyi, zi = z[i] + dt * vzi;
      x[i] = xi; y[i] = yi; z[i] = zi;
      const bool in = xi >= lox && xi <= hix && yi >= loy && yi <= hiy && zi >= loz && zi <= hiz;
      leaving |= (fr[i] != 0.0 && !in) ? 1 : 0;
    }
#pragma omp simd reduction(| : far, defl, dev, fast)
    for (std::size_t i = b0; i < b1; ++i) {
      const double xi = x[i], yi = y[i], zi = z[i], vxi = vx[i], vyi = vy[i], vzi = vz[i];
      const double dx = xi - rx[i] - sx, dy = yi - ry[i] - sy, dz = zi - rz[i] - sz;
      far |= (dx * dx + dy * dy + dz * dz > al[i]) ? 1 : 0;
      defl |= (cr[i] != 0.0 && !(vxi == ux && vyi == uy && vzi == uz)) ? 1 : 0;
      // Deviation from the reference path x_ref + v_ref t, and how fast it can grow (|v - v_ref| dt).
      const double ex = xi - rx[i] - qx[i] * tau, ey = yi - ry[i] - qy[i] * tau, ez = zi - rz[i] - qz[i] * tau;
      dev |= (ex * ex + ey * ey + ez * ez > dv2[i]) ? 1 : 0;
      const double wx_ = vxi - qx[i], wy_ = vyi - qy[i], wz_ = vzi - qz[i];
      fast |= (dv2[i] < 1.0e300 && wx_ * wx_ + wy_ * wy_ + wz_ * wz_ > max_step2) ? 1 : 0;
    }
    dev_block[b0 / kDeviationBlock] = static_cast<std::uint8_t>(dev);
    out_block[b0 / kDeviationBlock] = static_cast<std::uint8_t>(leaving);
    defl_block[b0 / kDeviationBlock] = static_cast<std::uint8_t>(defl);
    deviated |= dev;
    deflected |= defl;
    outside |= leaving;
  }
  FirstHalf out;
  out.outside = outside != 0;
  out.moved_far = far != 0;
  out.cruiser_deflected = deflected != 0;
  out.deviated = deviated != 0;
  out.too_fast = fast != 0;
  return out;
}

}  // namespace

SSDRAG_DEM_CLONES FirstHalf kick_drift_check(const ActiveArrays& a, const FirstHalfParams& p) {
  return p.pending_kick ? first_half<true>(a, p) : first_half<false>(a, p);
}

SSDRAG_DEM_CLONES void clear_sums(const ActiveArrays& a, std::uint32_t* contacts) {
  const std::size_t n = a.n;
  double* __restrict fx = a.fx; double* __restrict fy = a.fy; double* __restrict fz = a.fz;
  double* __restrict tx = a.tx; double* __restrict ty = a.ty; double* __restrict tz = a.tz;
  std::uint32_t* __restrict c = contacts;
#pragma omp simd
  for (std::size_t i = 0; i < n; ++i) {
    fx[i] = 0.0; fy[i] = 0.0; fz[i] = 0.0;
    tx[i] = 0.0; ty[i] = 0.0; tz[i] = 0.0;
    c[i] = 0;
  }
}

SSDRAG_DEM_CLONES std::size_t touching_pairs(std::size_t np, const std::uint32_t* pa, const std::uint32_t* pb,
                                             const double* x, const double* y, const double* z,
                                             const double* contact2, std::uint8_t* touch,
                                             std::uint32_t* touching) {
  const std::uint32_t* __restrict ia = pa; const std::uint32_t* __restrict ib = pb;
  std::uint8_t* __restrict t = touch;
#pragma omp simd
  for (std::size_t q = 0; q < np; ++q) {
    const std::uint32_t i = ia[q], j = ib[q];
    // contact::make_geometry: d = p_i - p_j, r2 = dot(d, d), touching iff r2 < (R_i + R_j)^2 (per pair).
    const double dx = x[i] - x[j], dy = y[i] - y[j], dz = z[i] - z[j];
    const double r2 = dx * dx + dy * dy + dz * dz;
    t[q] = (r2 < contact2[q]) ? 1 : 0;
  }
  std::size_t m = 0;
  for (std::size_t q = 0; q < np; ++q) {
    touching[m] = static_cast<std::uint32_t>(q);
    m += t[q];
  }
  return m;
}

SSDRAG_DEM_CLONES void moved_far_flags(std::size_t n, const double* x, const double* y, const double* z,
                                       const double* refx, const double* refy, const double* refz,
                                       const double* allow2, const Vec3& shift, std::uint8_t* far) {
  const double sx = shift.x, sy = shift.y, sz = shift.z;
  std::uint8_t* __restrict out = far;
#pragma omp simd
  for (std::size_t k = 0; k < n; ++k) {
    const double dx = x[k] - refx[k] - sx, dy = y[k] - refy[k] - sy, dz = z[k] - refz[k] - sz;
    out[k] = dx * dx + dy * dy + dz * dz > allow2[k] ? 1 : 0;
  }
}

SSDRAG_DEM_CLONES void within_reach(std::size_t n, double xi, double yi, double zi, double ri, double hi,
                                    const double* x, const double* y, const double* z, const double* r,
                                    const double* h, std::uint8_t* near) {
  std::uint8_t* __restrict out = near;
#pragma omp simd
  for (std::size_t m = 0; m < n; ++m) {
    const double ex = xi - x[m], ey = yi - y[m], ez = zi - z[m];
    const double cut = ri + r[m] + hi + h[m] + 0.0;
    out[m] = ex * ex + ey * ey + ez * ez < cut * cut ? 1 : 0;
  }
}

}  // namespace ssdrag::dem::fast::kernels
