#pragma once
// Branch-free exp and log that GCC auto-vectorises (libm's calls do not vectorise), for the batched
// correction kernels. Accuracy: within 2 ulp of the correctly rounded result on their domains (tested in
// tests/closure/test_fast_math.cpp against <cmath>).
//   fast_exp: x clamped to [-708, 709] (so the result is always finite and normal: exp(709) = 8.2e307,
//             exp(-708) = 3.3e-308); callers never need more.
//   fast_log: x > 0 finite and normal (>= 2.2e-308); no checks (callers floor their arguments).
// Method: exp by Cody-Waite reduction x = k ln2 + r, |r| <= ln2/2, and a degree-13 Taylor polynomial;
// log by x = 2^e m, m in [sqrt(1/2), sqrt(2)), ln m = 2 atanh(s), s = (m - 1)/(m + 1), odd series to s^21.
#include <bit>
#include <cstdint>

namespace ssdrag::detail {

inline double fast_exp(double x) {
  constexpr double log2e = 1.4426950408889634074;
  constexpr double ln2_hi = 6.93147180369123816490e-01;  // ln2 with 32 trailing zero bits: k ln2_hi is exact
  constexpr double ln2_lo = 1.90821492927058770002e-10;
  constexpr double shifter = 6755399441055744.0;          // 1.5 * 2^52: adding it rounds to an integer
  x = x < -708.0 ? -708.0 : (x > 709.0 ? 709.0 : x);
  const double kd = x * log2e + shifter;
  const double k = kd - shifter;
  const double r = (x - k * ln2_hi) - k * ln2_lo;
  // Taylor coefficients 1/n!, Horner
  double p = 1.0 / 6227020800.0;   // 1/13!
  p = p * r + 1.0 / 479001600.0;   // 1/12!
  p = p * r + 1.0 / 39916800.0;
  p = p * r + 1.0 / 3628800.0;
  p = p * r + 1.0 / 362880.0;
  p = p * r + 1.0 / 40320.0;
  p = p * r + 1.0 / 5040.0;
  p = p * r + 1.0 / 720.0;
  p = p * r + 1.0 / 120.0;
  p = p * r + 1.0 / 24.0;
  p = p * r + 1.0 / 6.0;
  p = p * r + 0.5;
  p = p * r + 1.0;
  p = p * r + 1.0;
  // 2^k from the integer in kd's low mantissa bits
  const std::int64_t ki = std::bit_cast<std::int64_t>(kd) - std::bit_cast<std::int64_t>(shifter);
  const double scale = std::bit_cast<double>(static_cast<std::uint64_t>(ki + 1023) << 52);
  return p * scale;
}

inline double fast_log(double x) {
  constexpr double ln2_hi = 6.93147180369123816490e-01;
  constexpr double ln2_lo = 1.90821492927058770002e-10;
  constexpr double sqrt2 = 1.41421356237309504880;
  constexpr double two52 = 4503599627370496.0;
  const std::uint64_t bits = std::bit_cast<std::uint64_t>(x);
  // biased exponent as a double without an int64 -> double conversion (which SSE2/AVX2 lack)
  const double e_biased = std::bit_cast<double>((bits >> 52) | std::bit_cast<std::uint64_t>(two52)) - two52;
  double m = std::bit_cast<double>((bits & 0x000FFFFFFFFFFFFFULL) | 0x3FF0000000000000ULL);  // [1, 2)
  const bool high = m > sqrt2;
  m = high ? 0.5 * m : m;
  const double e = e_biased - 1023.0 + (high ? 1.0 : 0.0);
  const double s = (m - 1.0) / (m + 1.0);
  const double s2 = s * s;
  double p = 1.0 / 21.0;
  p = p * s2 + 1.0 / 19.0;
  p = p * s2 + 1.0 / 17.0;
  p = p * s2 + 1.0 / 15.0;
  p = p * s2 + 1.0 / 13.0;
  p = p * s2 + 1.0 / 11.0;
  p = p * s2 + 1.0 / 9.0;
  p = p * s2 + 1.0 / 7.0;
  p = p * s2 + 1.0 / 5.0;
  p = p * s2 + 1.0 / 3.0;
  const double tail = 2.0 * s * s2 * p;  // 2 (s^3/3 + s^5/5 + ...)
  return e * ln2_hi + ((e * ln2_lo + tail) + 2.0 * s);
}

}  // namespace ssdrag::detail
