#pragma once
/// \file setup.hpp
/// \brief Everything the engine needs to start a run, in SI units. Built from a case file by
/// case/case_file.hpp (or directly by tests); validated once by Simulation's constructor.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "dem/vec3.hpp"

namespace ssdrag::dem {

/// Immutable material properties (the paper's Table 1 quantities).
struct Material {
  std::string name;
  double density_kg_m3 = 0.0;     ///< > 0
  double youngs_modulus_Pa = 0.0; ///< Y > 0
  double poisson_ratio = 0.0;     ///< nu in [0, 0.5]
};

/// Collision parameters of one material pair.
struct PairContact {
  double restitution = 0.95;  ///< e in (0.05, 1] (LIGGGHTS' range; e = 1 gives no damping)
  double friction = 0.15;     ///< mu_f >= 0
};

/// One particle's initial state.
struct ParticleInit {
  std::uint64_t id = 0;           ///< stable identifier, unique within a run
  std::size_t material = 0;       ///< index into SimulationSetup::materials
  double diameter_m = 0.0;        ///< > 0
  Vec3 position_m{};
  Vec3 velocity_m_s{};
  Vec3 angular_velocity_rad_s{};
  bool fixed = false;             ///< fixed: velocity held at zero, contact force recorded every step
};

/// Axis-aligned box [lo, hi]; particles whose centre leaves it are removed and accounted for.
struct Bounds {
  Vec3 lo{-1.0e300, -1.0e300, -1.0e300};
  Vec3 hi{1.0e300, 1.0e300, 1.0e300};
};

struct SimulationSetup {
  std::vector<Material> materials;
  /// Contact parameters per unordered material pair: pair_contact[pair_index(a, b, materials.size())].
  std::vector<PairContact> pair_contact;
  /// All particles. Fixed particles are recorded in the order they appear here.
  std::vector<ParticleInit> particles;
  double time_step_s = 0.0;              ///< dt > 0
  Vec3 body_acceleration_m_s2{};         ///< optional constant acceleration on free particles (gravity)
  Bounds bounds{};                       ///< removal region
  int threads = 1;                       ///< OpenMP threads; results are deterministic for a fixed count
};

/// Index of the unordered pair (a, b) among n materials: row-major upper triangle.
constexpr std::size_t pair_index(std::size_t a, std::size_t b, std::size_t n) {
  if (a > b) { const std::size_t t = a; a = b; b = t; }
  return a * n - a * (a + 1) / 2 + b;
}

}  // namespace ssdrag::dem
