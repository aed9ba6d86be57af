#pragma once
/// \file simulation.hpp
/// \brief The DEM engine's public face: construct from a setup, step, observe, checkpoint.
///
/// Physics (Hertz normal, Mindlin tangential spring with history, restitution damping, Coulomb limit, as
/// LIGGGHTS `model hertz tangential history`) is documented in dem/README.md and lives in dem/contact/.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <utility>
#include <vector>

#include "dem/setup.hpp"
#include "dem/vec3.hpp"

namespace ssdrag::dem {

/// Particle state copied out of the engine (snapshots, averaging, checkpoints). Arrays of equal length,
/// one entry per particle still in the run, in no particular order (use `id`).
struct ParticleState {
  std::vector<std::uint64_t> id;
  std::vector<std::size_t> material;
  std::vector<double> diameter_m;
  std::vector<double> density_kg_m3;
  std::vector<std::uint8_t> fixed;
  std::vector<Vec3> position_m;
  std::vector<Vec3> velocity_m_s;
  std::vector<Vec3> angular_velocity_rad_s;
};

/// One tangential-spring history entry (checkpoints): the pair's ids and the spring xi [m].
struct ContactHistoryEntry {
  std::uint64_t id_a = 0, id_b = 0;  ///< id_a < id_b
  Vec3 spring_m{};
};

/// Everything needed to continue a run bit for bit (same setup, same thread count).
struct EngineState {
  ParticleState particles;              ///< in the engine's internal order (part of the state)
  std::vector<Vec3> force_N;            ///< per particle, from the last force evaluation (Verlet needs it)
  std::vector<Vec3> torque_N_m;
  std::vector<ContactHistoryEntry> history;
  std::uint64_t step = 0;
  double time_s = 0.0;
  std::uint64_t removed = 0;
  Vec3 removed_momentum_kg_m_s{};
  std::vector<double> extra;            ///< engine-private numbers (e.g. neighbour-list reference data)
};

class Simulation {
 public:
  /// Validates the setup (throws ssdrag::InvalidArgument naming the field) and computes initial forces.
  explicit Simulation(const SimulationSetup& setup);
  /// Resumes from a checkpointed state of a run with the same setup.
  Simulation(const SimulationSetup& setup, const EngineState& state);
  ~Simulation();
  Simulation(Simulation&&) noexcept;
  Simulation& operator=(Simulation&&) noexcept;

  /// Advances one time step (velocity Verlet).
  void step();

  [[nodiscard]] std::uint64_t step_count() const;
  [[nodiscard]] double time_s() const;
  [[nodiscard]] std::size_t particle_count() const;

  /// Fixed particles, in setup order. Force [N] = net contact force on it from the last step's force
  /// evaluation; contacts = number of particles touching it then.
  [[nodiscard]] std::size_t fixed_count() const;
  [[nodiscard]] Vec3 fixed_force_N(std::size_t k) const;
  [[nodiscard]] std::size_t fixed_contacts(std::size_t k) const;

  /// Particles removed for leaving the bounds, and the momentum they carried out [kg m/s].
  [[nodiscard]] std::uint64_t removed_count() const;
  [[nodiscard]] Vec3 removed_momentum_kg_m_s() const;

  /// Copies of the current state.
  [[nodiscard]] ParticleState particles() const;
  [[nodiscard]] EngineState state() const;

  /// Pairs of ids (first < second) in contact at the last force evaluation, sorted (diagnostics, tests).
  [[nodiscard]] std::vector<std::pair<std::uint64_t, std::uint64_t>> contact_pairs() const;
  /// Number of neighbour-list builds so far (diagnostics).
  [[nodiscard]] std::uint64_t neighbor_builds() const;

  /// Hertz contact duration [s] of two spheres of the given materials and diameters at approach speed v
  /// (Johnson 1985: t_c = 2.868 (m*^2 / (R* Y*^2 v))^(1/5); a fixed particle keeps its mass in m*, as in
  /// LIGGGHTS), for the time-step check.
  [[nodiscard]] static double hertz_contact_time_s(const Material& a, double d_a_m, const Material& b,
                                                   double d_b_m, double approach_speed_m_s);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ssdrag::dem
