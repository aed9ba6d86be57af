// Sphere-box overlap volumes against independent integration (midpoint quadrature of z-chords, Monte Carlo,
// an mpmath reference, the former slicing along z), exact caps and partitions; alpha_s of a lattice with a
// known solids fraction.
#include <gtest/gtest.h>

#include <array>
#include <bit>
#include <cstdint>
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

/// Random corner cuts (planes of all three axes, centre at the origin) with their volumes from
/// tests/dem/averaging/overlap_reference.py at 34 digits: the first 80 from `--corner-cases 2026` (every sign
/// combination, one or both planes of an axis, planes 1e-15..1e-6 R from the centre or exactly through it,
/// 1e-12..1e-3 R from the surface, the corner point or an edge line 1e-12..1e-2 R inside or outside the
/// sphere); the last 3 the cuts of CornerClosedFormAgreesWithSlicing where sliced_along_z is worst.
const HardCut corner_cuts[] = {
    {0x1.2e620ced83e4fp-3, {-0x1.2e620ced83e4fp-1, -0x1.2e620ced83e4fp-1, -0x1.2e620ced83e4fp-1}, {0x1.22ee2e287db36p-3, 0x1.0137cc2389e2cp-7, -0x1.43654ecaeab31p-5}, 0x1.242faf8550a9fp-9},
    {0x1.1d1fb6fad83b5p-3, {-0x1.1d1fb6fad83b5p-1, 0x1.16ecf379a31f4p-3, -0x1.1d1fb6fad83b5p-1}, {-0x1.a81a254fe6c8fp-6, 0x1.1d1fb6fad83b5p-1, 0x1.a3018d8796546p-7}, 0x1.ad56e1159b4c5p-27},
    {0x1.008cfafffb7e2p-2, {-0x1.008cfafffb7e2p+0, -0x1.fe774e1118689p-3, -0x1.008cfafffb7e2p+0}, {0x1.dcca6238fa7b0p-7, 0x1.008cfafffb7e2p+0, 0x1.5450d076489a7p-6}, 0x1.493afbca50201p-6},
    {0x1.13571d04a49dap-2, {0x1.63f41ef2506eap-4, -0x1.13571d04a49dap+0, -0x1.13571d04a49dap+0}, {0x1.13571d04a49dap+0, 0x1.a0e26cad3c25dp-3, 0x1.38b2ee44e811bp-3}, 0x1.3bb8daf05edd7p-6},
    {0x1.e1c8fb657dec6p-2, {-0x1.e1c8fb657dec6p+0, 0x1.0f8eb77cc9509p-4, 0x1.ed66befbffd56p-3}, {-0x1.98394b97f319ap-2, 0x1.e1c8fb657dec6p+0, 0x1.e1c8fb657dec6p+0}, 0x1.5dafac7a36113p-109},
    {0x1.30c0d5735efdcp-3, {0x1.fb14816c386d4p-7, -0x1.30c0d5735efdcp-1, -0x1.30c0d5735efdcp-1}, {0x1.30c0d5735efdcp-1, 0x1.89676d28850b9p-5, 0x1.1eb480ba4e270p-3}, 0x1.19d9f55d2c5e1p-8},
    {0x1.bb1f5b0dc64eep-2, {0x1.0ed2c1685d627p-3, -0x1.bb1f5b0dc64eep+0, 0x1.a595504ea5d61p-2}, {0x1.bb1f5b0dc64eep+0, -0x1.2345091f75413p-6, 0x1.bb1f5b0dc64eep+0}, 0x0.0p+0},
    {0x1.32091a8fc47bep-2, {-0x1.32091a8fc47bep+0, 0x1.6dde01cc36f25p-3, -0x1.4f83671e4b2e1p-4}, {0x1.cd1e3f17a143ap-3, 0x1.32091a8fc47bep+0, 0x1.32091a8fc47bep+0}, 0x1.26b1419a3cd88p-7},
    {0x1.a0d5a094c771cp-3, {-0x1.a0d5a094c771cp-1, 0x1.622f7573ef1a1p-5, -0x1.a0d5a094c771cp-1}, {0x1.35a8b3c0f9806p-4, 0x1.a0d5a094c771cp-1, -0x1.79e8ac22169f2p-3}, 0x1.d950092444035p-16},
    {0x1.ddca5dcd84ba4p-2, {-0x1.08cad5fc5b4fap-2, -0x1.4a203d40bb407p-2, -0x1.bb8e5f6293888p-3}, {0x1.ddca5dcd84ba4p+0, 0x1.ddca5dcd84ba4p+0, 0x1.ddca5dcd84ba4p+0}, 0x1.1b958b107cb94p-2},
    {0x1.78354ec0646b6p-2, {-0x1.7a0ed282d5bcdp-3, -0x1.a8eb7d7d7b316p-3, 0x1.eca5df3b03bdbp-3}, {0x1.78354ec0646b6p+0, 0x1.78354ec0646b6p+0, 0x1.78354ec0646b6p+0}, 0x1.ecb016307f81dp-7},
    {0x1.3522460ee200cp-2, {0x1.87d73f544d2f7p-3, -0x1.3522460ee200cp+0, -0x1.3522460ee200cp+0}, {0x1.3522460ee200cp+0, 0x1.9b3d466977c4dp-3, -0x1.ef3b5b4616bf4p-4}, 0x1.48d037d60221ap-10},
    {0x1.23beb35b11b94p-3, {-0x1.eb9d30913554bp-5, -0x1.23beb35b11b94p-1, 0x1.e358073b58f8bp-4}, {0x1.23beb35b11b94p-1, 0x1.aebd79fc9ec30p-5, 0x1.23beb35b11b94p-1}, 0x1.e580a0392514ap-13},
    {0x1.32345cca2d7a4p-2, {0x1.2c83813d645cap-3, 0x1.035fd2a2d9445p-2, -0x1.32345cca2d7a4p+0}, {0x1.32345cca2d7a4p+0, 0x1.32345cca2d7a4p+0, 0x1.f42e30885358cp-5}, 0x1.8bbe53fa239a6p-19},
    {0x1.09e50d68260bdp-2, {-0x1.09e50d68260bdp+0, 0x1.b6a5abf8a9601p-3, -0x1.f9f5b6be88e56p-4}, {-0x1.45c0a3e155b22p-4, 0x1.09e50d68260bdp+0, 0x1.09e50d68260bdp+0}, 0x1.64c0da66e4b5bp-13},
    {0x1.3a1a5461011b5p-2, {0x1.48fee79864e4dp-3, -0x1.3a1a5461011b5p+0, -0x1.3a1a5461011b5p+0}, {0x1.3a1a5461011b5p+0, 0x1.fb33ea7805c5ep-3, 0x1.56bf2e021e934p-4}, 0x1.a88bd905e6d3cp-7},
    {0x1.5be8fc81606b0p-3, {-0x1.5be8fc81606b0p-1, 0x1.9401dd7d50393p-4, 0x1.460de40457eb8p-5}, {0x1.5246da371555cp-3, 0x1.5be8fc81606b0p-1, 0x1.5be8fc81606b0p-1}, 0x1.4d0a91742fa48p-11},
    {0x1.ad1fac5392f1ap-3, {-0x1.ad1fac5392f1ap-1, 0x1.ece716ee7bc1bp-4, 0x1.62f5966c54fcep-3}, {0x1.5f4bc8e229704p-3, 0x1.ad1fac5392f1ap-1, 0x1.ad1fac5392f1ap-1}, 0x0.0p+0},
    {0x1.78fed36fbdd3ep-2, {0x1.6a423f66b5505p-2, 0x1.a17fe408f879dp-4, -0x1.78fed36fbdd3ep+0}, {0x1.78fed36fbdd3ep+0, 0x1.78fed36fbdd3ep+0, 0x1.13d26d9a02100p-3}, 0x1.740b92b157922p-90},
    {0x1.be37e5066f165p-3, {-0x1.be37e5066f165p-1, -0x1.be37e5066f165p-1, -0x1.be37e5066f165p-1}, {0x1.3f5db23e15db4p-4, 0x1.051eacc06ff6dp-5, 0x1.b96adb9b6b33ep-3}, 0x1.448c508266656p-6},
    {0x1.af0772097f52ap-2, {-0x1.af0772097f52ap+0, -0x1.af0772097f52ap+0, -0x1.af0772097f52ap+0}, {0x1.9926c905602cep-3, 0x1.0bf300048953ap-2, 0x1.519f7c9647022p-2}, 0x1.c6eb9f76444cbp-3},
    {0x1.d63e31c7ee6f4p-2, {-0x1.d63e31c7ee6f4p+0, 0x1.8031edd45d77dp-4, 0x1.cc544d0f913f8p-2}, {0x1.9ee1a74ec3046p-3, 0x1.d63e31c7ee6f4p+0, 0x1.d63e31c7ee6f4p+0}, 0x1.2031d966a2da1p-100},
    {0x1.c59b96ab89244p-2, {0x1.83c3d432ecd23p-2, -0x1.c59b96ab89244p+0, 0x1.9c3749b52ac4bp-2}, {0x1.c59b96ab89244p+0, 0x1.7a9d57f042dadp-3, 0x1.c59b96ab89244p+0}, 0x0.0p+0},
    {0x1.2ea53cacb1a0cp-3, {0x1.42e11d4db3e73p-4, -0x1.2ea53cacb1a0cp-1, -0x1.2ea53cacb1a0cp-1}, {0x1.2ea53cacb1a0cp-1, 0x1.ac30ec08f6d34p-4, 0x1.b08b44ca9e685p-4}, 0x1.de2a0dbd9ef75p-10},
    {0x1.8331f47752f5ap-2, {0x1.58bbe3718509bp-3, 0x0.0p+0, -0x1.8331f47752f5ap+0}, {0x1.8331f47752f5ap+0, 0x1.8331f47752f5ap+0, 0x1.ffe308853628ep-6}, 0x1.90ede1505570ap-7},
    {0x1.8dffd8cca744ap-2, {-0x1.930a8e25e782ep-47, 0x1.8dffd8cca429ep-2, 0x1.0f6eb3f63db2ap-40}, {0x1.9e2db09b4f874p-3, 0x1.8dffd8cca744ap+0, 0x1.8dffd8cca744ap+0}, 0x1.7895a597c8584p-83},
    {0x1.a3cd5e399c53cp-2, {0x0.0p+0, 0x1.4031b6ec9ea74p-2, -0x1.a3cd5e399c53cp+0}, {0x1.a3cd5e399c53cp+0, 0x1.a3cd5e399c53cp+0, 0x0.0p+0}, 0x1.6fbf65e87c461p-9},
    {0x1.a4eb0cc88c59cp-3, {0x1.a4eb0cc86c5b3p-3, -0x1.4160dc7244938p-33, 0x1.a4eb0cc051c96p-3}, {0x1.a4eb0cc8731e7p-3, 0x1.a4eb0cc88c59cp-1, 0x1.a4eb0cc88c59cp-1}, 0x0.0p+0},
    {0x1.f5c4f7b9ee6a4p-4, {0x1.f6fa45fe45a9fp-6, -0x1.f5a8891439240p-4, 0x0.0p+0}, {0x1.b73de0bf089fcp-5, 0x1.f5c4f7b9ee6a4p-2, 0x1.f5c4f7b9ee6a4p-2}, 0x1.f1c22f58bba47p-12},
    {0x1.b9fad50e1e77ap-2, {-0x1.b9fad50e1e77ap+0, -0x1.b9fad50e1e77ap+0, 0x1.b9fad50dc140cp-2}, {0x1.a1de581063f18p-26, 0x1.522a2f1e00240p-5, 0x1.b9fad50e10e5ap-2}, 0x1.6bbd772bbf2cbp-72},
    {0x1.ebb382def26a2p-2, {0x0.0p+0, -0x1.09996dc32bca9p-42, -0x1.ebb382def26a2p+0}, {0x1.ebb382def26a2p+0, 0x1.ebb382def26a2p+0, 0x1.e0b8bb0a7804dp-2}, 0x1.dab694627f0fap-4},
    {0x1.c20845f06a2bep-2, {0x1.c20841bcdf47cp-2, 0x0.0p+0, 0x1.f1a90a9afb9b2p-42}, {0x1.c20845f06a2bep+0, 0x1.3fe3783670abdp-4, 0x1.06923b952893ap-2}, 0x1.85ee9516f222ep-50},
    {0x1.a8dae609b7712p-2, {-0x1.a8dae609b7712p+0, -0x1.a8dae609b7712p+0, 0x1.2135b4541ee65p-2}, {0x1.4c2e37ab97985p-2, 0x1.89ab7ca6fdbe5p-2, 0x1.a8dae609b7712p+0}, 0x1.4ed9ccb343892p-6},
    {0x1.f027b6b98fdb4p-3, {-0x1.f027b6b98fdb4p-1, -0x1.04d7d0eacbe60p-47, -0x1.f027b6b98fdb4p-1}, {-0x1.a3101075f4091p-31, 0x1.f027b6b98fdb4p-1, -0x1.3a73c85453a94p-27}, 0x1.e7e95dd285715p-8},
    {0x1.405c7e3b18ac0p-2, {-0x1.405c7e3b18ac0p+0, -0x1.405c7e3b18ac0p+0, -0x1.405c7e3b18ac0p+0}, {0x0.0p+0, 0x0.0p+0, 0x0.0p+0}, 0x1.06afe970f5408p-6},
    {0x1.6fa2799f9e568p-2, {-0x1.6fa2799f9e568p+0, -0x1.6f9fc64b5e992p-2, 0x1.6fa2799f959a1p-2}, {0x1.6fa2792ceb031p-2, 0x1.6fa2799f9e568p+0, 0x1.6fa2799f99eddp-2}, 0x1.009e8d86cab67p-78},
    {0x1.cc69714e5dfc2p-3, {-0x1.cc69714e5dfc2p-1, 0x1.19ae299f9815ap-25, 0x0.0p+0}, {-0x1.2b4a8110eab98p-3, 0x1.cc69714e5dfc2p-1, 0x1.adc116b19e467p-4}, 0x1.ad3440b6a7ad5p-11},
    {0x1.c8e02bf015c5ap-2, {-0x1.c8e02bf015c5ap+0, -0x1.c8e02bf015c5ap+0, -0x1.c8e02bb5b7723p-2}, {0x1.9e0897db5576ap-29, 0x0.0p+0, -0x1.801f4efba4d12p-3}, 0x1.35c7c12b155c8p-6},
    {0x1.c96f1516c17bep-2, {-0x1.c96f1516c17bep+0, -0x1.c96f1516c17bep+0, -0x1.c96f1516c17bep+0}, {0x0.0p+0, -0x1.c96f150f5362cp-2, -0x1.7256a5f4f65dfp-3}, 0x0.0p+0},
    {0x1.bd2ff7a3c91a0p-4, {-0x1.bd2ff7a3c91a0p-2, 0x1.647aec8f06280p-4, -0x1.942f40ded36dbp-41}, {0x1.bd2fd597d522fp-4, 0x1.bd2ff7a3c91a0p-2, 0x1.6cdd36663be76p-5}, 0x1.1c258c2184ba5p-14},
    {0x1.5a7f213446daep-3, {-0x1.5a7f213446daep-1, 0x0.0p+0, -0x1.5a7f213446daep-1}, {0x1.401fcae952efep-6, 0x1.5a7f213446daep-1, -0x1.b60ce70c82a7ap-5}, 0x1.ad460ec24e99dp-10},
    {0x1.2fcad176da707p-3, {0x1.229a47aa20ff5p-43, -0x1.2fcad176da707p-1, -0x1.7209ff3b72cf8p-37}, {0x1.2fcad176da707p-1, 0x1.2fcac970403cdp-3, 0x1.a5a544b749dc9p-5}, 0x1.bfa2070ad7a34p-10},
    {0x1.808937fa2c1d7p-3, {-0x1.808937fa2c1d7p-1, -0x1.808937fa2c1d7p-1, -0x1.808937fa2c1d7p-1}, {0x0.0p+0, -0x1.3952964bb070fp-3, 0x0.0p+0}, 0x1.5ed8d6f237300p-13},
    {0x1.123de79be098ap-2, {-0x1.123de5ffd50fbp-2, -0x1.123de79be098ap+0, 0x1.123de79af6955p-2}, {0x1.123de79be098ap+0, 0x1.eaf0c91beeeffp-33, 0x1.123de79be098ap+0}, 0x1.67fc1da6dbfffp-70},
    {0x1.d5c12e1d68a34p-4, {-0x1.d5c12e1d68a34p-2, -0x1.d5c12e1d68a34p-2, -0x1.d5c12e1d68a34p-2}, {-0x1.51b02ae95860cp-4, 0x1.d5c12e1ceca21p-4, 0x0.0p+0}, 0x1.63f3c6dad4df1p-13},
    {0x1.b43304150934ep-2, {-0x1.8f86151ff02a4p-30, 0x1.9b42474ee9f29p-2, 0x1.b433035be3a54p-2}, {0x1.b43304150934ep+0, 0x1.b43304150934ep+0, 0x1.b43304150934ep+0}, 0x0.0p+0},
    {0x1.0cc0d66542462p-3, {0x0.0p+0, 0x1.10fee99829a60p-34, -0x1.0cc0d66542462p-1}, {0x1.0cc0d66542462p-1, 0x1.0cc0d66542462p-1, -0x1.31048fa17be48p-7}, 0x1.153acbf6caf2cp-10},
    {0x1.3e15f7d346abep-2, {-0x1.3e15f7d346abep+0, -0x1.3e15f7d346abep+0, 0x1.486acc77ac273p-41}, {-0x1.3e14e1c0d37dfp-2, 0x0.0p+0, 0x1.3e15f7d346abep+0}, 0x1.26c24d1a20c99p-38},
    {0x1.8fd4e84ecd35ap-2, {-0x1.10b90be17b93fp-2, -0x1.20f91d350abc8p-2, 0x1.d91b3a43a0c5dp-3}, {0x1.8fd4e84ecd35ap+0, 0x1.8fd4e84ecd35ap+0, 0x1.8fd4e84ecd35ap+0}, 0x1.b399215e3185fp-6},
    {0x1.c20579938e3bcp-3, {-0x1.1b52926a53a08p-48, -0x1.939bdaf686167p-39, -0x1.488c1ea611855p-40}, {0x1.c20579938e3bcp-1, 0x1.86bef43fe674dp-5, 0x1.c20579938e3bcp-1}, 0x1.d2bac37a599eep-10},
    {0x1.ee91959b15d5ep-2, {-0x1.ee91959b15d5ep+0, -0x1.ee91959b15d5ep+0, 0x0.0p+0}, {0x0.0p+0, 0x0.0p+0, 0x1.f5e6ffce0101bp-3}, 0x1.503e185115d76p-5},
    {0x1.274145006326ep-2, {-0x1.274145005a229p-2, -0x1.274145006326ep+0, -0x1.274145006326ep+0}, {0x1.274145006326ep+0, 0x1.274144fbe16d6p-2, -0x1.274144e0bacbcp-2}, 0x1.c5ea26de5b621p-59},
    {0x1.589cb47f173cap-3, {-0x1.589cb47f173cap-1, -0x1.589cb47f173cap-1, 0x0.0p+0}, {0x1.b4aa56b4c8713p-5, 0x1.1ddccfd9d1539p-31, 0x1.589cb47f173cap-1}, 0x1.dd2467c6cf4d4p-9},
    {0x1.1ad1b92fe0d58p-2, {0x1.0a8ec4202a31dp-49, 0x0.0p+0, -0x1.1ad1b92fe0d58p+0}, {0x1.1ad1b92fe0d58p+0, 0x1.1ad1b92fe0d58p+0, -0x1.1ad1b92fd3a0ap-2}, 0x1.2eab1f43b1342p-79},
    {0x1.d6d3c5fd5676ep-2, {-0x1.d6d3c5fd5676ep+0, 0x1.d6d3c5fa4e729p-2, 0x1.3a3120f153e01p-2}, {0x0.0p+0, 0x1.d6d3c5fbe1228p-2, 0x1.b1dc6dff7dda3p-2}, 0x0.0p+0},
    {0x1.4ba19d0b658cep-2, {0x1.4ba19cc4addeap-2, 0x1.4b60530dac93fp-3, -0x1.d367d97f1dbc1p-28}, {0x1.4ba19d0b658cep+0, 0x1.e7ed9d50acff1p-3, 0x1.d1452c63eb435p-6}, 0x0.0p+0},
    {0x1.3e853495a298dp-2, {-0x1.3e853495a298dp+0, 0x0.0p+0, 0x1.f129324470c72p-3}, {0x1.4187744be19fdp-5, 0x1.3e853495a298dp+0, 0x1.01dc0d9884bcfp-2}, 0x1.4f80991210f2fp-12},
    {0x1.4170d05f41a4ep-2, {-0x1.4170d05f41a4ep+0, -0x1.41707e0c23578p-2, -0x1.4170d05f41a4ep+0}, {0x1.080d59330a675p-51, 0x1.4170d05f41a4ep+0, -0x1.99d998f4eec79p-43}, 0x1.0959ee2cb21cfp-5},
    {0x1.d5ab27b198874p-2, {-0x1.d5ab27b198874p+0, -0x1.d5ab27b198874p+0, 0x0.0p+0}, {0x0.0p+0, -0x1.2abf59a5c72f6p-4, 0x1.c1a43f1b348a0p-3}, 0x1.b1e707a228bd0p-6},
    {0x1.02b60b18b8a40p-2, {-0x1.02b60b18b8a40p+0, -0x1.02b60b18b8a40p+0, -0x1.02b60b18b8a40p+0}, {-0x1.02b60a9267951p-2, 0x1.8ffc5a2cde7a1p-29, 0x1.02b60b179dcc4p-2}, 0x1.bf8424906ec15p-56},
    {0x1.c4afac4863ff0p-4, {-0x1.c4afac4863ff0p-2, -0x1.c4afa6a45144cp-4, 0x0.0p+0}, {0x1.9217445ce4858p-4, 0x1.c4afac4863ff0p-2, 0x1.c4afac4863ff0p-2}, 0x1.6f3c77cd1750fp-9},
    {0x1.10c265ae207f4p-2, {-0x1.10c265ae207f4p+0, 0x1.a6ebc2c5e9194p-7, -0x1.10c265adb3ed5p-2}, {-0x1.7b3cb86908f35p-45, 0x1.05668260f7736p-4, 0x1.10c265ae207f4p+0}, 0x1.6b03a5d11b48bp-8},
    {0x1.4cbc2e05ec5d0p-2, {0x0.0p+0, 0x1.9cf6a1645078ep-27, 0x1.886cd9e4f8609p-4}, {0x1.30186b4840eaap-2, 0x1.4cbc2e05ec5d0p+0, 0x1.022541539f670p-3}, 0x1.2080347984e16p-9},
    {0x1.7167b569c1092p-2, {-0x1.7167b569c1092p+0, 0x0.0p+0, -0x1.0c45c8fc79882p-35}, {0x1.7167b56952eaep-2, 0x1.f6dbe018919c1p-3, 0x1.7167b569c1092p+0}, 0x1.5baf6d8e28983p-5},
    {0x1.3142df5d31e54p-2, {-0x1.4520cd09fc855p-3, -0x1.3142df5d31e54p+0, -0x1.3142df5d31e54p+0}, {-0x1.f7bc1342e0038p-4, 0x1.3142dd5993b0fp-2, -0x1.45545d3d5d944p-47}, 0x1.fb92c17a536f3p-9},
    {0x1.0a2b9ddb14c3ep-2, {-0x1.0a2b9ddb14c3ep+0, -0x1.0a2b9ddb14c3ep+0, 0x0.0p+0}, {0x1.fc8ee0f9fcfbep-50, -0x1.c5c463804f6c2p-28, 0x1.b56cffc725065p-7}, 0x1.7311074471223p-11},
    {0x1.01dc630496450p-2, {-0x1.01dc630496450p+0, -0x1.01dc630496450p+0, 0x1.f21a7e95a0a79p-35}, {0x1.01dc509820bbcp-2, 0x1.2fd29ad269a49p-4, 0x1.01dc630496450p+0}, 0x1.8785a28ea16dep-6},
    {0x1.5ff5fbb906332p-3, {-0x1.b276020af008ap-5, 0x1.c5e0e94a3f8c8p-5, -0x1.5ff5fbb906332p-1}, {0x1.5ff5fbb906332p-1, 0x1.4a454e05401e5p-3, -0x1.5ff5fbb900132p-3}, 0x0.0p+0},
    {0x1.45bdc5c359848p-3, {-0x1.45bdc5c359848p-1, -0x1.45bdc5c359848p-1, 0x1.a7dd7f5704486p-4}, {0x0.0p+0, 0x1.5ffa8c777efe3p-34, 0x1.01142faf5e0c1p-3}, 0x1.b902e5ea1812bp-13},
    {0x1.ad06542cee527p-3, {0x1.ad06542ba0619p-3, 0x0.0p+0, -0x1.ad06542cee527p-1}, {0x1.ad06542cee527p-1, 0x1.d207d87685774p-4, -0x1.659d83ff8de29p-23}, 0x1.0a61039924d3ap-72},
    {0x1.fe03baae40aa2p-2, {-0x1.fe03baae40aa2p+0, -0x1.fe03baae40aa2p+0, 0x1.fe03baa2be89ap-2}, {0x1.171ff70db104dp-46, 0x0.0p+0, 0x1.fe03baae40aa2p+0}, 0x1.9e767510e0476p-63},
    {0x1.36c06142a9e5ap-2, {-0x1.e68767499c76bp-4, 0x1.ef10dca911df1p-23, 0x0.0p+0}, {0x1.36c06142a9e5ap+0, 0x1.36c06142a9e5ap+0, 0x1.36c06142a9e5ap+0}, 0x1.7552a77c14c89p-6},
    {0x1.4c8055dc0e0bcp-2, {-0x1.4c4335071c3bap-2, 0x0.0p+0, -0x1.4c8055dc0c282p-2}, {0x1.4c8055dc0e0bcp+0, 0x1.4c8055dc0e0bcp+0, 0x1.4c8055dc0e0bcp+0}, 0x1.25b246856b0a6p-4},
    {0x1.d3e0b62e91a0ap-2, {0x0.0p+0, -0x1.d3e0b62e91a0ap+0, -0x1.d3e0b5ed6c86ep-2}, {0x1.d3e0b62e91a0ap+0, -0x1.e3f7dfc321853p-3, -0x1.5ddbe706052aep-2}, 0x1.7e0c34a4d0153p-13},
    {0x1.1ff2973f2c4a5p-3, {0x1.03e6df0c01df0p-49, -0x1.2b1cf026d7445p-4, -0x1.1ff2973f2c4a5p-1}, {0x1.1ff2973f2c4a5p-1, 0x1.bdec18f42bd6bp-4, 0x0.0p+0}, 0x1.3883ec8c9ac82p-9},
    {0x1.6e09963899bcep-2, {0x1.d69fbeedf4bf5p-42, 0x1.6de7fd9f5e473p-2, -0x1.6e0996388f56ep-2}, {0x1.811c2cb560f6dp-4, 0x1.6e09963899bcep+0, 0x1.6e09963899bcep+0}, 0x1.3cd7380a990a3p-27},
    {0x1.fc8758366933ep-2, {-0x1.fc8758366933ep+0, -0x1.3d8c8b950531ep-2, 0x1.565ab6ef5be2ep-48}, {0x1.fc875836616a8p-2, 0x1.fc8758366933ep+0, 0x1.690433437267fp-4}, 0x1.e272ee4e19d91p-5},
    {0x1.5ec63428827ecp-2, {0x0.0p+0, -0x1.738c71fb52376p-4, -0x1.f1517875948cdp-4}, {0x1.5ec63428827ecp+0, 0x1.5ec63428827ecp+0, 0x1.5ec63428827ecp+0}, 0x1.64ff764609094p-5},
    {0x1.cb631617f4818p-3, {0x1.7ecb7f1a12819p-45, 0x1.cb6315ef718f8p-3, -0x1.cb63160b270dbp-3}, {0x1.cb631617f4818p-1, 0x1.cb631617f4818p-1, 0x1.cb631617f4818p-1}, 0x1.2121ab42e65aep-61},
    {0x1.cbcf75a4e5a2cp-3, {-0x1.5d9999bda1334p-25, 0x0.0p+0, 0x1.cbcf6c92f3f09p-3}, {0x1.cbcf75a4e5a2cp-1, 0x1.cbcf75a4e5a2cp-1, 0x1.cbcf75a4e5a2cp-1}, 0x1.d064477e6f275p-51},
    {0x1.2998754505117p-2, {-0x1.2998754505117p+0, 0x1.03400fcc1e1d3p-6, -0x1.034175351f568p-2}, {0x1.226d775b801d8p-3, 0x1.2998754505117p+0, 0x1.e4e333d99f480p-7}, 0x1.54db16f57abc5p-6},
    {0x1.969564c975fa6p-4, {-0x1.01d14c65cc3fep-7, -0x1.279cde4f29fc6p-4, -0x1.1547e62d2de69p-4}, {0x1.969564c975fa6p-2, 0x1.969564c975fa6p-2, 0x1.969564c975fa6p-2}, 0x1.06a8530e1895fp-9},
    {0x1.824a2bcd4e776p-3, {-0x1.0dde1e49967dap-3, -0x1.824a2bcd4e776p-1, -0x1.824a2bcd4e776p-1}, {0x1.824a2bcd4e776p-1, -0x1.6d812adca7e13p-7, 0x1.1371a489a118dp-3}, 0x1.753b425567c02p-7},
};

TEST(Overlap, RandomCornerCutsAgreeWithAHighPrecisionReference) {
  // Measured: the closed form within 3.2e-16 of the sphere volume (the worst the second of the last 3, all
  // offsets negative and the corner 8e-8 R inside the sphere: roundings of terms ~3 R^3 that cancel to a
  // part of half the ball); sliced_along_z within 1.3e-16 on the first 80, 1.8e-13 on the last 3.
  double worst = 0.0, worst_sliced = 0.0;
  for (const HardCut& h : corner_cuts) {
    const av::Box b{{h.lo[0], h.lo[1], h.lo[2]}, {h.hi[0], h.hi[1], h.hi[2]}};
    const double full = 4.0 / 3.0 * pi * h.R * h.R * h.R;
    const double v = av::sphere_box_volume({0.0, 0.0, 0.0}, h.R, b);
    worst = std::max(worst, std::abs(v - h.volume) / full);
    worst_sliced = std::max(worst_sliced, std::abs(av::detail::sliced_along_z(h.lo, h.hi, h.R) - h.volume) / full);
    EXPECT_NEAR(v, h.volume, 1e-15 * full) << "R " << h.R << " lo " << h.lo[0] << " " << h.lo[1] << " " << h.lo[2];
  }
  std::printf("  %zu corner cuts, worst error / sphere volume %.1e (closed form), %.1e (sliced along z)\n",
              std::size(corner_cuts), worst, worst_sliced);
}

namespace {

/// A random box cutting the sphere of radius R at the origin with the planes of all three axes: per axis one
/// plane (the lower or the upper face, the other beyond the sphere) or both, offsets uniform, near or exactly
/// through the centre, near the surface; every third box's corner point R (1 +- 1e-12..1e-2) from the centre.
std::pair<std::array<double, 3>, std::array<double, 3>> random_corner_cut(std::mt19937_64& rng, double R) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::array<double, 3> t{};
  if (u(rng) < 1.0 / 3.0) {
    double norm = 0.0;
    for (double& x : t) {
      x = 0.05 + u(rng);
      norm += x * x;
    }
    const double r = R * (1.0 + (u(rng) < 0.5 ? -1.0 : 1.0) * std::pow(10.0, -12.0 + 10.0 * u(rng)));
    for (double& x : t) x *= r / std::sqrt(norm);
  } else {
    for (double& x : t) {
      const double kind = u(rng);
      x = kind < 0.4   ? (2.0 * u(rng) - 1.0) * 0.98 * R
          : kind < 0.6 ? R * std::pow(10.0, -15.0 + 9.0 * u(rng))
          : kind < 0.7 ? 0.0
                       : R * (1.0 - std::pow(10.0, -12.0 + 9.0 * u(rng)));
    }
  }
  std::array<double, 3> lo{}, hi{};
  for (std::size_t k = 0; k < 3; ++k) {
    const double x = u(rng) < 0.5 ? -t[k] : t[k];
    const double mode = u(rng);
    lo[k] = mode < 0.4 ? x : mode < 0.8 ? -4.0 * R : x;
    hi[k] = mode < 0.4 ? 4.0 * R : mode < 0.8 ? x : x + (0.05 + 0.9 * u(rng)) * (R - x);
  }
  return {lo, hi};
}

}  // namespace

TEST(Overlap, CornerClosedFormAgreesWithSlicing) {
  // 4000 random corner cuts against the quadrature it replaced (sliced_along_z): measured within 1.8e-13 of
  // the sphere volume, the quadrature's own error (the three worst are the last 3 of corner_cuts above, where
  // the closed form is within 3.2e-16 of mpmath). And the eight boxes meeting at a point within R of the
  // centre on every axis (each a corner cut, the point's offsets entering with both signs) add up to the
  // sphere: measured within 9.8e-16.
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> ur(0.05, 0.5), u(-1.0, 1.0);
  double worst = 0.0, worst_partition = 0.0;
  int corners = 0;
  for (int trial = 0; trial < 4000; ++trial) {
    const double R = ur(rng);
    const double full = 4.0 / 3.0 * pi * R * R * R;
    const auto [lo, hi] = random_corner_cut(rng, R);
    if (!(lo[0] < hi[0] && lo[1] < hi[1] && lo[2] < hi[2])) continue;
    ++corners;
    const double v = av::sphere_box_volume({0.0, 0.0, 0.0}, R, {{lo[0], lo[1], lo[2]}, {hi[0], hi[1], hi[2]}});
    const double s = av::detail::sliced_along_z(lo, hi, R);
    worst = std::max(worst, std::abs(v - s) / full);
    EXPECT_NEAR(v, s, 2e-12 * full) << trial;

    const std::array<double, 3> p{R * u(rng), R * u(rng), R * u(rng)};  // |p_k| < R: every box a corner cut
    double sum = 0.0;
    for (int k = 0; k < 8; ++k) {
      const av::Box b{{(k & 1) ? p[0] : -2.0 * R, (k & 2) ? p[1] : -2.0 * R, (k & 4) ? p[2] : -2.0 * R},
                      {(k & 1) ? 2.0 * R : p[0], (k & 2) ? 2.0 * R : p[1], (k & 4) ? 2.0 * R : p[2]}};
      sum += av::sphere_box_volume({0.0, 0.0, 0.0}, R, b);
    }
    worst_partition = std::max(worst_partition, std::abs(sum - full) / full);
    EXPECT_NEAR(sum, full, 2e-15 * full) << trial;
  }
  EXPECT_GT(corners, 3000);
  std::printf("  %d corner cuts, worst |closed form - sliced along z| / sphere volume %.1e; eight octants add up "
              "to the sphere within %.1e\n",
              corners, worst, worst_partition);
}

TEST(Overlap, CornerAtTheCentreIsAnEighth) {
  // Planes exactly through the centre on every axis, the box on either side of each: one eighth.
  const double R = 0.37;
  const double eighth = pi * R * R * R / 6.0;
  for (int k = 0; k < 8; ++k) {
    const av::Box b{{(k & 1) ? 0.0 : -1.0, (k & 2) ? 0.0 : -1.0, (k & 4) ? 0.0 : -1.0},
                    {(k & 1) ? 1.0 : 0.0, (k & 2) ? 1.0 : 0.0, (k & 4) ? 1.0 : 0.0}};
    EXPECT_NEAR(av::sphere_box_volume({0.0, 0.0, 0.0}, R, b), eighth, 2e-16 * eighth) << k;
  }
}

TEST(Overlap, QuadraturePathIsConverged) {
  // Splitting the box into two along z must give the same total as the whole box (different break points of
  // the quadrature corners took before; now different octant terms).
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

// 4 to 8 CVs are summed by an unrolled loop (sums in registers), other counts by the general one: both must
// give the same bits. The sums of a CV do not depend on the larger CVs beside it, so the first m CVs of a
// 9-CV set (general loop) must equal an m-CV set's (unrolled) exactly: a sample of particles of two radii
// inside, outside and across faces, edges and corners (some exactly on a face), with the big particle fixed.
TEST(ControlVolumes, UnrolledSumsAreTheGeneralLoopsBitForBit) {
  const Vec3 centre{1.0e-4, -2.0e-4, 3.0e-4};
  const std::vector<double> edges9{2.0e-3, 2.5e-3, 3.0e-3, 4.0e-3, 5.0e-3, 6.0e-3, 7.0e-3, 8.5e-3, 1.0e-2};
  std::mt19937_64 rng(20261222);
  std::uniform_real_distribution<double> u(-6.0e-3, 6.0e-3), w(-0.8, 0.8);
  std::vector<Vec3> pos{centre}, vel{{0.0, 0.0, 0.0}};
  std::vector<double> diam{1.5e-3}, rho{800.0};
  std::vector<std::uint8_t> fixed{1};
  for (int i = 0; i < 4000; ++i) {
    Vec3 x{centre.x + u(rng), centre.y + u(rng), centre.z + u(rng)};
    if (i % 50 == 0) x.x = centre.x + 0.5 * edges9[static_cast<std::size_t>(i / 50) % 9];  // on a face
    pos.push_back(x);
    vel.push_back({w(rng), w(rng), w(rng) - 0.5});
    diam.push_back(i % 7 == 0 ? 3.0e-4 : 5.0e-4);
    rho.push_back(i % 7 == 0 ? 2650.0 : 2500.0);
    fixed.push_back(0);
  }
  const av::ControlVolumes general(centre, edges9);
  std::vector<double> g(general.size() * av::sample_fields, 0.0);
  general.accumulate(pos, vel, diam, rho, fixed, g);
  for (std::size_t m = 1; m <= 8; ++m) {
    const av::ControlVolumes cvs(centre, std::vector<double>(edges9.begin(), edges9.begin() + static_cast<long>(m)));
    std::vector<double> s(m * av::sample_fields, 0.0);
    cvs.accumulate(pos, vel, diam, rho, fixed, s);
    for (std::size_t k = 0; k < s.size(); ++k) {
      EXPECT_EQ(std::bit_cast<std::uint64_t>(s[k]), std::bit_cast<std::uint64_t>(g[k]))
          << m << " CVs, CV " << k / av::sample_fields << " field " << k % av::sample_fields << ": " << s[k]
          << " vs " << g[k];
    }
    EXPECT_GT(s[(m - 1) * av::sample_fields + av::volume_b], 0.0) << "the big particle is in every CV";
  }
}
