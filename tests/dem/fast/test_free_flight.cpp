// detail::repeated_add must equal n sequential additions bit for bit (the fast engine's free flight relies
// on it), and must not cost O(n).
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <random>

#include "dem/detail/free_flight.hpp"

namespace {

using ssdrag::dem::detail::repeated_add;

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

}  // namespace
