/// \file overlap.cpp
/// \brief Sphere-box overlap volume (see overlap.hpp for the method).
#include "dem/averaging/overlap.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>

namespace ssdrag::dem::averaging {
namespace {

using detail::cap_volume;

constexpr double pi = std::numbers::pi;

/// H(x) = int_0^x sqrt(rho^2 - t^2) dt for x in [-rho, rho] (x is clamped).
double chord_integral(double x, double rho) {
  x = std::clamp(x, -rho, rho);
  const double s = std::sqrt(std::max(0.0, rho * rho - x * x));
  return 0.5 * (x * s + rho * rho * std::asin(x / rho));
}

/// Area of the disc of radius rho (centre at the origin) inside {x <= a, y <= b}: the integral over
/// x <= a of the length of the vertical chord [-h, h], h = sqrt(rho^2 - x^2), that lies below y = b.
/// That length is 2h where h < b (b >= 0), 0 where h < -b (b < 0), and b + h where |b| <= h.
double quadrant_area(double a, double b, double rho) {
  if (rho <= 0.0 || a <= -rho || b <= -rho) return 0.0;
  const double amax = std::min(a, rho);
  if (b >= rho) return 2.0 * (chord_integral(amax, rho) - chord_integral(-rho, rho));
  const double xb = std::sqrt(std::max(0.0, rho * rho - b * b));  // where h = |b|
  // H(+-xb) from sqrt(rho^2 - xb^2) = |b| and atan2: asin(xb / rho) is ill-conditioned when the line y = b
  // passes near the centre (xb / rho -> 1), ~1e-16 rho / |b| per slice.
  const double h_xb = 0.5 * (xb * std::abs(b) + rho * rho * std::atan2(xb, std::abs(b)));
  const auto H = [&](double x) {
    if (x == xb) return h_xb;
    if (x == -xb) return -h_xb;  // H is odd
    return chord_integral(x, rho);
  };
  double area = 0.0;
  const auto outer = [&](double lo, double hi) {
    if (b < 0.0 || hi <= lo) return 0.0;
    return 2.0 * (H(hi) - H(lo));
  };
  const auto inner = [&](double lo, double hi) {
    if (hi <= lo) return 0.0;
    return b * (hi - lo) + H(hi) - H(lo);
  };
  area += outer(-rho, std::min(amax, -xb));
  area += inner(-xb, std::min(amax, xb));
  area += outer(xb, amax);
  return area;
}

/// Gauss-Legendre nodes and weights on [0, 1], computed once by Newton's method on P_n.
template <int N>
struct GaussLegendre {
  std::array<double, N> t{}, w{};
  GaussLegendre() {
    for (int i = 0; i < N; ++i) {
      double x = std::cos(pi * (i + 0.75) / (N + 0.5));
      double dp = 1.0;
      for (int it = 0; it < 100; ++it) {
        double p0 = 1.0, p1 = x;
        for (int k = 2; k <= N; ++k) {
          const double p2 = ((2.0 * k - 1.0) * x * p1 - (k - 1.0) * p0) / k;
          p0 = p1;
          p1 = p2;
        }
        dp = N * (x * p1 - p0) / (x * x - 1.0);
        const double dx = p1 / dp;
        x -= dx;
        if (std::abs(dx) < 1e-16) break;
      }
      const auto k = static_cast<std::size_t>(i);
      t[k] = 0.5 * (1.0 - x);
      w[k] = 1.0 / ((1.0 - x * x) * dp * dp);  // = (2 / ((1 - x^2) P'^2)) / 2 on [0, 1]
    }
  }
};

constexpr int kNodes = 24;  // 16 leaves ~1e-10 near a corner crossing, 24 ~1e-14
const GaussLegendre<kNodes>& rule() {
  static const GaussLegendre<kNodes> r;
  return r;
}

/// Integral of f over [ua, ub], f smooth inside: Gauss-Legendre after u = ua + len (3t^2 - 2t^3), which
/// smooths (u - u_k)^(3/2) at both ends.
template <class F>
double integrate_piece(double ua, double ub, F& f) {
  const auto& gl = rule();
  const double len = ub - ua;
  if (len <= 0.0) return 0.0;
  double piece = 0.0;
  for (std::size_t i = 0; i < static_cast<std::size_t>(kNodes); ++i) {
    const double t = gl.t[i];
    piece += gl.w[i] * 6.0 * t * (1.0 - t) * f(ua + len * t * t * (3.0 - 2.0 * t));
  }
  return piece * len;
}

/// Integral over the sorted break points br[0..nb) of a slice area f(u) of a sphere of radius R sliced along
/// u. Each piece's integrand is singular just beyond its ends: at a tip u = +-R (slice radius 0) or at the
/// neighbouring break point. A piece whose nearest such point lies at e < len/8 beyond an end is graded
/// towards that end (sub-piece boundaries at 4e, 16e, 64e, ... from it), so that no sub-piece is much longer
/// than its distance to the singularity (Gauss-Legendre converges slowly near one outside the interval).
template <class F>
double integrate_pieces(double* br, std::size_t nb, double R, F&& f) {
  for (std::size_t i = 1; i < nb; ++i) {  // insertion sort: at most 18 points
    for (std::size_t j = i; j > 0 && br[j] < br[j - 1]; --j) std::swap(br[j], br[j - 1]);
  }
  double v = 0.0;
  for (std::size_t k = 0; k + 1 < nb; ++k) {
    const double ua = br[k], ub = br[k + 1];
    const double len = ub - ua;
    if (len <= 0.0) continue;
    // Distances to the nearest singular point beyond each end: the tip, or the neighbouring break point.
    double ea = R + ua, eb = R - ub;
    if (k > 0 && ua - br[k - 1] > 0.0) ea = std::min(ea, ua - br[k - 1]);
    if (k + 2 < nb && br[k + 2] - ub > 0.0) eb = std::min(eb, br[k + 2] - ub);
    const bool grade_a = ea > 0.0 && ea < 0.125 * len, grade_b = eb > 0.0 && eb < 0.125 * len;
    if (!grade_a && !grade_b) {
      v += integrate_piece(ua, ub, f);
      continue;
    }
    // Sub-piece boundaries: from each graded end, e * 4^j (j >= 1) until the middle of the piece.
    const double mid = ua + 0.5 * len;
    double lo = ua;
    if (grade_a) {
      for (double d = 4.0 * ea; ua + d < mid; d *= 4.0) {
        v += integrate_piece(lo, ua + d, f);
        lo = ua + d;
      }
    }
    double hi = ub;
    double tail = 0.0;  // the graded sub-pieces at the b end, from ub downwards
    if (grade_b) {
      for (double d = 4.0 * eb; ub - d > mid; d *= 4.0) {
        tail += integrate_piece(ub - d, hi, f);
        hi = ub - d;
      }
    }
    v += integrate_piece(lo, hi, f) + tail;
  }
  return v;
}

/// Volume of the ball of radius R where u >= t (one plane): a cap of height R - t, the whole ball for t <= -R.
double above_plane(double t, double R) { return cap_volume(R - t, R); }

/// Volume of the ball of radius R (centre at the origin) where u >= a and v >= b (two perpendicular planes).
/// With c = sqrt(R^2 - a^2 - b^2) (the planes' common line leaves the ball at w = +-c), the slices along u
/// integrated in closed form (docs/averaging.md):
///   W = (2 R^3 atan2(R c, a b) - b (3R^2 - b^2) atan2(c, a) - a (3R^2 - a^2) atan2(c, b) + 2 a b c) / 3,
/// valid when a >= 0 or b >= 0 (each slice then a disc segment); both planes past the centre are reduced to
/// that by mirroring one, {v >= b} = ball minus {v >= -b} mirrored. Angles come from atan2 only (asin and
/// acos lose digits near +-1, where a plane passes near the centre or the corner near the surface).
double quarter_volume(double a, double b, double R) {
  if (a >= R || b >= R) return 0.0;
  if (a <= -R) return above_plane(b, R);
  if (b <= -R) return above_plane(a, R);
  if (a < 0.0 && b < 0.0) return above_plane(a, R) - quarter_volume(a, -b, R);
  const double c2 = R * R - a * a - b * b;
  if (!(c2 > 0.0)) {
    // The planes' line misses the ball: one plane decides (the one with the non-negative offset when the
    // other is past the centre), or the corner lies outside (both non-negative: nothing).
    if (a < 0.0) return above_plane(b, R);
    if (b < 0.0) return above_plane(a, R);
    return 0.0;
  }
  const double c = std::sqrt(c2);
  const double w = 2.0 * R * R * R * std::atan2(R * c, a * b) - b * (3.0 * R * R - b * b) * std::atan2(c, a) -
                   a * (3.0 * R * R - a * a) * std::atan2(c, b) + 2.0 * a * b * c;
  return std::max(0.0, w / 3.0);
}

/// A cut axis' slab [lo, hi] as half-spaces {u >= t} with signs: one when only one plane cuts the ball (the
/// slab mirrored to u >= t if it is the upper plane), two when both do ({u >= lo} minus {u >= hi}).
struct HalfSpaces {
  std::array<double, 2> t{}, sign{};
  int n = 0;
};
HalfSpaces half_spaces(double lo, double hi, double R) {
  if (lo <= -R) return {{-hi, 0.0}, {1.0, 0.0}, 1};
  if (hi >= R) return {{lo, 0.0}, {1.0, 0.0}, 1};
  return {{lo, hi}, {1.0, -1.0}, 2};
}

/// Sphere (radius R, centre at the origin) inside u0 <= u <= u1, v0 <= v <= v1, the third axis uncut: a sum of
/// quarter volumes, one for a particle at a CV edge (one plane of each axis cuts it).
double two_axis_volume(double u0, double u1, double v0, double v1, double R) {
  const HalfSpaces u = half_spaces(u0, u1, R), v = half_spaces(v0, v1, R);
  double volume = 0.0;
  for (int i = 0; i < u.n; ++i)
    for (int j = 0; j < v.n; ++j) volume += u.sign[i] * v.sign[j] * quarter_volume(u.t[i], v.t[j], R);
  return volume;
}

/// Angle [rad] subtended at the centre of the circle where the ball meets the plane u = p (radius rho,
/// rho^2 = R^2 - p^2), by its arc in the quadrant v >= q, w >= r whose corner lies inside the circle
/// (D^2 = rho^2 - q^2 - r^2 > 0). The arc runs from (q, d_q) to (d_r, r), d_q = sqrt(rho^2 - q^2) and
/// d_r = sqrt(rho^2 - r^2), so Delta = pi/2 - atan(q / d_q) - atan(r / d_r) = atan2(d_q d_r - q r, q d_r + r d_q)
/// by the tangent's addition theorem. d_q d_r - q r vanishes as the corner nears the circle; there (q r >= 0)
/// it is taken as rho^2 D^2 / (d_q d_r + q r), a quotient of sums of positive terms, so no digits are lost.
double arc_angle(double rho2, double q, double r, double d_q, double d_r, double D2) {
  const double sine = q * r >= 0.0 ? rho2 * D2 / (d_q * d_r + q * r) : d_q * d_r - q * r;
  return std::atan2(sine, q * d_r + r * d_q);
}

/// Volume of the ball of radius R (centre at the origin) where u >= a, v >= b, w >= c, the corner (a, b, c)
/// inside the ball (any signs). The boundary is three plane faces and a spherical triangle whose sides are
/// arcs of small circles, and the divergence theorem with the field r/3 (div = 1, r.n = R on the sphere,
/// -a on the face u = a) gives
///   V = (R S - a A_a - b A_b - c A_c) / 3,
/// S the spherical triangle's area and A_a the face on u = a: the disc of radius rho_a = sqrt(R^2 - a^2) in
/// the quadrant v >= b, w >= c, rho_a^2 Delta_a / 2 + b c - (b d_ab + c d_ac) / 2 (shoelace formula over the
/// corner, the arc's ends and the arc), d_ab = sqrt(R^2 - a^2 - b^2) where the edge u = a, v = b meets the
/// sphere. Gauss-Bonnet: S / R^2 = theta_ab + theta_ac + theta_bc - pi - (a Delta_a + b Delta_b + c Delta_c) / R,
/// theta_ab = atan2(R d_ab, a b) the triangle's angle on the edge u = a, v = b (the angle between the planes'
/// normals projected on the tangent plane), a / (R rho_a) the geodesic curvature of the arc on u = a (length
/// rho_a Delta_a). Collected (docs/averaging.md):
///   3 V = R^3 (theta_ab + theta_ac + theta_bc - pi) - sum over the planes of a (3R^2 - a^2) Delta_a / 2
///         + a b d_ab + a c d_ac + b c d_bc - 3 a b c.
double octant_corner_inside(double a, double b, double c, double D2, double R) {
  const double R2 = R * R, a2 = a * a, b2 = b * b, c2 = c * c;
  const double d_ab = std::sqrt(std::max(0.0, R2 - a2 - b2)), d_ac = std::sqrt(std::max(0.0, R2 - a2 - c2)),
               d_bc = std::sqrt(std::max(0.0, R2 - b2 - c2));
  const double angles = std::atan2(R * d_ab, a * b) + std::atan2(R * d_ac, a * c) + std::atan2(R * d_bc, b * c);
  const double arcs = a * (3.0 * R2 - a2) * arc_angle(R2 - a2, b, c, d_ab, d_ac, D2) +
                      b * (3.0 * R2 - b2) * arc_angle(R2 - b2, a, c, d_ab, d_bc, D2) +
                      c * (3.0 * R2 - c2) * arc_angle(R2 - c2, a, b, d_ac, d_bc, D2);
  const double v = R2 * R * (angles - pi) - 0.5 * arcs + a * b * d_ab + a * c * d_ac + b * c * d_bc - 3.0 * a * b * c;
  return std::max(0.0, v / 3.0);
}

constexpr double unconstrained = -std::numeric_limits<double>::infinity();

/// Volume of the ball where u >= t[0], v >= t[1], w >= t[2], each offset >= 0 or `unconstrained`, the corner
/// outside the ball when all three are finite: the ball, a cap, a quarter, or nothing.
double nonnegative_part(const std::array<double, 3>& t, double R) {
  const auto unbounded = [](double x) { return x == unconstrained; };
  if (unbounded(t[0]) && unbounded(t[1])) return above_plane(t[2], R);  // the whole ball if t[2] too
  if (unbounded(t[0]) && unbounded(t[2])) return above_plane(t[1], R);
  if (unbounded(t[1]) && unbounded(t[2])) return above_plane(t[0], R);
  if (unbounded(t[0])) return quarter_volume(t[1], t[2], R);
  if (unbounded(t[1])) return quarter_volume(t[0], t[2], R);
  if (unbounded(t[2])) return quarter_volume(t[0], t[1], R);
  return 0.0;
}

/// Volume of the ball of radius R (centre at the origin) where u >= a, v >= b and w >= c (an "octant", the
/// three planes of a box corner). With the corner inside the ball one closed form covers every sign. With
/// it outside, a negative offset's half-space is the ball minus its mirror image ({w >= c} = ball minus
/// {w >= -c} mirrored); expanded over the negative offsets (inclusion-exclusion) the octant is a signed sum
/// of parts with non-negative offsets only -- the ball, caps, quarters -- each small when its planes are far
/// from the centre, so no two large terms cancel.
double octant_volume(double a, double b, double c, double R) {
  const double D2 = R * R - a * a - b * b - c * c;  // the corner's squared depth inside the sphere
  if (D2 > 0.0) return octant_corner_inside(a, b, c, D2, R);
  const std::array<double, 3> t{a, b, c};
  double volume = 0.0;
  for (unsigned mirrored = 0; mirrored < 8; ++mirrored) {
    // Bit k set: axis k's half-space replaced by its mirror image, with a minus sign; clear: by the whole
    // ball. Only negative offsets take part; the others are kept as they are (in the term with their bit clear).
    std::array<double, 3> s{};
    double sign = 1.0;
    bool term = true;
    for (std::size_t k = 0; k < 3; ++k) {
      const bool bit = ((mirrored >> k) & 1U) != 0U;
      if (t[k] >= 0.0) {
        s[k] = t[k];
        term = term && !bit;
      } else {
        s[k] = bit ? -t[k] : unconstrained;
        sign = bit ? -sign : sign;
      }
    }
    if (term) volume += sign * nonnegative_part(s, R);
  }
  return volume;
}

/// Sphere (radius R, centre at the origin) inside the box [lo, hi], every axis cut: a sum of octant volumes,
/// one for a particle at a CV corner (one plane of each axis cuts it), up to eight.
double three_axis_volume(const std::array<double, 3>& lo, const std::array<double, 3>& hi, double R) {
  const HalfSpaces x = half_spaces(lo[0], hi[0], R), y = half_spaces(lo[1], hi[1], R),
                   z = half_spaces(lo[2], hi[2], R);
  double volume = 0.0;
  for (int i = 0; i < x.n; ++i)
    for (int j = 0; j < y.n; ++j)
      for (int k = 0; k < z.n; ++k)
        volume += x.sign[i] * y.sign[j] * z.sign[k] * octant_volume(x.t[i], y.t[j], z.t[k], R);
  return volume;
}

}  // namespace

double disc_rectangle_area(double rho, double x0, double x1, double y0, double y1) {
  if (rho <= 0.0) return 0.0;
  x0 = std::max(x0, -rho);
  y0 = std::max(y0, -rho);
  x1 = std::min(x1, rho);
  y1 = std::min(y1, rho);
  if (x1 <= x0 || y1 <= y0) return 0.0;
  if (x0 <= -rho && y0 <= -rho && x1 >= rho && y1 >= rho) return pi * rho * rho;
  const double a = quadrant_area(x1, y1, rho) - quadrant_area(x0, y1, rho) - quadrant_area(x1, y0, rho) +
                   quadrant_area(x0, y0, rho);
  return std::clamp(a, 0.0, pi * rho * rho);
}

namespace detail {

double edge_or_corner_volume(const std::array<double, 3>& lo, const std::array<double, 3>& hi, std::size_t cut_axes,
                             const std::array<std::size_t, 3>& cut, double R) {
  const double full = sphere_volume(R);
  if (cut_axes == 2) {
    // A particle at a CV edge (the common case after a face cut): closed form.
    const std::size_t u = cut[0], v = cut[1];
    return std::clamp(two_axis_volume(lo[u], hi[u], lo[v], hi[v], R), 0.0, full);
  }
  // A particle at a CV corner: closed form.
  return std::clamp(three_axis_volume(lo, hi, R), 0.0, full);
}

}  // namespace detail

namespace detail {

double sliced_along_z(const std::array<double, 3>& lo, const std::array<double, 3>& hi, double R) {
  // The exact slice area over z, split where the slice is not smooth (its radius reaching a face line or a
  // rectangle corner).
  const double z0 = std::max(lo[2], -R), z1 = std::min(hi[2], R);
  std::array<double, 2 + 2 * 8> br{};
  std::size_t nb = 0;
  br[nb++] = z0;
  br[nb++] = z1;
  const std::array<double, 8> squares{lo[0] * lo[0], hi[0] * hi[0], lo[1] * lo[1], hi[1] * hi[1],
                                      lo[0] * lo[0] + lo[1] * lo[1], lo[0] * lo[0] + hi[1] * hi[1],
                                      hi[0] * hi[0] + lo[1] * lo[1], hi[0] * hi[0] + hi[1] * hi[1]};
  for (const double s : squares) {
    if (s >= R * R) continue;
    const double z = std::sqrt(R * R - s);
    if (z > z0 && z < z1) br[nb++] = z;
    if (-z > z0 && -z < z1) br[nb++] = -z;
  }
  return integrate_pieces(br.data(), nb, R, [&](double z) {
    const double rho = std::sqrt(std::max(0.0, R * R - z * z));
    return disc_rectangle_area(rho, lo[0], hi[0], lo[1], hi[1]);
  });
}

}  // namespace detail

}  // namespace ssdrag::dem::averaging
