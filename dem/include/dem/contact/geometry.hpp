#pragma once
/// \file geometry.hpp
/// \brief Contact geometry and relative kinematics of two spheres i, j (LIGGGHTS `surface default`).
#include <cmath>

#include "dem/vec3.hpp"

namespace ssdrag::dem::contact {

/// What the force models need to know about one touching pair. Convention (LIGGGHTS): the normal points
/// from j to i, the relative velocity is that of i with respect to j, the force computed is the force on i.
struct ContactGeometry {
  Vec3 normal{};                  ///< n = (x_i - x_j) / |x_i - x_j|
  double overlap_m = 0.0;         ///< delta_n = R_i + R_j - |x_i - x_j| > 0
  double radius_eff_m = 0.0;      ///< R* = R_i R_j / (R_i + R_j), eq. (7)
  double contact_radius_m = 0.0;  ///< a = sqrt(R* delta_n), the Hertz contact-patch radius
  double lever_i_m = 0.0;         ///< R_i - delta_n / 2: distance from centre i to the contact point
  double lever_j_m = 0.0;         ///< R_j - delta_n / 2
  double normal_velocity_m_s = 0.0;  ///< v_n = (v_i - v_j) . n, negative while approaching
  Vec3 tangential_velocity_m_s{};    ///< relative tangential velocity of the contact points, v_t,rel
};

/// Kinematic state of one sphere as seen by the contact geometry.
struct SphereState {
  Vec3 position_m{};
  Vec3 velocity_m_s{};
  Vec3 angular_velocity_rad_s{};
  double radius_m = 0.0;
};

/// \brief True if the two spheres overlap (|x_i - x_j| < R_i + R_j); then fills g.
///
/// The contact-point velocity uses the lever R - delta_n/2 for both spheres, as LIGGGHTS does:
/// v_t,rel = v_t + n x ((R_i - delta/2) w_i + (R_j - delta/2) w_j), with v_t = v - (v . n) n.
inline bool make_geometry(const SphereState& i, const SphereState& j, ContactGeometry& g) {
  const Vec3 d = i.position_m - j.position_m;
  const double r2 = dot(d, d);
  const double radsum = i.radius_m + j.radius_m;
  if (!(r2 < radsum * radsum)) return false;
  const double r = std::sqrt(r2);
  const double rinv = 1.0 / r;
  g.normal = d * rinv;
  g.overlap_m = radsum - r;
  g.radius_eff_m = i.radius_m * j.radius_m / radsum;
  g.contact_radius_m = std::sqrt(g.radius_eff_m * g.overlap_m);
  g.lever_i_m = i.radius_m - 0.5 * g.overlap_m;
  g.lever_j_m = j.radius_m - 0.5 * g.overlap_m;
  const Vec3 vr = i.velocity_m_s - j.velocity_m_s;
  g.normal_velocity_m_s = dot(vr, g.normal);
  const Vec3 vt = vr - g.normal_velocity_m_s * g.normal;
  const Vec3 wr = g.lever_i_m * i.angular_velocity_rad_s + g.lever_j_m * j.angular_velocity_rad_s;
  g.tangential_velocity_m_s = vt + cross(g.normal, wr);
  return true;
}

}  // namespace ssdrag::dem::contact
