/// \file control_volumes.cpp
/// \brief Sampling particle states into nested cubic control volumes.
#include "dem/averaging/control_volumes.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>

#include "dem/averaging/overlap.hpp"
#include "ssdrag/error.hpp"

namespace ssdrag::dem::averaging {

ControlVolumes::ControlVolumes(const Vec3& centre_m, std::vector<double> edges_m)
    : centre_(centre_m), edges_(std::move(edges_m)) {
  if (edges_.empty()) throw ssdrag::InvalidArgument("ControlVolumes: no CV edge given");
  for (std::size_t i = 0; i < edges_.size(); ++i) {
    if (!(edges_[i] > 0.0) || (i > 0 && !(edges_[i] > edges_[i - 1]))) {
      throw ssdrag::InvalidArgument("ControlVolumes: edges must be > 0 and strictly increasing (edge " +
                                    std::to_string(i) + ")");
    }
  }
}

void ControlVolumes::accumulate(const ParticleState& p, std::span<double> out) const {
  accumulate(p.position_m, p.velocity_m_s, p.diameter_m, p.density_kg_m3, p.fixed, out);
}

void ControlVolumes::accumulate(std::span<const Vec3> pos, std::span<const Vec3> vel, std::span<const double> diam,
                                std::span<const double> rho, std::span<const std::uint8_t> fixed,
                                std::span<double> out) const {
  const std::size_t n = pos.size();
  assert(vel.size() == n && diam.size() == n && rho.size() == n && fixed.size() == n);
  assert(out.size() == edges_.size() * sample_fields);
  const std::size_t m = edges_.size();
  const double outer_half = 0.5 * edges_.back();
  for (std::size_t i = 0; i < n; ++i) {
    const double r = 0.5 * diam[i];
    const Vec3 d = pos[i] - centre_;
    const double dmax = std::max({std::abs(d.x), std::abs(d.y), std::abs(d.z)});
    if (dmax >= outer_half + r) continue;  // outside every CV: the common case, one test
    const double full = sphere_volume(r);
    const std::size_t base = fixed[i] != 0 ? volume_b : volume_s;
    for (std::size_t j = 0; j < m; ++j) {
      const double h = 0.5 * edges_[j];
      if (dmax >= h + r) continue;  // outside this CV, maybe inside a larger one
      double v = full;
      if (dmax + r > h) v = sphere_box_volume(pos[i], r, cube(centre_, edges_[j]));
      const auto add = [&](std::size_t cv, double vol) {
        double* o = out.data() + cv * sample_fields + base;
        const double mass = rho[i] * vol;
        o[0] += vol;
        o[1] += mass;
        o[2] += mass * vel[i].x;
        o[3] += mass * vel[i].y;
        o[4] += mass * vel[i].z;
      };
      if (v == full) {
        // Wholly inside this CV, hence inside every larger one.
        for (std::size_t k = j; k < m; ++k) add(k, full);
        break;
      }
      add(j, v);
    }
  }
}

}  // namespace ssdrag::dem::averaging
