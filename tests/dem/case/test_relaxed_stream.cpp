/// \file test_relaxed_stream.cpp
/// \brief The relaxed (dense) stream placement: fractions random sequential addition cannot reach, with no
/// overlap (brute force), homogeneous and isotropic, reproducible from the seed, obstacles respected, and the
/// Monte Carlo sweeps loosening the contacts the relaxation leaves.
#include "dem/case/relaxed_stream.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <numbers>
#include <vector>

#include "stream_checks.hpp"

namespace ssdrag::dem {
namespace {

using test::expect_valid;

constexpr double kD = 5.0e-4;

StreamBox cube(double edge_m, double fraction, std::uint64_t seed = 1) {
  StreamBox b;
  b.lo_m = {0.0, 0.0, 0.0};
  b.hi_m = {edge_m, edge_m, edge_m};
  b.diameter_m = kD;
  b.solid_fraction = fraction;
  b.seed = seed;
  return b;
}

/// Pairs closer than `factor` d, per sphere (all pairs: the boxes here are small).
double close_pairs_per_sphere(const StreamResult& r, double factor) {
  const double lim2 = factor * factor * kD * kD;
  std::size_t close = 0;
  for (std::size_t i = 0; i < r.centres_m.size(); ++i)
    for (std::size_t j = i + 1; j < r.centres_m.size(); ++j) {
      const Vec3 q = r.centres_m[j] - r.centres_m[i];
      close += dot(q, q) < lim2 ? 1 : 0;
    }
  return static_cast<double>(close) / static_cast<double>(r.centres_m.size());
}

TEST(RelaxedStream, DenseFractionsReachedWithoutOverlap) {
  for (const double phi : {0.40, 0.45, 0.50}) {
    const StreamBox box = cube(4.0e-3, phi, 3);
    RelaxationStats st;
    const StreamResult r = place_relaxed_stream(box, {}, 50, &st);
    ASSERT_TRUE(r.complete) << phi;
    EXPECT_EQ(r.centres_m.size(), stream_count(box)) << phi;
    EXPECT_NEAR(r.achieved_solid_fraction, phi, 1e-3) << phi;
    EXPECT_LT(st.rsa_diameter_m, kD) << "placed small first";
    EXPECT_GT(st.relaxation_sweeps, 1U) << "and pushed apart";
    expect_valid(box, r);
    EXPECT_TRUE(std::is_sorted(r.centres_m.begin(), r.centres_m.end(),
                               [](const Vec3& a, const Vec3& b) { return a.z < b.z; }));
  }
  // Random sequential addition of full-size spheres gives up long before (the reason for this placement).
  StreamBox box = cube(4.0e-3, 0.45, 3);
  box.max_attempts = 100000;
  EXPECT_FALSE(place_stream(box).complete);
}

TEST(RelaxedStream, HomogeneousAndIsotropic) {
  const double edge = 6.0e-3, phi = 0.45;
  const StreamResult r = place_relaxed_stream(cube(edge, phi, 11), {}, default_relaxed_sweeps);
  ASSERT_TRUE(r.complete);
  // Homogeneous: the spheres in each eighth of the interior (a d from the walls, which thin the packing next
  // to them) hold the same share, within 4 standard deviations of a binomial count.
  std::array<int, 8> octant{};
  int interior = 0;
  const double mid = 0.5 * edge;
  for (const Vec3& p : r.centres_m) {
    if (std::min({p.x, p.y, p.z}) < kD || std::max({p.x, p.y, p.z}) > edge - kD) continue;
    ++interior;
    ++octant[static_cast<std::size_t>((p.x > mid ? 1 : 0) + (p.y > mid ? 2 : 0) + (p.z > mid ? 4 : 0))];
  }
  const double mean = interior / 8.0, sd = std::sqrt(interior * (1.0 / 8.0) * (7.0 / 8.0));
  for (const int c : octant) EXPECT_NEAR(c, mean, 4.0 * sd);
  // The interior is at least as dense as the whole (the walls thin the packing next to them), and not much
  // denser.
  const double inner = edge - 2.0 * kD;
  const double phi_inner = interior * std::numbers::pi / 6.0 * kD * kD * kD / (inner * inner * inner);
  EXPECT_GT(phi_inner, phi - 0.01);
  EXPECT_LT(phi_inner, phi + 0.05);
  // Isotropic: the directions to the near neighbours (< 1.2 d) have no preferred axis: the traceless
  // second-moment tensor <n n> - I/3 is small (uniform directions: 0 +- ~0.01 with these bonds; a structure
  // stretched, chained or layered along an axis shows up here, e.g. relaxation and moves along z only).
  double m[3][3] = {};
  std::size_t bonds = 0;
  for (std::size_t i = 0; i < r.centres_m.size(); ++i)
    for (std::size_t j = i + 1; j < r.centres_m.size(); ++j) {
      const Vec3 q = r.centres_m[j] - r.centres_m[i];
      const double r2 = dot(q, q);
      if (r2 >= 1.44 * kD * kD) continue;
      const double n[3] = {q.x, q.y, q.z};
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) m[a][b] += n[a] * n[b] / r2;
      ++bonds;
    }
  ASSERT_GT(bonds, 1000U);
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) {
      const double q = m[a][b] / static_cast<double>(bonds) - (a == b ? 1.0 / 3.0 : 0.0);
      EXPECT_LT(std::abs(q), 0.03) << "bond tensor component " << a << b;
    }
}

TEST(RelaxedStream, MonteCarloLoosensTheRelaxedContacts) {
  const StreamBox box = cube(4.0e-3, 0.45, 5);
  const StreamResult relaxed_only = place_relaxed_stream(box, {}, 0);
  RelaxationStats st;
  const StreamResult shaken = place_relaxed_stream(box, {}, default_relaxed_sweeps, &st);
  ASSERT_TRUE(relaxed_only.complete && shaken.complete);
  expect_valid(box, shaken);
  // The relaxation leaves many pairs a hair apart; the sweeps move most of them away (and every move they
  // make keeps the spheres apart: expect_valid).
  const double before = close_pairs_per_sphere(relaxed_only, 1.01), after = close_pairs_per_sphere(shaken, 1.01);
  EXPECT_GT(before, 1.0);
  EXPECT_LT(after, 0.75 * before);
  EXPECT_GT(st.accepted, st.proposals / 5) << "an acceptance of the usual order";
  EXPECT_LT(st.accepted, st.proposals);
}

TEST(RelaxedStream, ReproducibleFromTheSeed) {
  const StreamResult a = place_relaxed_stream(cube(3.0e-3, 0.45, 7), {}, 20);
  const StreamResult b = place_relaxed_stream(cube(3.0e-3, 0.45, 7), {}, 20);
  const StreamResult c = place_relaxed_stream(cube(3.0e-3, 0.45, 8), {}, 20);
  ASSERT_TRUE(a.complete && b.complete && c.complete);
  ASSERT_EQ(a.centres_m.size(), b.centres_m.size());
  for (std::size_t i = 0; i < a.centres_m.size(); ++i) {
    ASSERT_EQ(a.centres_m[i].x, b.centres_m[i].x);
    ASSERT_EQ(a.centres_m[i].y, b.centres_m[i].y);
    ASSERT_EQ(a.centres_m[i].z, b.centres_m[i].z);
  }
  EXPECT_NE(a.centres_m[0].x, c.centres_m[0].x);
}

/// FNV-1a over the bytes of every coordinate, in order.
std::uint64_t positions_hash(const StreamResult& r) {
  std::uint64_t h = 1469598103934665603ULL;
  for (const Vec3& p : r.centres_m) {
    for (const double c : {p.x, p.y, p.z}) {
      std::uint64_t b = 0;
      std::memcpy(&b, &c, sizeof b);
      for (int k = 0; k < 8; ++k) h = (h ^ ((b >> (8 * k)) & 0xffU)) * 1099511628211ULL;
    }
  }
  return h;
}

// The same spheres in every build (compiled without FMA contraction, no libm on the path to the positions):
// the hashes of the default x86-64 build, which -O2/-O3 with -march=native or haswell reproduce (measured;
// with contraction, as before, -march=native gave 0x10872612828ca5d8 and 0x3db4049348502227).
TEST(RelaxedStream, TheSameSpheresInEveryBuild) {
  const StreamResult dense = place_relaxed_stream(cube(3.0e-3, 0.45, 7), {}, 20);
  ASSERT_TRUE(dense.complete);
  EXPECT_EQ(positions_hash(dense), 0xe590baf1d34be0e6ULL);
  const StreamResult sequential = place_stream(cube(3.0e-3, 0.2, 7));
  ASSERT_TRUE(sequential.complete);
  EXPECT_EQ(positions_hash(sequential), 0x796089344cf03739ULL);
}

TEST(RelaxedStream, ObstaclesAreRespected) {
  const StreamBox box = cube(4.0e-3, 0.45, 2);
  const std::vector<Obstacle> obstacles{{{2.0e-3, 2.0e-3, 2.0e-3}, 1.5e-3}, {{0.0, 0.0, 4.0e-3}, 1.0e-3}};
  const StreamResult r = place_relaxed_stream(box, obstacles, 30);
  ASSERT_TRUE(r.complete);
  expect_valid(box, r, obstacles);
}

TEST(RelaxedStream, LowFractionsNeedNoRelaxationAndFailuresAreReported) {
  RelaxationStats st;
  const StreamBox dilute = cube(3.0e-3, 0.16, 4);
  const StreamResult r = place_relaxed_stream(dilute, {}, 10, &st);
  ASSERT_TRUE(r.complete);
  EXPECT_EQ(st.rsa_diameter_m, kD);
  EXPECT_EQ(st.relaxation_sweeps, 1U) << "one pass that finds nothing to push";
  expect_valid(dilute, r);
  StreamBox starved = cube(3.0e-3, 0.45, 4);
  starved.max_attempts = 1;  // the first stage gives up
  EXPECT_FALSE(place_relaxed_stream(starved, {}, 10).complete);
}

}  // namespace
}  // namespace ssdrag::dem
