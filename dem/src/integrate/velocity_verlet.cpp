#include "dem/integrate/velocity_verlet.hpp"

#include <algorithm>

#include "dem/detail/parallel.hpp"

namespace ssdrag::dem::integrate {

// Branch-free over fixed particles: their 1/m and 1/I are 0, their velocities 0, and the body acceleration
// is multiplied by a 0/1 factor, so v, w and x of a fixed particle stay exactly as they are (0 + 0 = 0,
// x + 0 = x), and a free particle's arithmetic is the same as with an explicit branch (g * 1 = g).
void half_kick(Particles& p, double half_dt_s, const Vec3& g, int threads) {
  const std::size_t n = p.size();
  const std::uint8_t* fixed = p.fixed.data();
  const double* fx = p.fx.data(); const double* fy = p.fy.data(); const double* fz = p.fz.data();
  const double* tx = p.tx.data(); const double* ty = p.ty.data(); const double* tz = p.tz.data();
  const double* im = p.inv_mass_kg.data();
  const double* ii = p.inv_inertia_kg_m2.data();
  double* vx = p.vx.data(); double* vy = p.vy.data(); double* vz = p.vz.data();
  double* wx = p.wx.data(); double* wy = p.wy.data(); double* wz = p.wz.data();
#pragma omp parallel for simd schedule(static) num_threads(std::max(threads, 1)) if (detail::go_parallel(threads, n))
  for (std::size_t i = 0; i < n; ++i) {
    const double free = fixed[i] != 0 ? 0.0 : 1.0;
    vx[i] += half_dt_s * (fx[i] * im[i] + g.x * free);
    vy[i] += half_dt_s * (fy[i] * im[i] + g.y * free);
    vz[i] += half_dt_s * (fz[i] * im[i] + g.z * free);
    wx[i] += half_dt_s * tx[i] * ii[i];
    wy[i] += half_dt_s * ty[i] * ii[i];
    wz[i] += half_dt_s * tz[i] * ii[i];
  }
}

void drift(Particles& p, double dt_s, int threads) {
  const std::size_t n = p.size();
  double* x = p.x.data(); double* y = p.y.data(); double* z = p.z.data();
  const double* vx = p.vx.data(); const double* vy = p.vy.data(); const double* vz = p.vz.data();
#pragma omp parallel for simd schedule(static) num_threads(std::max(threads, 1)) if (detail::go_parallel(threads, n))
  for (std::size_t i = 0; i < n; ++i) {
    x[i] += dt_s * vx[i];
    y[i] += dt_s * vy[i];
    z[i] += dt_s * vz[i];
  }
}

}  // namespace ssdrag::dem::integrate
