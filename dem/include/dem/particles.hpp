#pragma once
/// \file particles.hpp
/// \brief The engine's particle storage: one contiguous array per quantity (structure of arrays), in the
/// engine's internal order. The order only changes when particles are removed (compaction keeps the
/// relative order), so it is part of the checkpointed state.
#include <cstddef>
#include <cassert>
#include <cstdint>
#include <vector>

#include "dem/vec3.hpp"

namespace ssdrag::dem {

struct Particles {
  std::vector<std::uint64_t> id;
  std::vector<std::uint32_t> material;
  std::vector<std::uint8_t> fixed;       ///< 1: held at zero velocity, force recorded
  std::vector<double> radius_m;
  std::vector<double> mass_kg;           ///< the real mass, also for fixed particles (LIGGGHTS' m*)
  std::vector<double> inv_mass_kg;       ///< 1/m, 0 for fixed particles
  std::vector<double> inv_inertia_kg_m2; ///< 1/(2/5 m R^2), 0 for fixed particles
  std::vector<double> x, y, z;           ///< position [m]
  std::vector<double> vx, vy, vz;        ///< velocity [m/s]
  std::vector<double> wx, wy, wz;        ///< angular velocity [rad/s]
  std::vector<double> fx, fy, fz;        ///< contact force from the last evaluation [N]
  std::vector<double> tx, ty, tz;        ///< contact torque from the last evaluation [N m]

  [[nodiscard]] std::size_t size() const { return id.size(); }

  [[nodiscard]] Vec3 position(std::size_t i) const { return {x[i], y[i], z[i]}; }
  [[nodiscard]] Vec3 velocity(std::size_t i) const { return {vx[i], vy[i], vz[i]}; }
  [[nodiscard]] Vec3 angular_velocity(std::size_t i) const { return {wx[i], wy[i], wz[i]}; }
  [[nodiscard]] Vec3 force(std::size_t i) const { return {fx[i], fy[i], fz[i]}; }
  [[nodiscard]] Vec3 torque(std::size_t i) const { return {tx[i], ty[i], tz[i]}; }

  /// Resizes every array to n (new entries zero).
  void resize(std::size_t n);
  /// Reserves capacity for n particles in every array.
  void reserve(std::size_t n);
  /// Keeps the particles with keep[i] != 0 in their relative order. old_to_new[i] receives the new index,
  /// or kRemoved.
  void compact(const std::vector<std::uint8_t>& keep, std::vector<std::uint32_t>& old_to_new);

  static constexpr std::uint32_t kRemoved = 0xffffffffu;
};

namespace detail {

template <class F>
inline void for_each_array(Particles& p, F&& f) {
  f(p.id); f(p.material); f(p.fixed);
  f(p.radius_m); f(p.mass_kg); f(p.inv_mass_kg); f(p.inv_inertia_kg_m2);
  f(p.x); f(p.y); f(p.z); f(p.vx); f(p.vy); f(p.vz); f(p.wx); f(p.wy); f(p.wz);
  f(p.fx); f(p.fy); f(p.fz); f(p.tx); f(p.ty); f(p.tz);
}

}  // namespace detail

inline void Particles::resize(std::size_t n) {
  detail::for_each_array(*this, [n](auto& a) { a.resize(n); });
}

inline void Particles::reserve(std::size_t n) {
  detail::for_each_array(*this, [n](auto& a) { a.reserve(n); });
}

inline void Particles::compact(const std::vector<std::uint8_t>& keep, std::vector<std::uint32_t>& old_to_new) {
  const std::size_t n = size();
  assert(keep.size() == n);
  old_to_new.assign(n, kRemoved);
  std::size_t k = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (keep[i] != 0) old_to_new[i] = static_cast<std::uint32_t>(k++);
  }
  detail::for_each_array(*this, [&](auto& a) {
    std::size_t w = 0;
    for (std::size_t i = 0; i < n; ++i) {
      if (keep[i] != 0) a[w++] = a[i];
    }
    a.resize(w);
  });
}

}  // namespace ssdrag::dem
