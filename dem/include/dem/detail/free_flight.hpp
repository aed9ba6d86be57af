#pragma once
/// \file free_flight.hpp
/// \brief Exact free flight: the result of n sequential additions x += c in IEEE double arithmetic
/// (round to nearest, ties to even), bit for bit, in a cost that grows with the number of binades x
/// crosses instead of with n.
///
/// Why it is exact. Inside one binade [2^e, 2^(e+1)) every double is a multiple of u = 2^(e-52). When both
/// x_k and x_{k+1} lie strictly inside the binade, fl(x_k + c) is the multiple of u nearest to x_k + c, i.e.
/// x_k + K u with K = round(c / u) -- the same K at every step, except when c / u is a half-integer (a tie):
/// then the first rounding lands on an even multiple and every later one adds the same even K. So after
/// two plain additions that stay in the binade, the increment d = x_{k+1} - x_k is constant until x
/// reaches the binade's edge, and x_k + j d is exact (a multiple of u inside the binade, representable).
/// Steps that cross a binade edge, and steps near zero, are done one by one.
#include <cmath>
#include <cstdint>

namespace ssdrag::dem::detail {

/// x after n additions of c, each rounded (x = x + c; repeated n times), identical to the loop.
inline double repeated_add(double x, double c, std::uint64_t n) {
  if (n == 0) return x;
  if (c == 0.0 || !std::isfinite(c) || !std::isfinite(x)) return x + c;  // x + 0 is idempotent
  while (n > 0) {
    if (n <= 8) {
      for (; n > 0; --n) x += c;
      return x;
    }
    // Three plain steps: x1 starts the binade, x2 is a rounding from a multiple of u, x3 - x2 the increment.
    const double x1 = x + c;
    const double x2 = x1 + c;
    const double x3 = x2 + c;
    n -= 3;
    x = x3;
    if (!std::isnormal(x1) || !std::isnormal(x2) || !std::isnormal(x3)) continue;
    if (std::signbit(x1) != std::signbit(x3) || std::signbit(x2) != std::signbit(x3)) continue;
    const int e = std::ilogb(x3);
    if (std::ilogb(x1) != e || std::ilogb(x2) != e) continue;
    const double d = x3 - x2;  // exact: two multiples of u in one binade
    if (d == 0.0) return x3;   // fl(x + c) == x from here on
    const auto m = static_cast<std::uint64_t>(std::ldexp(std::fabs(x3), 52 - e));  // in [2^52, 2^53)
    const auto k = static_cast<std::uint64_t>(std::ldexp(std::fabs(d), 52 - e));   // >= 1
    constexpr std::uint64_t lo = (std::uint64_t{1} << 52) + 1, hi = (std::uint64_t{1} << 53) - 1;
    const bool outward = std::signbit(d) == std::signbit(x3);  // |x| grows
    // Strictly inside means lo <= |m| <= hi for every point reached by a jump.
    const std::uint64_t room = outward ? (m <= hi ? hi - m : 0) : (m >= lo ? m - lo : 0);
    const std::uint64_t j = std::min<std::uint64_t>(room / k, n);
    if (j == 0) continue;
    x = x3 + static_cast<double>(j) * d;  // j d = (j K) u with j K < 2^53: exact, and so is the sum
    n -= j;
  }
  return x;
}

}  // namespace ssdrag::dem::detail
