#pragma once
/// \file control_volumes.hpp
/// \brief Nested cubic control volumes centred on the big particle, and one sample of the particle state in
/// them: per CV and phase the inside volume, mass and momentum (each particle counts only its part inside
/// the cube, overlap.hpp). Small phase = free particles, big phase = fixed particles.
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "dem/simulation.hpp"
#include "dem/vec3.hpp"

namespace ssdrag::dem::averaging {

/// Per CV, the ten sums of one sample, in this order.
enum SampleField : std::size_t {
  volume_s = 0,  ///< sum of small-particle volume inside [m^3]
  mass_s,        ///< sum of rho V_inside [kg]
  px_s, py_s, pz_s,  ///< sum of rho V_inside v [kg m/s]
  volume_b, mass_b, px_b, py_b, pz_b,
  sample_fields  ///< = 10
};

class ControlVolumes {
 public:
  /// \param centre_m common centre [m]; \param edges_m cube edges [m], > 0, strictly increasing.
  ControlVolumes(const Vec3& centre_m, std::vector<double> edges_m);

  [[nodiscard]] std::size_t size() const { return edges_.size(); }
  [[nodiscard]] const std::vector<double>& edges_m() const { return edges_; }
  [[nodiscard]] const Vec3& centre_m() const { return centre_; }

  /// Adds one state's sums to `out` (size() x sample_fields values, CV-major; not zeroed here).
  /// Each particle is tested once against the largest cube; only the few inside it are visited per CV, and only
  /// those crossing a CV's faces need the exact overlap volume. Arrays of equal length.
  void accumulate(std::span<const Vec3> position_m, std::span<const Vec3> velocity_m_s,
                  std::span<const double> diameter_m, std::span<const double> density_kg_m3,
                  std::span<const std::uint8_t> fixed, std::span<double> out) const;
  void accumulate(const ParticleState& p, std::span<double> out) const;

 private:
  Vec3 centre_;
  std::vector<double> edges_;
};

}  // namespace ssdrag::dem::averaging
