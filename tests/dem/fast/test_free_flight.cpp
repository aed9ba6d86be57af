// detail::repeated_add, and its lane-by-lane form repeated_add_lanes (what the fast engine's catch-ups run),
// must equal n sequential additions bit for bit (the fast engine's free flight relies on it), and must not
// cost O(n).
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

#include "dem/detail/free_flight.hpp"
#include "free_flight_catch_up.hpp"

namespace {

using ssdrag::dem::detail::repeated_add;
using ssdrag::dem::fast::repeated_add_lanes;

double loop_add(double x, double c, std::uint64_t n) {
  for (std::uint64_t k = 0; k < n; ++k) x += c;
  return x;
}

void expect_same_bits(double want, double got, double x, double c, std::uint64_t n) {
  EXPECT_EQ(std::bit_cast<std::uint64_t>(want), std::bit_cast<std::uint64_t>(got))
      << std::hexfloat << "x = " << x << ", c = " << c << ", n = " << n << ": loop " << want << ", jump " << got;
}

TEST(FreeFlight, RandomStartsIncrementsAndLengthsMatchTheLoop) {
  std::mt19937_64 rng(20261213);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const std::uint64_t lengths[] = {1, 2, 3, 7, 8, 9, 10, 17, 100, 1000, 4097, 65536, 300001};
  int cases = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const double x = (unit(rng) < 0.5 ? -1.0 : 1.0) * std::pow(10.0, -7.0 + 7.0 * unit(rng));
    const double c = (unit(rng) < 0.5 ? -1.0 : 1.0) * std::pow(10.0, -12.0 + 9.0 * unit(rng));
    for (const std::uint64_t n : lengths) {
      if (trial % 8 != 0 && n > 4097) continue;  // long loops on a subset only (run time)
      expect_same_bits(loop_add(x, c, n), repeated_add(x, c, n), x, c, n);
      ++cases;
    }
  }
  EXPECT_GT(cases, 4000);
}

TEST(FreeFlight, TiesToEvenMatchTheLoop) {
  // c = (K + 1/2) u for the binade of x: every addition is a tie; the first lands on an even multiple.
  for (const int e : {-10, 0, 5}) {
    const double u = std::ldexp(1.0, e - 52);
    for (const double K : {0.0, 1.0, 2.0, 3.0, 1000.0, 12345.0}) {
      for (const double sign : {1.0, -1.0}) {
        for (const double odd : {0.0, 1.0}) {
          const double x = sign * (std::ldexp(1.5, e) + odd * u);
          for (const double dir : {1.0, -1.0}) {
            const double c = dir * (K + 0.5) * u;
            for (const std::uint64_t n : {5ull, 50ull, 100000ull}) expect_same_bits(loop_add(x, c, n), repeated_add(x, c, n), x, c, n);
          }
        }
      }
    }
  }
}

TEST(FreeFlight, TieOnEnteringABinadeMatchesTheLoop) {
  // x0 = 1 - 4u in the finer binade below 1, c = 3.5 u (u = ulp(1)): x1 = 1 - u/2 (still below), x2 = 1 + 3u
  // (exact, odd), x3 = 1 + 6u (a tie, to even), then +4u per step: the increment x3 - x2 = 3u is not the
  // lasting one, so a jump may only start from a point whose predecessor was in the same binade.
  const double u = std::ldexp(1.0, -52);
  for (const double sign : {1.0, -1.0}) {
    const double x0 = sign * (1.0 - 4.0 * u), c = sign * 3.5 * u;
    for (const std::uint64_t n : {3ull, 4ull, 10ull, 1000ull, 100000ull})
      expect_same_bits(loop_add(x0, c, n), repeated_add(x0, c, n), x0, c, n);
  }
}

TEST(FreeFlight, CrossingZeroAndBinadesMatchesTheLoop) {
  // A paper-case coordinate: 0.5 m/s for 2.5e-7 s per step from 5 mm above the big sphere to 5 mm below.
  const double c = 2.5e-7 * -0.5;
  for (const double x : {5.0e-3, 1.0e-3, 1.0e-9, 0.0, -0.0, -2.0e-3}) {
    for (const std::uint64_t n : {7999ull, 8000ull, 8001ull, 80000ull, 400000ull})
      expect_same_bits(loop_add(x, c, n), repeated_add(x, c, n), x, c, n);
  }
  // Inexact increment from zero over ten million steps.
  expect_same_bits(loop_add(0.0, 0.1, 10000000), repeated_add(0.0, 0.1, 10000000), 0.0, 0.1, 10000000);
}

TEST(FreeFlight, ZeroIncrementOnlyTurnsMinusZeroIntoPlusZero) {
  EXPECT_EQ(std::bit_cast<std::uint64_t>(repeated_add(-0.0, 0.0, 1000)), std::bit_cast<std::uint64_t>(0.0));
  EXPECT_EQ(std::bit_cast<std::uint64_t>(repeated_add(-0.0, -0.0, 1000)), std::bit_cast<std::uint64_t>(-0.0));
  EXPECT_EQ(repeated_add(0.25, 0.0, 1000), 0.25);
  EXPECT_EQ(repeated_add(0.25, 1.0, 0), 0.25);
}

TEST(FreeFlight, CostDoesNotGrowWithTheNumberOfSteps) {
  // 2^40 exact additions of 2^-30 to 1: the loop would take hours; the result is known exactly.
  const std::uint64_t n = std::uint64_t{1} << 40;
  EXPECT_EQ(repeated_add(1.0, std::ldexp(1.0, -30), n), 1025.0);
  // Too small to move x at all: 1 + 2^-60 == 1 from the first step on.
  EXPECT_EQ(repeated_add(1.0, std::ldexp(1.0, -60), n), 1.0);
}

/// Lanes gathered from (x, c, n) cases, run through repeated_add_lanes, each compared with the loop.
struct Lanes {
  std::vector<double> x, c;
  std::vector<std::uint64_t> n;
  void add(double xi, double ci, std::uint64_t ni) { x.push_back(xi); c.push_back(ci); n.push_back(ni); }
  void expect_the_loops_bits() const {
    std::vector<double> got = x;
    repeated_add_lanes(got.data(), c.data(), n.data(), got.size());
    for (std::size_t l = 0; l < x.size(); ++l) expect_same_bits(loop_add(x[l], c[l], n[l]), got[l], x[l], c[l], n[l]);
  }
};

TEST(FreeFlightLanes, RandomStartsIncrementsAndLengthsMatchTheLoop) {
  // Mixed lengths side by side (the lanes of one block differ), and a last block of 37 lanes.
  std::mt19937_64 rng(20261214);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const std::uint64_t lengths[] = {0, 1, 2, 3, 4, 7, 8, 9, 17, 100, 101, 1000, 4097, 65536};
  Lanes lanes;
  for (int trial = 0; trial < 700; ++trial) {
    const double x = (unit(rng) < 0.5 ? -1.0 : 1.0) * std::pow(10.0, -7.0 + 7.0 * unit(rng));
    const double c = (unit(rng) < 0.5 ? -1.0 : 1.0) * std::pow(10.0, -12.0 + 9.0 * unit(rng));
    const std::uint64_t n = lengths[static_cast<std::size_t>(unit(rng) * 14.0) % 14];
    lanes.add(x, c, n);
  }
  lanes.x.resize(64 * 10 + 37);
  lanes.c.resize(lanes.x.size());
  lanes.n.resize(lanes.x.size());
  lanes.expect_the_loops_bits();
}

TEST(FreeFlightLanes, BinadeEdgesTiesAndZeroMatchTheLoop) {
  Lanes lanes;
  // Ties: c = (K + 1/2) u for the binade of x, from an even and an odd multiple, both directions.
  for (const int e : {-10, 0, 5}) {
    const double u = std::ldexp(1.0, e - 52);
    for (const double K : {0.0, 1.0, 2.0, 3.0, 1000.0}) {
      for (const double sign : {1.0, -1.0}) {
        for (const double odd : {0.0, 1.0}) {
          for (const double dir : {1.0, -1.0}) {
            for (const std::uint64_t n : {4ull, 5ull, 50ull, 100000ull})
              lanes.add(sign * (std::ldexp(1.5, e) + odd * u), dir * (K + 0.5) * u, n);
          }
        }
      }
    }
  }
  // Starts a few steps inside a binade's edges (u = ulp(1)): the jump ends on the last point strictly inside or
  // short of it, the rest crosses the edge (into the coarser binade above 2, the finer one below 1).
  const double u = std::ldexp(1.0, -52);
  for (const double sign : {1.0, -1.0}) {
    for (const std::uint64_t n : {3ull, 4ull, 5ull, 6ull, 7ull, 8ull, 9ull, 12ull}) {
      lanes.add(sign * (2.0 - 16.0 * u), sign * 2.0 * u, n);         // outward to 2
      lanes.add(sign * (1.0 + 16.0 * u), sign * -2.0 * u, n);        // inward to 1
      // Inward with |c| a bit above |d|: the step from 1 + 2u lands on 1 - u/2, not on 1 (the jump must stop
      // short of the binade's lowest point).
      for (const double f : {2.375, 2.625}) lanes.add(sign * (1.0 + 16.0 * u), sign * -f * u, n);
      lanes.add(sign * (1.0 - 4.0 * u), sign * 3.5 * u, n * 1000);   // entering a binade on a tie
    }
  }
  // Across zero and several binades (a paper-case coordinate), from zero, from -0, with zero increments.
  for (const double x : {5.0e-3, 1.0e-3, 1.0e-9, 0.0, -0.0, -2.0e-3}) {
    for (const std::uint64_t n : {7999ull, 8000ull, 80000ull}) lanes.add(x, 2.5e-7 * -0.5, n);
    for (const double c : {0.0, -0.0}) {
      for (const std::uint64_t n : {0ull, 1ull, 5ull}) lanes.add(x, c, n);
    }
  }
  // Subnormal increments and starts, and not finite starts.
  lanes.add(std::numeric_limits<double>::denorm_min() * 8, std::numeric_limits<double>::denorm_min(), 1000);
  lanes.add(1.0e-310, -3.0e-312, 500);
  lanes.add(std::numeric_limits<double>::infinity(), 1.0, 10);
  lanes.add(std::numeric_limits<double>::quiet_NaN(), 1.0, 10);
  lanes.add(1.0, std::numeric_limits<double>::infinity(), 10);
  lanes.expect_the_loops_bits();
}

TEST(FreeFlightLanes, CostDoesNotGrowWithTheNumberOfSteps) {
  // 2^40 exact additions of 2^-30 to 1 (1025 exactly), and more than 2^52 steps of an increment too small
  // to move x: the loop would take hours.
  std::vector<double> x = {1.0, 1.0, -1.0};
  const std::vector<double> c = {std::ldexp(1.0, -30), std::ldexp(1.0, -60), -std::ldexp(1.0, -30)};
  const std::vector<std::uint64_t> n = {std::uint64_t{1} << 40, (std::uint64_t{1} << 52) + 5, std::uint64_t{1} << 40};
  repeated_add_lanes(x.data(), c.data(), n.data(), x.size());
  EXPECT_EQ(x[0], 1025.0);
  EXPECT_EQ(x[1], 1.0);
  EXPECT_EQ(x[2], -1025.0);
}

TEST(FreeFlightLanes, CatchUpIsTheReferencesZeroForceSteps) {
  // advance_free_flight against the reference integrator's zero-force step (v += 0 twice, x += dt v), done
  // step by step, for particles behind by different numbers of steps (one chunk of 64 and a partial one).
  const double dt = 2.5e-7;
  const std::size_t n = 100;
  std::vector<double> x(n), y(n), z(n), vx(n), vy(n), vz(n), wx(n), wy(n), wz(n);
  std::vector<std::uint64_t> tp(n);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> pos(-0.02, 0.02), vel(-1.0, 1.0);
  for (std::size_t i = 0; i < n; ++i) {
    x[i] = pos(rng); y[i] = pos(rng); z[i] = pos(rng);
    vx[i] = i % 3 == 0 ? 0.0 : vel(rng); vy[i] = i % 5 == 0 ? -0.0 : vel(rng); vz[i] = -0.7;
    wx[i] = i % 7 == 0 ? -0.0 : vel(rng); wy[i] = 0.0; wz[i] = vel(rng);
    tp[i] = 1000 + 37 * i;
  }
  const std::uint64_t s = 1000 + 37 * n + 5;
  auto wx0 = wx, x0 = x, y0 = y, z0 = z, vx0 = vx, vy0 = vy, vz0 = vz;
  std::vector<std::uint32_t> ids;
  for (std::uint32_t i = 0; i < n; i += 1 + (i % 4 == 0 ? 1 : 0)) ids.push_back(i);
  const ssdrag::dem::fast::FreeFlightArrays a{x.data(), y.data(), z.data(), vx.data(), vy.data(), vz.data(),
                                              wx.data(), wy.data(), wz.data(), tp.data()};
  std::uint64_t expected_steps = 0;
  for (const std::uint32_t i : ids) expected_steps += s - tp[i];
  EXPECT_EQ(ssdrag::dem::fast::advance_free_flight(a, ids, s, dt), expected_steps);
  std::vector<std::uint8_t> listed(n, 0);
  for (const std::uint32_t i : ids) listed[i] = 1;
  for (std::size_t i = 0; i < n; ++i) {
    if (listed[i] == 0) {
      EXPECT_EQ(tp[i], 1000 + 37 * i);
      EXPECT_EQ(std::bit_cast<std::uint64_t>(x[i]), std::bit_cast<std::uint64_t>(x0[i]));
      continue;
    }
    double px = x0[i], py = y0[i], pz = z0[i], ux = vx0[i], uy = vy0[i], uz = vz0[i], ox = wx0[i];
    for (std::uint64_t k = 1000 + 37 * i; k < s; ++k) {
      ux += 0.5 * dt * 0.0; uy += 0.5 * dt * 0.0; uz += 0.5 * dt * 0.0; ox += 0.5 * dt * 0.0;
      px += dt * ux; py += dt * uy; pz += dt * uz;
      ux += 0.5 * dt * 0.0; uy += 0.5 * dt * 0.0; uz += 0.5 * dt * 0.0; ox += 0.5 * dt * 0.0;
    }
    EXPECT_EQ(tp[i], s);
    for (const auto& [want, got] : {std::pair{px, x[i]}, {py, y[i]}, {pz, z[i]}, {ux, vx[i]}, {uy, vy[i]}, {uz, vz[i]}, {ox, wx[i]}})
      EXPECT_EQ(std::bit_cast<std::uint64_t>(want), std::bit_cast<std::uint64_t>(got)) << "particle " << i;
  }
}

}  // namespace
