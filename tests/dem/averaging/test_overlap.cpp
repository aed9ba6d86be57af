// Sphere-box overlap volumes against independent integration (midpoint quadrature of z-chords, Monte Carlo),
// exact caps and partitions; alpha_s of a lattice with a known solids fraction.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>
#include <vector>

#include "dem/averaging/control_volumes.hpp"
#include "dem/averaging/overlap.hpp"

namespace av = ssdrag::dem::averaging;
using ssdrag::dem::Vec3;

namespace {

constexpr double pi = std::numbers::pi;

/// Independent reference: midpoint rule in (x, y) over the box, exact z-chord of the sphere clipped to the box.
double chord_quadrature(const Vec3& c, double R, const av::Box& b, int n) {
  const double x0 = std::max(b.lo.x, c.x - R), x1 = std::min(b.hi.x, c.x + R);
  const double y0 = std::max(b.lo.y, c.y - R), y1 = std::min(b.hi.y, c.y + R);
  if (x1 <= x0 || y1 <= y0) return 0.0;
  const double hx = (x1 - x0) / n, hy = (y1 - y0) / n;
  double v = 0.0;
  for (int i = 0; i < n; ++i) {
    const double x = x0 + (i + 0.5) * hx - c.x;
    for (int j = 0; j < n; ++j) {
      const double y = y0 + (j + 0.5) * hy - c.y;
      const double q = R * R - x * x - y * y;
      if (q <= 0.0) continue;
      const double h = std::sqrt(q);
      const double lo = std::max(b.lo.z, c.z - h), hi = std::min(b.hi.z, c.z + h);
      if (hi > lo) v += hi - lo;
    }
  }
  return v * hx * hy;
}

/// Independent reference: Monte Carlo over the sphere's bounding cube. Returns the estimate and its sigma.
std::pair<double, double> monte_carlo(const Vec3& c, double R, const av::Box& b, int n, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-R, R);
  int hit = 0;
  for (int i = 0; i < n; ++i) {
    const double x = u(rng), y = u(rng), z = u(rng);
    if (x * x + y * y + z * z > R * R) continue;
    const double px = c.x + x, py = c.y + y, pz = c.z + z;
    if (px >= b.lo.x && px <= b.hi.x && py >= b.lo.y && py <= b.hi.y && pz >= b.lo.z && pz <= b.hi.z) ++hit;
  }
  const double cube = 8.0 * R * R * R;
  const double p = static_cast<double>(hit) / n;
  return {p * cube, std::sqrt(p * (1.0 - p) / n) * cube};
}

const av::Box unit_box{{-1.0, -1.0, -1.0}, {1.0, 1.0, 1.0}};

}  // namespace

TEST(Overlap, InsideAndOutsideAreExact) {
  const double R = 0.3;
  EXPECT_DOUBLE_EQ(av::sphere_box_volume({0.1, -0.2, 0.3}, R, unit_box), 4.0 / 3.0 * pi * R * R * R);
  EXPECT_EQ(av::sphere_box_volume({1.31, 0.0, 0.0}, R, unit_box), 0.0);
  EXPECT_EQ(av::sphere_box_volume({1.25, 1.25, 0.0}, R, unit_box), 0.0);  // near an edge, outside: distance 0.354
  EXPECT_EQ(av::sphere_box_volume({1.2, 1.2, 1.2}, R, unit_box), 0.0);    // near a corner, outside
}

TEST(Overlap, FaceCutIsASphericalCap) {
  const double R = 0.3;
  for (const double d : {-0.29, -0.2, -0.05, 0.0, 0.1, 0.25}) {
    // Sphere centre at x = 1 + d: the part inside x <= 1 is a cap of height R - d.
    const double h = R - d;
    const double cap = pi * h * h * (3.0 * R - h) / 3.0;
    EXPECT_NEAR(av::sphere_box_volume({1.0 + d, 0.2, -0.1}, R, unit_box), cap, 1e-15) << d;
    EXPECT_NEAR(chord_quadrature({1.0 + d, 0.2, -0.1}, R, unit_box, 1500), cap, 2e-5 * cap) << d;
  }
}

TEST(Overlap, QuarterAndEighthSpheresAreExact) {
  const double R = 0.7;
  const double full = 4.0 / 3.0 * pi * R * R * R;
  const av::Box quarter{{0.0, 0.0, -5.0}, {5.0, 5.0, 5.0}};
  const av::Box eighth{{0.0, 0.0, 0.0}, {5.0, 5.0, 5.0}};
  EXPECT_NEAR(av::sphere_box_volume({0, 0, 0}, R, quarter), full / 4.0, 1e-13 * full);
  EXPECT_NEAR(av::sphere_box_volume({0, 0, 0}, R, eighth), full / 8.0, 1e-13 * full);
}

TEST(Overlap, PartitionsAddUpToTheWholeSphere) {
  // Eight boxes meeting at an arbitrary point inside the sphere partition it: the volumes must add up.
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-0.9, 0.9);
  for (int trial = 0; trial < 200; ++trial) {
    const double R = 1.0;
    const Vec3 p{u(rng), u(rng), u(rng)};
    double sum = 0.0;
    for (int k = 0; k < 8; ++k) {
      const av::Box b{{(k & 1) ? p.x : -3.0, (k & 2) ? p.y : -3.0, (k & 4) ? p.z : -3.0},
                      {(k & 1) ? 3.0 : p.x, (k & 2) ? 3.0 : p.y, (k & 4) ? 3.0 : p.z}};
      sum += av::sphere_box_volume({0, 0, 0}, R, b);
    }
    EXPECT_NEAR(sum, 4.0 / 3.0 * pi, 1e-12) << trial;
  }
}

TEST(Overlap, EdgesAndCornersAgreeWithIndependentQuadrature) {
  const double R = 0.3;
  const double full = 4.0 / 3.0 * pi * R * R * R;
  const std::vector<Vec3> centres{
      {1.0, 1.0, 0.0},     {0.9, 1.1, 0.3},   {1.15, 0.85, -0.5},  // edges
      {1.0, 1.0, 1.0},     {0.8, 0.9, 0.95},  {1.1, 1.1, 1.05},    // corners
      {-0.95, 0.85, -1.1}, {0.75, 0.75, 0.75},                     // corners, mostly inside / across
  };
  double worst = 0.0;
  for (const Vec3& c : centres) {
    const double v = av::sphere_box_volume(c, R, unit_box);
    const double q = chord_quadrature(c, R, unit_box, 3000);
    worst = std::max(worst, std::abs(v - q) / full);
    EXPECT_NEAR(v, q, 1e-5 * full) << c.x << " " << c.y << " " << c.z;
  }
  RecordProperty("worst_relative_error_vs_quadrature", std::to_string(worst));
}

TEST(Overlap, RandomSpheresAgreeWithMonteCarlo) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.4, 1.4), ur(0.05, 0.6);
  for (int trial = 0; trial < 40; ++trial) {
    const Vec3 c{u(rng), u(rng), u(rng)};
    const double R = ur(rng);
    const double v = av::sphere_box_volume(c, R, unit_box);
    const auto [mc, sigma] = monte_carlo(c, R, unit_box, 200000, static_cast<unsigned>(trial));
    EXPECT_NEAR(v, mc, 5.0 * sigma + 1e-12) << trial;
  }
}

/// Independent reference for a sphere (centre at the origin) cut by the planes of exactly two axes: the
/// slice area along each cut axis in turn (a disc within a strip, closed form in long double), integrated by
/// 256 Gauss-Legendre-8 panels per smooth piece after the same end-smoothing substitution -- far finer than
/// the 24-node rule, so its own error is at rounding level. Returns the more accurate of the two slicings
/// (the one whose break points are farther from the tips), as judged by agreement at two resolutions.
long double edge_reference(const std::array<double, 3>& lo, const std::array<double, 3>& hi, double R) {
  static const long double xg[8] = {-0.9602898564975362316835609L, -0.7966664774136267395915539L,
                                    -0.5255324099163289858177390L, -0.1834346424956498049394761L,
                                    0.1834346424956498049394761L,  0.5255324099163289858177390L,
                                    0.7966664774136267395915539L,  0.9602898564975362316835609L};
  static const long double wg[8] = {0.1012285362903762591525314L, 0.2223810344533744705443560L,
                                    0.3137066458778872873379622L, 0.3626837833783619829651504L,
                                    0.3626837833783619829651504L, 0.3137066458778872873379622L,
                                    0.2223810344533744705443560L, 0.1012285362903762591525314L};
  const long double r = R;
  auto strip = [&](long double rho, long double v0, long double v1) -> long double {
    if (rho <= 0) return 0;
    const long double l = std::max(v0, -rho), h = std::min(v1, rho);
    if (h <= l) return 0;
    auto H = [&](long double x) { return 0.5L * (x * std::sqrt(std::max(0.0L, rho * rho - x * x)) + rho * rho * std::asin(x / rho)); };
    return 2 * (H(h) - H(l));
  };
  std::vector<std::size_t> cut;
  for (std::size_t k = 0; k < 3; ++k) {
    if (lo[k] > -R || hi[k] < R) cut.push_back(k);
  }
  auto along = [&](std::size_t u, std::size_t v, int panels) {
    const long double a0 = std::max<long double>(lo[u], -r), a1 = std::min<long double>(hi[u], r);
    std::vector<long double> br{a0, a1};
    for (const long double vk : {static_cast<long double>(lo[v]), static_cast<long double>(hi[v])}) {
      if (vk * vk >= r * r) continue;
      const long double q = std::sqrt(r * r - vk * vk);
      if (q > a0 && q < a1) br.push_back(q);
      if (-q > a0 && -q < a1) br.push_back(-q);
    }
    std::sort(br.begin(), br.end());
    long double total = 0;
    for (std::size_t k = 0; k + 1 < br.size(); ++k) {
      const long double ua = br[k], len = br[k + 1] - br[k];
      for (int p = 0; p < panels; ++p) {
        for (int i = 0; i < 8; ++i) {
          const long double t = (p + 0.5L * (xg[i] + 1)) / panels;
          const long double x = ua + len * t * t * (3 - 2 * t);
          total += wg[i] * 0.5L / panels * 6 * t * (1 - t) * len *
                   strip(std::sqrt(std::max(0.0L, r * r - x * x)), lo[v], hi[v]);
        }
      }
    }
    return total;
  };
  const long double a = along(cut[0], cut[1], 256), a2 = along(cut[0], cut[1], 512);
  const long double b = along(cut[1], cut[0], 256), b2 = along(cut[1], cut[0], 512);
  return std::abs(a - a2) <= std::abs(b - b2) ? a2 : b2;
}

TEST(Overlap, EdgePathIsAccurateToRounding) {
  // Spheres cut by the planes of exactly two axes (at a box edge) take the two-axis path (slices along a cut
  // axis, graded near the tips). Against a much finer long-double integration: within 1e-14 of the sphere
  // volume, planes 1e-3 R from the centre included (exactly through it: HardCuts below); the general path
  // (slices along z) printed for comparison.
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-0.45, 0.45), ur(0.05, 0.5);
  int edges = 0;
  double worst = 0.0, worst_general = 0.0;
  for (int trial = 0; trial < 300; ++trial) {
    const double R = ur(rng);
    // Near the edge of two faces, the third axis well inside; sometimes both planes of one axis cut (a box
    // narrower than the sphere along that axis); every fourth trial a plane through or near the centre.
    const int axis = trial % 3;
    std::array<double, 3> c{};
    c[static_cast<std::size_t>(axis)] = 0.5 * u(rng);
    c[static_cast<std::size_t>((axis + 1) % 3)] = (trial & 4 ? 1.0 : -1.0) + u(rng) * R * 2.0;
    c[static_cast<std::size_t>((axis + 2) % 3)] = (trial & 8 ? 1.0 : -1.0) + u(rng) * R * 2.0;
    if (trial % 4 == 1) c[static_cast<std::size_t>((axis + 2) % 3)] = (trial & 8 ? 1.0 : -1.0) + 1e-3 * R * u(rng);
    av::Box b = unit_box;
    if (trial % 5 == 0) {
      const double half = 0.8 * R;
      const auto k = static_cast<std::size_t>((axis + 1) % 3);
      (k == 0 ? b.lo.x : k == 1 ? b.lo.y : b.lo.z) = c[k] - half;
      (k == 0 ? b.hi.x : k == 1 ? b.hi.y : b.hi.z) = c[k] + half;
    }
    const std::array<double, 3> lo{b.lo.x - c[0], b.lo.y - c[1], b.lo.z - c[2]};
    const std::array<double, 3> hi{b.hi.x - c[0], b.hi.y - c[1], b.hi.z - c[2]};
    int cut = 0;
    bool disjoint = false;
    for (std::size_t a = 0; a < 3; ++a) {
      disjoint = disjoint || lo[a] >= R || hi[a] <= -R;
      cut += (lo[a] > -R || hi[a] < R) ? 1 : 0;
    }
    if (disjoint || cut != 2) continue;
    ++edges;
    const double full = 4.0 / 3.0 * pi * R * R * R;
    const auto ref = static_cast<double>(edge_reference(lo, hi, R));
    const double v = av::sphere_box_volume({c[0], c[1], c[2]}, R, b);
    worst = std::max(worst, std::abs(v - ref) / full);
    worst_general = std::max(worst_general, std::abs(av::detail::sliced_along_z(lo, hi, R) - ref) / full);
    EXPECT_NEAR(v, ref, 1e-14 * full) << trial;
  }
  EXPECT_GT(edges, 150);
  std::printf("  %d two-axis cuts, worst error / sphere volume: %.1e (sphere_box_volume), %.1e (general slicing)\n",
              edges, worst, worst_general);
}

/// Spheres (centre at the origin) in boxes that cut them at a corner (planes of all three axes) or an edge,
/// with planes exactly through or up to 1e-15 R from the centre, and their volumes from
/// tests/dem/averaging/overlap_reference.py (mpmath at 34 digits, no code shared with overlap.cpp, self-checked
/// by slicing along another axis to ~1e-28): the first 16 are corners, the last 8 edges.
struct HardCut {
  double R;
  std::array<double, 3> lo, hi;
  double volume;
};
const HardCut hard_cuts[] = {
    {0x1.7a165ed76da2ap-2, {0x0.0p+0, -0x1.47311ace00000p-22, -0x1.1b90c721923a0p+0}, {0x1.1b90c721923a0p+0, 0x1.1b90c721923a0p+0, 0x1.9a785c2317620p-6}, 0x1.dbb2041e2b3c7p-6},
    {0x1.80a948f59630ap-3, {-0x1.207ef6b830a48p-1, -0x1.207ef6b830a48p-1, -0x1.88c5300deb800p-12}, {0x1.06104120784b0p-4, 0x0.0p+0, 0x1.207ef6b830a48p-1}, 0x1.54042825993acp-8},
    {0x1.f2723d9d8d578p-2, {-0x1.a09c72a000000p-27, -0x1.75d5ae362a01ap+0, -0x1.75d5ae362a01ap+0}, {0x1.75d5ae362a01ap+0, 0x1.4eb16afa99dd4p-4, 0x0.0p+0}, 0x1.350cae194fb90p-4},
    {0x1.2f2641352bf4cp-2, {-0x1.c6b961cfc1ef2p-1, -0x1.c24db9251fd80p-5, -0x1.01ac5a04321f0p-5}, {0x1.d5941f74119acp-4, 0x1.c6b961cfc1ef2p-1, 0x1.c6b961cfc1ef2p-1}, 0x1.f4363de00f9e7p-6},
    {0x1.0dd9f066f8664p-3, {-0x1.94c6e89a74996p-2, -0x1.94c6e89a74996p-2, -0x1.94c6e89a74996p-2}, {0x1.515f829000000p-26, 0x1.b20a9371f6000p-13, 0x1.739e31c000000p-27}, 0x1.3abc117678d14p-10},
    {0x1.49cce428ce08fp-3, {-0x1.eeb3563d350d6p-2, -0x1.eeb3563d350d6p-2, -0x1.eeb3563d350d6p-2}, {0x1.be94a40000000p-32, 0x1.3c1352d1e9000p-11, 0x1.7dbc5b0000000p-29}, 0x1.2034e85ae37f5p-9},
    {0x1.6a8c904bb44e0p-2, {-0x1.d1baed0000000p-31, -0x1.0fe96c38c73a8p+0, -0x1.0fe96c38c73a8p+0}, {0x1.0fe96c38c73a8p+0, 0x1.a495be4a2edf2p-3, 0x1.15ec5d0fa5200p-10}, 0x1.52de8894afdc0p-5},
    {0x1.a965fbe4d6096p-2, {-0x1.4e78889565800p-14, -0x1.0334f91800000p-23, -0x1.bcf7d2ce20000p-18}, {0x1.3f0c7ceba0870p+0, 0x1.3f0c7ceba0870p+0, 0x1.3f0c7ceba0870p+0}, 0x1.339e37758637ap-5},
    {0x1.5f3468819468cp-2, {0x0.0p+0, -0x1.07674e612f4e9p+0, -0x1.da86069784880p-7}, {0x1.07674e612f4e9p+0, 0x1.ccccbdbe94c00p-9, 0x1.07674e612f4e9p+0}, 0x1.759cd76bde96ep-6},
    {0x1.55325a1e2561dp-2, {-0x1.28e04f2ab2900p-11, 0x0.0p+0, -0x1.ffcb872d3812cp-1}, {0x1.ffcb872d3812cp-1, 0x1.ffcb872d3812cp-1, 0x1.0412a8c000000p-26}, 0x1.3e27b0808c338p-6},
    {0x1.c91fc8ba63f2ep-2, {-0x1.0bbd0794702acp-3, -0x1.3b633c47241e0p-3, 0x0.0p+0}, {0x1.56d7d68bcaf62p+0, 0x1.56d7d68bcaf62p+0, 0x1.56d7d68bcaf62p+0}, 0x1.928a726752239p-4},
    {0x1.1e42ebb9d4834p-2, {-0x1.ad646196bec4ep-1, -0x1.ad646196bec4ep-1, -0x1.ad646196bec4ep-1}, {0x1.41741aafd6800p-13, 0x1.c93fda41b0000p-16, 0x1.47eef96000000p-26}, 0x1.7732103243cb2p-7},
    {0x1.7b58c96f9b056p-2, {-0x1.1c829713b4440p+0, -0x1.1c829713b4440p+0, -0x1.05bab8785b800p-4}, {0x1.a2d7795ebbdc0p-8, 0x1.5711d0d474000p-11, 0x1.1c829713b4440p+0}, 0x1.19871a2a2b593p-5},
    {0x1.ce8788af96c8ap-2, {-0x1.34ab319517400p-13, -0x1.5ae5a683b1168p+0, -0x1.6d03540000000p-30}, {0x1.5ae5a683b1168p+0, 0x1.5877a60e20000p-18, 0x1.5ae5a683b1168p+0}, 0x1.8b7b534bf7b74p-5},
    {0x1.06f3f9ca4170dp-2, {-0x1.8a6df6af62294p-1, -0x1.909ba90000000p-29, -0x1.25bac218ee2e0p-6}, {0x1.429d0572d0000p-17, 0x1.8a6df6af62294p-1, 0x1.8a6df6af62294p-1}, 0x1.40eaed59488d6p-7},
    {0x1.1b2470098e0d9p-2, {-0x1.a8b6a80e55146p-1, -0x1.3e3713cfc0000p-19, -0x1.af19244980800p-8}, {0x1.e89d006600000p-22, 0x1.a8b6a80e55146p-1, 0x1.a8b6a80e55146p-1}, 0x1.77a8dbca84f40p-7},
    {0x1.f6e0503fc0002p-3, {-0x1.49e67776846e6p+0, -0x1.0000000000044p+1, -0x1.f1b0b90000000p-29}, {0x1.6c331112f7235p-1, -0x1.1000000000000p-45, 0x1.fffffff0727a4p+0}, 0x1.fc027c78554e1p-7},
    {0x1.950a869a43acap-2, {-0x1.b8ccabfda1133p-1, -0x1.ffffffff26112p+0, 0x1.25dcc80eaf200p-9}, {0x1.2399aa012f766p+0, 0x1.b3ddb00000000p-33, 0x1.0049773203abcp+1}, 0x1.0731f4d28ccedp-4},
    {0x1.4e60837d37b5ep-3, {-0x1.effb72940768fp-1, -0x1.0000003a48cf9p+1, -0x1.3c70538000000p-26}, {0x1.080246b5fc4b8p+0, -0x1.d2467c8000000p-26, 0x1.ffffffb0e3eb2p+0}, 0x1.2ab1e7e8f5a08p-8},
    {0x1.2d166ca77efb1p-2, {-0x1.fd147b26f6de6p-1, -0x1.fffffff790bc0p+0, 0x1.42e9fb63ae000p-13}, {0x1.0175c26c8490dp+0, 0x1.0de87f0000000p-29, 0x1.00050ba7ed8ecp+1}, 0x1.b3cc7c515a1a4p-6},
    {0x1.62ff99b4f4cf2p-3, {-0x1.39663d76604c1p+0, -0x1.000a5ead96c20p+1, 0x1.0000000000000p-52}, {0x1.8d3385133f67ep-1, -0x1.4bd5b2d841000p-12, 0x1.0000000000000p+1}, 0x1.6474f98c0d17dp-8},
    {0x1.0c49acfad4482p-3, {-0x1.f16acb5281629p-1, -0x1.0000000000c47p+1, 0x1.5c76260202000p-13}, {0x1.074a9a56bf4ebp+0, -0x1.88e0000000000p-40, 0x1.000571d898080p+1}, 0x1.33fb376caa14bp-9},
    {0x1.c201a423fd682p-3, {-0x1.447df48c156cdp+0, -0x1.0000000004b34p+1, -0x1.e700000000000p-45}, {0x1.770416e7d5266p-1, -0x1.2cd2000000000p-37, 0x1.fffffffffff0cp+0}, 0x1.6c0950d36a52fp-7},
    {0x1.9b57aaa69997cp-2, {-0x1.1aecb92cb521fp+0, -0x1.bf626ec103064p+0, -0x1.c7d04ff67d800p-11}, {0x1.ca268da695bc3p-1, 0x1.027644fbf3e70p-2, 0x1.ffc705f601305p+0}, 0x1.fb2c0a523c41fp-4},
};

TEST(Overlap, HardCutsAgreeWithAHighPrecisionReference) {
  double worst = 0.0;
  for (const HardCut& h : hard_cuts) {
    const av::Box b{{h.lo[0], h.lo[1], h.lo[2]}, {h.hi[0], h.hi[1], h.hi[2]}};
    const double full = 4.0 / 3.0 * pi * h.R * h.R * h.R;
    const double v = av::sphere_box_volume({0.0, 0.0, 0.0}, h.R, b);
    worst = std::max(worst, std::abs(v - h.volume) / full);
    EXPECT_NEAR(v, h.volume, 1e-15 * full) << "R " << h.R;
  }
  std::printf("  %zu corner and edge cuts, worst error / sphere volume %.1e\n", std::size(hard_cuts), worst);
}

TEST(Overlap, QuadraturePathIsConverged) {
  // Splitting the box into two along z must give the same total as the whole box (different break points).
  const double R = 0.4;
  for (const Vec3& c : {Vec3{0.9, 0.85, 0.1}, Vec3{0.7, 1.1, 0.75}, Vec3{1.2, 0.7, -0.8}}) {
    for (const double zc : {-0.3, 0.05, 0.2}) {
      const double cut = c.z + zc;
      if (cut <= -1.0 || cut >= 1.0) continue;
      const av::Box lower{unit_box.lo, {1.0, 1.0, cut}}, upper{{-1.0, -1.0, cut}, unit_box.hi};
      const double whole = av::sphere_box_volume(c, R, unit_box);
      EXPECT_NEAR(av::sphere_box_volume(c, R, lower) + av::sphere_box_volume(c, R, upper), whole, 1e-13) << zc;
    }
  }
}

TEST(Overlap, DiscRectangleArea) {
  const double rho = 1.0;
  EXPECT_NEAR(av::disc_rectangle_area(rho, -2, 2, -2, 2), pi, 1e-15);
  EXPECT_NEAR(av::disc_rectangle_area(rho, 0, 2, 0, 2), pi / 4, 1e-15);
  EXPECT_NEAR(av::disc_rectangle_area(rho, 0.5, 2, -2, 2), std::acos(0.5) - 0.5 * std::sqrt(0.75), 1e-15);
  // A small square wholly inside the disc.
  EXPECT_NEAR(av::disc_rectangle_area(rho, -0.2, 0.3, 0.1, 0.4), 0.5 * 0.3, 1e-15);
}

TEST(ControlVolumes, LatticeGivesItsKnownSolidFraction) {
  // Simple cubic lattice, spacing a, diameter d: any cube whose edge is a multiple of a holds exactly the
  // lattice fraction pi d^3 / (6 a^3), wherever it is placed (the fraction is periodic with period a).
  const double a = 1.0e-3, d = 0.8e-3;
  const double expected = pi * d * d * d / (6.0 * a * a * a);
  const Vec3 centre{0.123e-3, -0.377e-3, 0.291e-3};
  const av::ControlVolumes cvs(centre, {2.0 * a, 3.0 * a, 5.0 * a});
  std::vector<Vec3> pos, vel;
  std::vector<double> diam, rho;
  std::vector<std::uint8_t> fixed;
  for (int i = -5; i <= 5; ++i) {
    for (int j = -5; j <= 5; ++j) {
      for (int k = -5; k <= 5; ++k) {
        pos.push_back({i * a, j * a, k * a});
        vel.push_back({0.0, 0.0, -0.5});
        diam.push_back(d);
        rho.push_back(2500.0);
        fixed.push_back(0);
      }
    }
  }
  std::vector<double> out(cvs.size() * av::sample_fields, 0.0);
  cvs.accumulate(pos, vel, diam, rho, fixed, out);
  for (std::size_t j = 0; j < cvs.size(); ++j) {
    const double L = cvs.edges_m()[j];
    const double* o = out.data() + j * av::sample_fields;
    EXPECT_NEAR(o[av::volume_s] / (L * L * L), expected, 1e-11) << j;
    EXPECT_NEAR(o[av::pz_s] / o[av::mass_s], -0.5, 1e-14);
    EXPECT_EQ(o[av::volume_b], 0.0);
  }
}
