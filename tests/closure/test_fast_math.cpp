// The vectorisable exp/log of the batched kernels against <cmath>, in ulp of the libm result.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "detail/fast_math.hpp"

namespace {

double ulp_error(double got, double want) {
  const double a = std::abs(want);
  return std::abs(got - want) / (std::nextafter(a, INFINITY) - a);
}

TEST(FastMath, ExpWithinTwoUlp) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> wide(-708.0, 709.0), narrow(-5.0, 5.0);
  double worst = 0.0;
  for (int i = 0; i < 400000; ++i) {
    const double x = i % 2 ? wide(rng) : narrow(rng);
    worst = std::max(worst, ulp_error(ssdrag::detail::fast_exp(x), std::exp(x)));
  }
  EXPECT_LE(worst, 2.0);
  EXPECT_EQ(ssdrag::detail::fast_exp(0.0), 1.0);
  // documented saturation: finite and normal outside [-708, 709]
  EXPECT_EQ(ssdrag::detail::fast_exp(1000.0), ssdrag::detail::fast_exp(709.0));
  EXPECT_GT(ssdrag::detail::fast_exp(-1000.0), 0.0);
  EXPECT_TRUE(std::isnormal(ssdrag::detail::fast_exp(-1000.0)));
}

TEST(FastMath, LogWithinTwoUlp) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> expo(-700.0, 700.0), near_one(0.5, 2.0);
  double worst = 0.0;
  for (int i = 0; i < 400000; ++i) {
    const double x = i % 2 ? std::exp(expo(rng)) : near_one(rng);
    const double want = std::log(x);
    if (want != 0.0) worst = std::max(worst, ulp_error(ssdrag::detail::fast_log(x), want));
  }
  EXPECT_LE(worst, 2.0);
  EXPECT_EQ(ssdrag::detail::fast_log(1.0), 0.0);
  EXPECT_NEAR(ssdrag::detail::fast_log(1e-6), std::log(1e-6), 1e-15 * 14);
}

}  // namespace
