/// \file overlap.cpp
/// \brief Sphere-box overlap volume (see overlap.hpp for the method).
#include "dem/averaging/overlap.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

namespace ssdrag::dem::averaging {
namespace {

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

/// Volume of a spherical cap of height h in [0, 2R].
double cap_volume(double h, double radius) {
  h = std::clamp(h, 0.0, 2.0 * radius);
  return pi * h * h * (3.0 * radius - h) / 3.0;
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

}  // namespace

double sphere_volume(double radius_m) { return 4.0 / 3.0 * pi * radius_m * radius_m * radius_m; }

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

double sphere_box_volume(const Vec3& c, double R, const Box& box) {
  if (!(R > 0.0)) return 0.0;
  // Box relative to the sphere centre.
  const std::array<double, 3> lo{box.lo.x - c.x, box.lo.y - c.y, box.lo.z - c.z};
  const std::array<double, 3> hi{box.hi.x - c.x, box.hi.y - c.y, box.hi.z - c.z};
  int cut_axes = 0;
  std::array<std::size_t, 3> cut{};
  for (std::size_t a = 0; a < 3; ++a) {
    if (lo[a] >= R || hi[a] <= -R || hi[a] <= lo[a]) return 0.0;  // disjoint slabs
    if (lo[a] > -R || hi[a] < R) cut[static_cast<std::size_t>(cut_axes++)] = a;
  }
  const double full = sphere_volume(R);
  if (cut_axes == 0) return full;
  if (cut_axes == 1) {
    // Only the two planes of one axis cut the sphere: the sphere minus one or two disjoint caps.
    const std::size_t a = cut[0];
    double v = full;
    if (lo[a] > -R) v -= cap_volume(lo[a] + R, R);
    if (hi[a] < R) v -= cap_volume(R - hi[a], R);
    return std::clamp(v, 0.0, full);
  }
  if (cut_axes == 2) {
    // A particle at a CV edge (the common case after a face cut): closed form.
    const std::size_t u = cut[0], v = cut[1];
    return std::clamp(two_axis_volume(lo[u], hi[u], lo[v], hi[v], R), 0.0, full);
  }
  return std::clamp(detail::sliced_along_z(lo, hi, R), 0.0, full);
}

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
