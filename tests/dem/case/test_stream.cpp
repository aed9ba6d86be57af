/// \file test_stream.cpp
/// \brief Stream placement: reproducible from the seed, no overlaps (brute force), fraction reached, obstacles
/// respected, the paper's particle count.
#include "dem/case/stream.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <random>

#include "stream_checks.hpp"

namespace ssdrag::dem {
namespace {

StreamBox small_box(double fraction, std::uint64_t seed = 1) {
  StreamBox b;
  b.lo_m = {-2.0e-3, -2.0e-3, 1.0e-3};
  b.hi_m = {2.0e-3, 2.0e-3, 5.0e-3};
  b.diameter_m = 5.0e-4;
  b.solid_fraction = fraction;
  b.seed = seed;
  return b;
}

using test::expect_valid;

TEST(Stream, UnitIntervalMapping) {
  EXPECT_EQ(unit_interval(0), 0.0);
  EXPECT_LT(unit_interval(std::numeric_limits<std::uint64_t>::max()), 1.0);
  EXPECT_EQ(unit_interval(std::uint64_t{1} << 63), 0.5);
}

TEST(Stream, CountFromFraction) {
  StreamBox b = small_box(0.16);
  const double sphere = std::numbers::pi / 6.0 * 1.25e-10;
  EXPECT_EQ(stream_count(b), static_cast<std::uint64_t>(std::llround(0.16 * 64e-9 / sphere)));
}

TEST(Stream, NoOverlapsAgainstBruteForceAndFractionReached) {
  for (const double phi : {0.06, 0.16, 0.30}) {
    const StreamBox box = small_box(phi, 3);
    const StreamResult r = place_stream(box);
    ASSERT_TRUE(r.complete) << phi;
    EXPECT_EQ(r.centres_m.size(), r.requested_count);
    expect_valid(box, r);
    // Count rounding: at most half a sphere's volume away from the target.
    const double sphere_fraction = std::numbers::pi / 6.0 * 1.25e-10 / 64e-9;
    EXPECT_NEAR(r.achieved_solid_fraction, phi, 0.5 * sphere_fraction + 1e-15) << phi;
  }
}

TEST(Stream, ReproducibleFromTheSeed) {
  const StreamResult a = place_stream(small_box(0.16, 42));
  const StreamResult b = place_stream(small_box(0.16, 42));
  const StreamResult c = place_stream(small_box(0.16, 43));
  ASSERT_EQ(a.centres_m.size(), b.centres_m.size());
  for (std::size_t i = 0; i < a.centres_m.size(); ++i) EXPECT_EQ(a.centres_m[i], b.centres_m[i]);
  EXPECT_NE(a.centres_m[0], c.centres_m[0]);
}

TEST(Stream, FixedRecipeGivesKnownFirstSphere) {
  // The recipe is specified (mt19937_64, u = (draw >> 11) 2^-53, draws x, y, z): the first candidate is
  // always accepted, so the first centre placed follows from the first three draws on every platform. The
  // centres come back numbered by z, then y, then x.
  const StreamBox box = small_box(0.16, 1);
  std::mt19937_64 rng(1);
  const double ux = unit_interval(rng()), uy = unit_interval(rng()), uz = unit_interval(rng());
  const StreamResult r = place_stream(box);
  const double rad = 2.5e-4;
  const Vec3 first{(box.lo_m.x + rad) + ux * ((box.hi_m.x - rad) - (box.lo_m.x + rad)),
                   (box.lo_m.y + rad) + uy * ((box.hi_m.y - rad) - (box.lo_m.y + rad)),
                   (box.lo_m.z + rad) + uz * ((box.hi_m.z - rad) - (box.lo_m.z + rad))};
  const auto same = [&](const Vec3& c) { return c.x == first.x && c.y == first.y && c.z == first.z; };
  EXPECT_EQ(std::count_if(r.centres_m.begin(), r.centres_m.end(), same), 1);
  ASSERT_GT(r.centres_m.size(), 100u);
  for (std::size_t i = 1; i < r.centres_m.size(); ++i) {
    const Vec3 &a = r.centres_m[i - 1], &b = r.centres_m[i];
    ASSERT_TRUE(a.z < b.z || (a.z == b.z && (a.y < b.y || (a.y == b.y && a.x < b.x)))) << "not numbered by z, y, x at " << i;
  }
  // mt19937_64's 10000th output for the default seed is fixed by the standard ([rand.predef]).
  std::mt19937_64 std_check;
  std_check.discard(9999);
  EXPECT_EQ(std_check(), 9981545732273789042ULL);
}

TEST(Stream, ObstaclesAreRespected) {
  const StreamBox box = small_box(0.2, 5);
  const std::vector<Obstacle> obstacles{{{0.0, 0.0, 3.0e-3}, 2.0e-3}, {{2.0e-3, 2.0e-3, 1.0e-3}, 1.0e-3}};
  const StreamResult r = place_stream(box, obstacles);
  ASSERT_TRUE(r.complete);
  expect_valid(box, r, obstacles);
}

TEST(Stream, UnreachableFractionIsReportedNotThrown) {
  StreamBox box = small_box(0.34, 1);
  box.max_attempts = 10;
  const StreamResult r = place_stream(box);
  EXPECT_FALSE(r.complete);
  EXPECT_LT(r.centres_m.size(), r.requested_count);
  expect_valid(box, r);
}

TEST(Stream, SparseLargeBoxNeedsNoHugeGrid) {
  StreamBox box;
  box.lo_m = {0.0, 0.0, 0.0};
  box.hi_m = {1.0, 1.0, 1.0};  // 8e9 cells of edge d would be 32 GB
  box.diameter_m = 5.0e-4;
  box.solid_fraction = 1e-7;
  const StreamResult r = place_stream(box);
  ASSERT_TRUE(r.complete);
  EXPECT_EQ(r.centres_m.size(), 1528U);
  expect_valid(box, r);
}

TEST(Stream, PaperStreamCountAndSpeed) {
  StreamBox box;
  box.lo_m = {-0.01, -0.01, 6.25e-3};
  box.hi_m = {0.01, 0.01, 6.25e-3 + 0.06};
  box.diameter_m = 5.0e-4;
  box.solid_fraction = 0.16;
  const auto t0 = std::chrono::steady_clock::now();
  const StreamResult r = place_stream(box);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_TRUE(r.complete);
  EXPECT_EQ(r.centres_m.size(), 58671U);  // + the big sphere = 58,672 particles, as in the paper's d_b = 5 d_s run
  EXPECT_NEAR(r.achieved_solid_fraction, 0.16, 1e-5);
  EXPECT_LT(s, 5.0) << "placement of 58,671 spheres took " << s << " s";
  RecordProperty("placement_seconds", std::to_string(s));
}

}  // namespace
}  // namespace ssdrag::dem
