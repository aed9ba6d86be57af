/// \file control_volumes.cpp
/// \brief Sampling particle states into nested cubic control volumes.
#include "dem/averaging/control_volumes.hpp"

#include <algorithm>
#include <array>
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

namespace {

/// Per CV, a T: in a std::array for M CVs known at compile time, else (M = 0) in a vector of m.
template <std::size_t M, class T>
auto per_cv(std::size_t m) {
  if constexpr (M > 0) {
    return std::array<T, M>{};
  } else {
    return std::vector<T>(m);
  }
}

/// ControlVolumes::accumulate over the CVs `edges` (M of them, or edges.size() for M = 0). With M known at
/// compile time (4-8: the usual counts) the loop over the CVs is unrolled and the small phase's 5 M sums stay in
/// registers over the particles instead of being loaded and stored for each one (1.3x faster on the paper
/// cases' samples, bench_dem_averaging). The sums start from `out` and get the same additions in the same
/// order (particle order) whatever M, hence the same bits; the big phase (the fixed particles, one in a stream
/// case) adds in place.
template <std::size_t M>
void accumulate_cvs(const Vec3& centre, const std::vector<double>& edges, std::span<const Vec3> pos,
                    std::span<const Vec3> vel, std::span<const double> diam, std::span<const double> rho,
                    std::span<const std::uint8_t> fixed, std::span<double> out) {
  const std::size_t m = M > 0 ? M : edges.size();
  auto half = per_cv<M, double>(m);
  auto box = per_cv<M, Box>(m);
  for (std::size_t j = 0; j < m; ++j) {
    half[j] = 0.5 * edges[j];
    box[j] = cube(centre, edges[j]);
  }
  auto s = per_cv<M, std::array<double, 5>>(m);  // per CV: volume_s, mass_s, px_s, py_s, pz_s
  for (std::size_t j = 0; j < m; ++j)
    for (std::size_t f = 0; f < 5; ++f) s[j][f] = out[j * sample_fields + volume_s + f];
  const double outer_half = half[m - 1];
  for (std::size_t i = 0; i < pos.size(); ++i) {
    const double r = 0.5 * diam[i];
    const Vec3 d = pos[i] - centre;
    const double dmax = std::max({std::abs(d.x), std::abs(d.y), std::abs(d.z)});
    if (dmax >= outer_half + r) continue;  // outside every CV: the common case, one test
    const double full = sphere_volume(r);
    const double rho_i = rho[i];
    const Vec3 v_i = vel[i];
    const bool big = fixed[i] != 0;
    bool inside = false;  // wholly inside a smaller CV, hence inside this one
#pragma GCC unroll 16
    for (std::size_t j = 0; j < m; ++j) {
      if (!inside && dmax >= half[j] + r) continue;  // outside this CV, maybe inside a larger one
      double v = full;
      if (!inside && dmax + r > half[j]) v = sphere_box_volume(pos[i], r, box[j]);
      inside = v == full;
      const double mass = rho_i * v;
      if (big) [[unlikely]] {
        double* o = out.data() + j * sample_fields + volume_b;
        o[0] += v; o[1] += mass; o[2] += mass * v_i.x; o[3] += mass * v_i.y; o[4] += mass * v_i.z;
      } else {
        s[j][0] += v; s[j][1] += mass; s[j][2] += mass * v_i.x; s[j][3] += mass * v_i.y; s[j][4] += mass * v_i.z;
      }
    }
  }
  for (std::size_t j = 0; j < m; ++j)
    for (std::size_t f = 0; f < 5; ++f) out[j * sample_fields + volume_s + f] = s[j][f];
}

}  // namespace

void ControlVolumes::accumulate(std::span<const Vec3> pos, std::span<const Vec3> vel, std::span<const double> diam,
                                std::span<const double> rho, std::span<const std::uint8_t> fixed,
                                std::span<double> out) const {
  assert(vel.size() == pos.size() && diam.size() == pos.size() && rho.size() == pos.size() &&
         fixed.size() == pos.size());
  assert(out.size() == edges_.size() * sample_fields);
  switch (edges_.size()) {  // the usual counts of CVs (the paper's case files have 6) unrolled
    case 4: return accumulate_cvs<4>(centre_, edges_, pos, vel, diam, rho, fixed, out);
    case 5: return accumulate_cvs<5>(centre_, edges_, pos, vel, diam, rho, fixed, out);
    case 6: return accumulate_cvs<6>(centre_, edges_, pos, vel, diam, rho, fixed, out);
    case 7: return accumulate_cvs<7>(centre_, edges_, pos, vel, diam, rho, fixed, out);
    case 8: return accumulate_cvs<8>(centre_, edges_, pos, vel, diam, rho, fixed, out);
    default: return accumulate_cvs<0>(centre_, edges_, pos, vel, diam, rho, fixed, out);
  }
}

}  // namespace ssdrag::dem::averaging
