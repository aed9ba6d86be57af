#pragma once
/// \file particle_setup.hpp
/// \brief Particle properties and state loading shared by the reference and the fast engine, so both do the
/// same operations in the same order (the fast path must stay bit-identical to the reference path).
#include <cstddef>
#include <cstdint>
#include <numbers>
#include <string>
#include <unordered_map>
#include <vector>

#include "dem/particles.hpp"
#include "dem/setup.hpp"
#include "dem/simulation.hpp"
#include "ssdrag/error.hpp"

namespace ssdrag::dem::detail {

/// Mass of a solid sphere [kg] from its density [kg/m^3] and radius [m].
inline double sphere_mass(double density, double radius) {
  return density * (4.0 / 3.0) * std::numbers::pi * radius * radius * radius;
}

/// Sets particle k's identity and mass properties; a fixed particle gets zero inverse mass and inertia.
inline void set_particle(Particles& p, const SimulationSetup& setup, std::size_t k, std::uint64_t id,
                         std::size_t material, double diameter, bool fixed) {
  const double r = 0.5 * diameter;
  const double m = sphere_mass(setup.materials[material].density_kg_m3, r);
  p.id[k] = id;
  p.material[k] = static_cast<std::uint32_t>(material);
  p.fixed[k] = fixed ? 1 : 0;
  p.radius_m[k] = r;
  p.mass_kg[k] = m;
  p.inv_mass_kg[k] = fixed ? 0.0 : 1.0 / m;
  p.inv_inertia_kg_m2[k] = fixed ? 0.0 : 1.0 / (0.4 * m * r * r);
}

/// Loads the setup's particles into `p` (resized) in setup order and returns the internal index of each fixed
/// particle (setup order).
inline std::vector<std::uint32_t> load_setup(Particles& p, const SimulationSetup& setup) {
  const std::size_t n = setup.particles.size();
  p.resize(n);
  std::vector<std::uint32_t> fixed_index;
  for (std::size_t k = 0; k < n; ++k) {
    const ParticleInit& pi = setup.particles[k];
    set_particle(p, setup, k, pi.id, pi.material, pi.diameter_m, pi.fixed);
    p.x[k] = pi.position_m.x; p.y[k] = pi.position_m.y; p.z[k] = pi.position_m.z;
    p.vx[k] = pi.velocity_m_s.x; p.vy[k] = pi.velocity_m_s.y; p.vz[k] = pi.velocity_m_s.z;
    p.wx[k] = pi.angular_velocity_rad_s.x;
    p.wy[k] = pi.angular_velocity_rad_s.y;
    p.wz[k] = pi.angular_velocity_rad_s.z;
    if (pi.fixed) fixed_index.push_back(static_cast<std::uint32_t>(k));
  }
  return fixed_index;
}

/// What load_state() found: the internal index of each fixed particle (setup order) and of each id.
struct LoadedState {
  std::vector<std::uint32_t> fixed_index;
  std::unordered_map<std::uint64_t, std::uint32_t> index;
};

/// Loads the particle arrays of a checkpointed state into `p` (resized). Throws InvalidArgument
/// ("engine state: ...") for an inconsistent state.
inline LoadedState load_state(Particles& p, const SimulationSetup& setup, const EngineState& state) {
  const ParticleState& ps = state.particles;
  const std::size_t n = ps.id.size();
  const std::size_t n_materials = setup.materials.size();
  auto bad = [](const std::string& what) { throw InvalidArgument("engine state: " + what); };
  if (ps.material.size() != n || ps.diameter_m.size() != n || ps.fixed.size() != n ||
      ps.position_m.size() != n || ps.velocity_m_s.size() != n || ps.angular_velocity_rad_s.size() != n ||
      state.force_N.size() != n || state.torque_N_m.size() != n)
    bad("particle arrays differ in length (id has " + std::to_string(n) + " entries)");
  LoadedState out;
  auto& index = out.index;
  index.reserve(n);
  p.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    if (ps.material[k] >= n_materials)
      bad("particles.material[" + std::to_string(k) + "] = " + std::to_string(ps.material[k]) + " must be < " +
          std::to_string(n_materials));
    if (!(ps.diameter_m[k] > 0.0)) bad("particles.diameter_m[" + std::to_string(k) + "] must be > 0");
    if (!index.emplace(ps.id[k], static_cast<std::uint32_t>(k)).second)
      bad("particles.id " + std::to_string(ps.id[k]) + " appears twice");
    set_particle(p, setup, k, ps.id[k], ps.material[k], ps.diameter_m[k], ps.fixed[k] != 0);
    p.x[k] = ps.position_m[k].x; p.y[k] = ps.position_m[k].y; p.z[k] = ps.position_m[k].z;
    p.vx[k] = ps.velocity_m_s[k].x; p.vy[k] = ps.velocity_m_s[k].y; p.vz[k] = ps.velocity_m_s[k].z;
    p.wx[k] = ps.angular_velocity_rad_s[k].x;
    p.wy[k] = ps.angular_velocity_rad_s[k].y;
    p.wz[k] = ps.angular_velocity_rad_s[k].z;
    p.fx[k] = state.force_N[k].x; p.fy[k] = state.force_N[k].y; p.fz[k] = state.force_N[k].z;
    p.tx[k] = state.torque_N_m[k].x; p.ty[k] = state.torque_N_m[k].y; p.tz[k] = state.torque_N_m[k].z;
  }
  for (const ParticleInit& pi : setup.particles) {
    if (!pi.fixed) continue;
    const auto it = index.find(pi.id);
    if (it == index.end() || p.fixed[it->second] == 0)
      bad("fixed particle id " + std::to_string(pi.id) + " of the setup is missing or not fixed in the state");
    out.fixed_index.push_back(it->second);
  }
  return out;
}

}  // namespace ssdrag::dem::detail
