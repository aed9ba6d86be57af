#include "dem/integrate/velocity_verlet.hpp"

#include <algorithm>

#include "dem/detail/parallel.hpp"

namespace ssdrag::dem::integrate {

void half_kick(Particles& p, double half_dt_s, const Vec3& g, int threads) {
  const std::size_t n = p.size();
#pragma omp parallel for schedule(static) num_threads(std::max(threads, 1)) if (detail::go_parallel(threads, n))
  for (std::size_t i = 0; i < n; ++i) {
    if (p.fixed[i] != 0) continue;
    const double im = p.inv_mass_kg[i];
    p.vx[i] += half_dt_s * (p.fx[i] * im + g.x);
    p.vy[i] += half_dt_s * (p.fy[i] * im + g.y);
    p.vz[i] += half_dt_s * (p.fz[i] * im + g.z);
    const double ii = p.inv_inertia_kg_m2[i];
    p.wx[i] += half_dt_s * p.tx[i] * ii;
    p.wy[i] += half_dt_s * p.ty[i] * ii;
    p.wz[i] += half_dt_s * p.tz[i] * ii;
  }
}

void drift(Particles& p, double dt_s, int threads) {
  const std::size_t n = p.size();
#pragma omp parallel for schedule(static) num_threads(std::max(threads, 1)) if (detail::go_parallel(threads, n))
  for (std::size_t i = 0; i < n; ++i) {
    if (p.fixed[i] != 0) continue;
    p.x[i] += dt_s * p.vx[i];
    p.y[i] += dt_s * p.vy[i];
    p.z[i] += dt_s * p.vz[i];
  }
}

}  // namespace ssdrag::dem::integrate
