#pragma once
/// \file overlap.hpp
/// \brief Exact volume of a sphere inside an axis-aligned box (the part of a particle that lies in a control
/// volume), for the solids fractions of Shah & Jalali (2020), section 3.2.
///
/// Method (docs/averaging.md): spheres entirely inside or outside, cut by one face only (a spherical cap,
/// pi h^2 (3R - h) / 3) and cut by the planes of two axes (at a box edge, the common case after a face cut) are
/// closed forms; the last a sum of "quarter" volumes {u >= a, v >= b} of the ball,
/// (2 R^3 atan2(R c, a b) - b (3R^2 - b^2) atan2(c, a) - a (3R^2 - a^2) atan2(c, b) + 2 a b c) / 3 with
/// c = sqrt(R^2 - a^2 - b^2), one of them for a particle at a CV edge. Cut by the planes of all three axes (a
/// corner) the sphere is sliced along z, each slice a disc inside a rectangle (inclusion-exclusion over four
/// quadrant-type regions), a closed form in H(x) = (x sqrt(rho^2 - x^2) + rho^2 asin(x / rho)) / 2 (at a
/// line's crossing of the circle from atan2, which stays accurate when the line passes near the centre),
/// smooth except where the slice radius equals a line's or a corner's distance; the range is split there and
/// each piece integrated by Gauss-Legendre after a cubic change of variable that removes the (u - u_k)^(3/2)
/// behaviour at the break points, pieces graded towards a nearby singular point beyond their ends (a sphere
/// tip, the next break point). Measured against mpmath at 34 digits (tests/dem/averaging/overlap_reference.py):
/// corners and edges with planes down to 1e-15 R from the centre within 1.0e-16 of the sphere volume; 300
/// random edge cuts within 4.2e-16 of a finer long-double integration (tests/dem/averaging/test_overlap.cpp).
#include <array>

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

/// \brief Volume [m^3] of the sphere (centre, radius) inside the box.
/// \param centre_m sphere centre [m]
/// \param radius_m sphere radius [m], >= 0
/// \param box axis-aligned box with lo <= hi componentwise
/// \return a value in [0, 4/3 pi R^3]; exact for spheres inside, outside, cut by one face; otherwise within
/// ~5e-16 x 4/3 pi R^3 of the exact value (measured, see above).
[[nodiscard]] double sphere_box_volume(const Vec3& centre_m, double radius_m, const Box& box);

namespace detail {
/// The general path of sphere_box_volume for any cut: slices along z (box [lo, hi] relative to the sphere
/// centre, every axis overlapping [-R, R]). Exposed for the test that prints its error beside the two-axis path's.
[[nodiscard]] double sliced_along_z(const std::array<double, 3>& lo, const std::array<double, 3>& hi, double R);
}  // namespace detail

/// Volume of a sphere [m^3], 4/3 pi R^3.
[[nodiscard]] double sphere_volume(double radius_m);

}  // namespace ssdrag::dem::averaging
