#pragma once
/// \file overlap.hpp
/// \brief Exact volume of a sphere inside an axis-aligned box (the part of a particle that lies in a control
/// volume), for the solids fractions of Shah & Jalali (2020), section 3.2.
///
/// Method (docs/averaging.md): spheres entirely inside or outside, cut by one face only (a spherical cap,
/// pi h^2 (3R - h) / 3), cut by the planes of two axes (at a box edge, the common case after a face cut) and
/// by the planes of all three (at a corner) are closed forms. An edge is a sum of "quarter" volumes
/// {u >= a, v >= b} of the ball,
///   W = (2 R^3 atan2(R c, a b) - b (3R^2 - b^2) atan2(c, a) - a (3R^2 - a^2) atan2(c, b) + 2 a b c) / 3
/// with c = sqrt(R^2 - a^2 - b^2), one of them for a particle at a CV edge. A corner is a sum of "octant"
/// volumes {u >= a, v >= b, w >= c}, one for a particle at a CV corner: with the corner inside the ball (any
/// signs), by the divergence theorem with the field r/3 and Gauss-Bonnet for the spherical triangle,
///   O = (R^3 (theta_ab + theta_ac + theta_bc - pi) - sum_a a (3R^2 - a^2) Delta_a / 2
///        + a b d_ab + a c d_ac + b c d_bc - 3 a b c) / 3,
/// d_ab = sqrt(R^2 - a^2 - b^2), theta_ab = atan2(R d_ab, a b), Delta_a the angle of the arc on u = a (one
/// atan2); with it outside, by inclusion-exclusion a sum of caps and quarters. Every angle from atan2.
/// Measured against mpmath at 34 digits (tests/dem/averaging/overlap_reference.py): 24 corners and edges with
/// planes down to 1e-15 R from the centre within 1.0e-16 of the sphere volume, 83 random corner cuts (planes
/// near the centre and the surface, the corner point or an edge line near the sphere) within 3.2e-16; 300
/// random edge cuts within 4.2e-16 of a finer long-double integration (tests/dem/averaging/test_overlap.cpp).
/// The slicing along z that corners took before (detail::sliced_along_z) is kept as an independent check.
#include <algorithm>
#include <array>
#include <cstddef>
#include <numbers>

#include "dem/vec3.hpp"

namespace ssdrag::dem::averaging {

/// Axis-aligned box [lo, hi] [m].
struct Box {
  Vec3 lo{};
  Vec3 hi{};
};

/// A cube of edge `edge_m` centred on `centre_m`.
[[nodiscard]] constexpr Box cube(const Vec3& centre_m, double edge_m) {
  const double h = 0.5 * edge_m;
  return {{centre_m.x - h, centre_m.y - h, centre_m.z - h}, {centre_m.x + h, centre_m.y + h, centre_m.z + h}};
}

/// \brief Area [m^2] of the disc of radius rho centred at the origin inside the rectangle [x0,x1] x [y0,y1].
/// Exact (closed form). rho >= 0, x0 <= x1, y0 <= y1.
[[nodiscard]] double disc_rectangle_area(double rho_m, double x0, double x1, double y0, double y1);

/// Volume of a sphere [m^3], 4/3 pi R^3.
[[nodiscard]] inline double sphere_volume(double radius_m) {
  return 4.0 / 3.0 * std::numbers::pi * radius_m * radius_m * radius_m;
}

namespace detail {
/// Volume of a spherical cap of height h in [0, 2R] (h clamped into it).
[[nodiscard]] inline double cap_volume(double h, double radius) {
  h = std::clamp(h, 0.0, 2.0 * radius);
  return std::numbers::pi * h * h * (3.0 * radius - h) / 3.0;
}
/// sphere_box_volume where the planes of two or three axes cut the sphere (CV edges and corners: rare, long,
/// out of line): the box relative to the sphere centre, the cut axes `cut[0 .. cut_axes)`.
[[nodiscard]] double edge_or_corner_volume(const std::array<double, 3>& lo, const std::array<double, 3>& hi,
                                           std::size_t cut_axes, const std::array<std::size_t, 3>& cut, double R);
}  // namespace detail

/// \brief Volume [m^3] of the sphere (centre, radius) inside the box.
/// \param centre_m sphere centre [m]
/// \param radius_m sphere radius [m], >= 0
/// \param box axis-aligned box with lo <= hi componentwise
/// \return a value in [0, 4/3 pi R^3]; exact for spheres inside, outside, cut by one face; otherwise within
/// ~5e-16 x 4/3 pi R^3 of the exact value (measured, see above).
/// Inline up to the cut by one axis' planes (a CV sample's ~3,000 face cuts: as a call, with the spills around
/// it, they were half of ControlVolumes::accumulate); edges and corners out of line.
[[nodiscard]] inline double sphere_box_volume(const Vec3& centre_m, double radius_m, const Box& box) {
  const double R = radius_m;
  if (!(R > 0.0)) return 0.0;
  // Box relative to the sphere centre.
  const std::array<double, 3> lo{box.lo.x - centre_m.x, box.lo.y - centre_m.y, box.lo.z - centre_m.z};
  const std::array<double, 3> hi{box.hi.x - centre_m.x, box.hi.y - centre_m.y, box.hi.z - centre_m.z};
  std::size_t cut_axes = 0;
  std::array<std::size_t, 3> cut{};
  for (std::size_t a = 0; a < 3; ++a) {
    if (lo[a] >= R || hi[a] <= -R || hi[a] <= lo[a]) return 0.0;  // disjoint slabs
    if (lo[a] > -R || hi[a] < R) cut[cut_axes++] = a;
  }
  const double full = sphere_volume(R);
  if (cut_axes == 0) return full;
  if (cut_axes == 1) {
    // Only the two planes of one axis cut the sphere: the sphere minus one or two disjoint caps.
    const std::size_t a = cut[0];
    double v = full;
    if (lo[a] > -R) v -= detail::cap_volume(lo[a] + R, R);
    if (hi[a] < R) v -= detail::cap_volume(R - hi[a], R);
    return std::clamp(v, 0.0, full);
  }
  return detail::edge_or_corner_volume(lo, hi, cut_axes, cut, R);
}

namespace detail {
/// The former path of sphere_box_volume for corners, valid for any cut: slices along z, each slice a disc
/// inside a rectangle (closed form), integrated by Gauss-Legendre over the pieces where the slice is smooth,
/// graded towards nearby singular points (box [lo, hi] relative to the sphere centre, every axis overlapping
/// [-R, R]). Within ~1e-16 of the sphere volume for most cuts, up to ~2e-13 when a corner or an edge line lies
/// near the sphere. Kept as an independent check of the closed forms (tests/dem/averaging/test_overlap.cpp).
[[nodiscard]] double sliced_along_z(const std::array<double, 3>& lo, const std::array<double, 3>& hi, double R);
}  // namespace detail

}  // namespace ssdrag::dem::averaging
