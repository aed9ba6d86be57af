#pragma once
/// \file overlap.hpp
/// \brief Exact volume of a sphere inside an axis-aligned box (the part of a particle that lies in a control
/// volume), for the solids fractions of Shah & Jalali (2020), section 3.2.
///
/// Method (semi-analytic, see docs/averaging.md): the box is intersected slice by slice along z. The area of
/// a disc inside a rectangle is exact in closed form (inclusion-exclusion over four quadrant-type regions
/// x <= a, y <= b, each integrated analytically with H(x) = (x sqrt(rho^2 - x^2) + rho^2 asin(x / rho)) / 2).
/// That area is a smooth function of z except where the slice radius equals the distance to a face line or
/// to a rectangle corner; the z range is split there, and each smooth piece is integrated by Gauss-Legendre
/// after a cubic change of variable that removes the (z - z_k)^(3/2) behaviour at the break points. Spheres
/// entirely inside or outside, and spheres cut by one face only (a spherical cap, pi h^2 (3R - h) / 3), are
/// exact closed forms. Error of the quadrature path below 1e-13 of the sphere volume (tests/dem/averaging/test_overlap.cpp).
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
/// 1e-13 x 4/3 pi R^3 of the exact value.
[[nodiscard]] double sphere_box_volume(const Vec3& centre_m, double radius_m, const Box& box);

/// Volume of a sphere [m^3], 4/3 pi R^3.
[[nodiscard]] double sphere_volume(double radius_m);

}  // namespace ssdrag::dem::averaging
