#pragma once
/// \file mixture.hpp
/// \brief The binary solids mixture of Syamlal's solid-solid drag: two particle phases, small (s) and big (b).
#include "ssdrag/radial_distribution.hpp"

namespace ssdrag {

/// Default limit on the total solids fraction alpha_s + alpha_b used inside g0 (random close packing of
/// monodisperse spheres). Above it g0 is held at its value on the limit; see radial_distribution.hpp.
inline constexpr double default_max_packing = 0.64;

/// Material and collision properties of a small-big mixture, SI units throughout.
struct Mixture {
  double d_s_m = 0.0;            ///< small particle diameter d_s [m], > 0
  double d_b_m = 0.0;            ///< big particle diameter d_b [m], > 0
  double rho_s_kg_m3 = 0.0;      ///< small particle material density [kg/m^3], > 0
  double rho_b_kg_m3 = 0.0;      ///< big particle material density [kg/m^3], > 0
  double restitution = 0.0;      ///< s-b restitution coefficient e, in [0, 1]
  double friction = 0.0;         ///< s-b friction coefficient mu_f, >= 0
  RadialDistribution rdf = RadialDistribution::lebowitz;  ///< g0 form
  double max_packing = default_max_packing;  ///< limit on alpha_s + alpha_b inside g0, in (0, 1)

  /// Size ratio r = d_b / d_s.
  [[nodiscard]] double ratio() const { return d_b_m / d_s_m; }
};

/// Throws InvalidArgument naming the first field that is NaN or out of its range.
void validate(const Mixture& mix);

}  // namespace ssdrag
