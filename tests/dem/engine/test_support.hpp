#pragma once
// Shared helpers for the DEM engine tests: setups built directly (no case files), sums, brute force.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>
#include <utility>
#include <vector>

#include "dem/setup.hpp"
#include "dem/simulation.hpp"

namespace ssdrag::dem::test {

inline Material glass_table1() { return {"glass", 2500.0, 1.0e9, 0.2}; }  // Shah & Jalali (2020), Table 1

inline double sphere_mass(double density, double diameter) {
  return density * std::numbers::pi * diameter * diameter * diameter / 6.0;
}

/// One material, one pair.
inline SimulationSetup one_material(const Material& m, double restitution, double friction, double dt) {
  SimulationSetup s;
  s.materials = {m};
  s.pair_contact = {PairContact{restitution, friction}};
  s.time_step_s = dt;
  return s;
}

inline ParticleInit particle(std::uint64_t id, double d, Vec3 x, Vec3 v = {}, bool fixed = false,
                             std::size_t material = 0) {
  ParticleInit p;
  p.id = id;
  p.material = material;
  p.diameter_m = d;
  p.position_m = x;
  p.velocity_m_s = v;
  p.fixed = fixed;
  return p;
}

/// A cloud of n non-overlapping small spheres (diameter d) in the box [lo, hi], all with velocity v plus
/// a random part of relative size jitter, ids from first_id. Random sequential placement.
inline std::vector<ParticleInit> cloud(std::size_t n, double d, Vec3 lo, Vec3 hi, Vec3 v, double jitter,
                                       std::uint64_t first_id, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<ParticleInit> out;
  const double vmag = norm(v);
  std::size_t tries = 0;
  while (out.size() < n && tries < 1000000) {
    ++tries;
    const Vec3 x{lo.x + (hi.x - lo.x) * u(rng), lo.y + (hi.y - lo.y) * u(rng), lo.z + (hi.z - lo.z) * u(rng)};
    bool ok = true;
    for (const auto& q : out) {
      const Vec3 dx = x - q.position_m;
      if (dot(dx, dx) < 1.02 * d * d) { ok = false; break; }
    }
    if (!ok) continue;
    const Vec3 vj{jitter * vmag * (2.0 * u(rng) - 1.0), jitter * vmag * (2.0 * u(rng) - 1.0),
                  jitter * vmag * (2.0 * u(rng) - 1.0)};
    out.push_back(particle(first_id + out.size(), d, x, v + vj));
  }
  return out;
}

/// Total momentum of the free particles [kg m/s].
inline Vec3 free_momentum(const ParticleState& s) {
  Vec3 p{};
  for (std::size_t i = 0; i < s.id.size(); ++i) {
    if (s.fixed[i] != 0) continue;
    p += sphere_mass(s.density_kg_m3[i], s.diameter_m[i]) * s.velocity_m_s[i];
  }
  return p;
}

/// Kinetic energy (translation + rotation) of the free particles [J].
inline double kinetic_energy(const ParticleState& s) {
  double e = 0.0;
  for (std::size_t i = 0; i < s.id.size(); ++i) {
    if (s.fixed[i] != 0) continue;
    const double m = sphere_mass(s.density_kg_m3[i], s.diameter_m[i]);
    const double r = 0.5 * s.diameter_m[i];
    e += 0.5 * m * dot(s.velocity_m_s[i], s.velocity_m_s[i]) +
         0.5 * 0.4 * m * r * r * dot(s.angular_velocity_rad_s[i], s.angular_velocity_rad_s[i]);
  }
  return e;
}

/// Brute-force O(N^2) list of touching pairs (ids, first < second), same criterion as the engine:
/// |x_i - x_j|^2 < (R_i + R_j)^2; pairs of two fixed particles are not contacts.
inline std::vector<std::pair<std::uint64_t, std::uint64_t>> brute_force_contacts(const ParticleState& s) {
  std::vector<std::pair<std::uint64_t, std::uint64_t>> out;
  const std::size_t n = s.id.size();
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) {
      if (s.fixed[i] != 0 && s.fixed[j] != 0) continue;
      const Vec3 d = s.position_m[i] - s.position_m[j];
      const double rs = 0.5 * s.diameter_m[i] + 0.5 * s.diameter_m[j];
      if (dot(d, d) < rs * rs) out.emplace_back(std::min(s.id[i], s.id[j]), std::max(s.id[i], s.id[j]));
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace ssdrag::dem::test
