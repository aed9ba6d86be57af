#pragma once
// Branch-free exp and log that GCC auto-vectorises (libm's calls do not vectorise), for the batched
// correction kernels. Accuracy: within 2 ulp of the correctly rounded result on their domains (tested in
// tests/closure/test_fast_math.cpp against <cmath>).
//   fast_exp: x clamped to [-708, 709] (so the result is always finite and normal: exp(709) = 8.2e307,
//             exp(-708) = 3.3e-308); callers never need more.
//   fast_log: x > 0 finite and normal (>= 2.2e-308); no checks (callers floor their arguments).
// Method: exp by Cody-Waite reduction x = k ln2 + r, |r| <= ln2/2, exp(r) = 1 + r + r^2 q(r) with q of degree 9;
// log by x = 2^e m, m in [sqrt(1/2), sqrt(2)), ln m = 2s + 2s^3 P(s^2), s = (m - 1)/(m + 1), P of degree 6.
// q and P are Chebyshev fits on those intervals (max error of the fit 2e-17 resp. 5e-18 relative to the
// result; benchmarks/closure/fit_fast_math.py) evaluated by Estrin's scheme: the batched kernels are bound by
// the latency of these chains, and Estrin's is about half as deep as Horner's for the same operation count.
// No FMA (contraction is off in the library), so every ISA level gives the same bits. Always inlined: a
// call in a kernel's loop stops its vectorisation (10x slower), and GCC's inlining budget for a translation
// unit is not a thing to rely on (the batched call with its per-cell fields went past it).
#include <bit>
#include <cstdint>

namespace ssdrag::detail {

[[gnu::always_inline]] inline double fast_exp(double x) {
  constexpr double log2e = 1.4426950408889634074;
  constexpr double ln2_hi = 6.93147180369123816490e-01;  // ln2 with 32 trailing zero bits: k ln2_hi is exact
  constexpr double ln2_lo = 1.90821492927058770002e-10;
  constexpr double shifter = 6755399441055744.0;          // 1.5 * 2^52: adding it rounds to an integer
  x = x < -708.0 ? -708.0 : (x > 709.0 ? 709.0 : x);
  const double kd = x * log2e + shifter;
  const double k = kd - shifter;
  const double r = (x - k * ln2_hi) - k * ln2_lo;
  // exp(r) = 1 + r + r^2 q(r), q = sum c_j r^j (Chebyshev fit, degree 9), Estrin
  const double r2 = r * r, r4 = r2 * r2, r8 = r4 * r4;
  const double e0 = 0.5000000000000001 + 0.16666666666666669 * r;
  const double e1 = 0.041666666666624164 + 0.008333333333330065 * r;
  const double e2 = 0.0013888888917196719 + 0.00019841269863040545 * r;
  const double e3 = 2.4801521322368692e-05 + 2.7557268480310024e-06 * r;
  const double e4 = 2.7620075879983367e-07 + 2.5100375832561234e-08 * r;
  const double q = ((e0 + e1 * r2) + (e2 + e3 * r2) * r4) + e4 * r8;
  const double p = 1.0 + (r + r2 * q);
  // 2^k from the integer in kd's low mantissa bits
  const std::int64_t ki = std::bit_cast<std::int64_t>(kd) - std::bit_cast<std::int64_t>(shifter);
  const double scale = std::bit_cast<double>(static_cast<std::uint64_t>(ki + 1023) << 52);
  return p * scale;
}

[[gnu::always_inline]] inline double fast_log(double x) {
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
  // P(x) = (atanh(sqrt x)/sqrt x - 1)/x on [0, 0.02944] (Chebyshev fit, degree 6), Estrin
  const double s4 = s2 * s2, s8 = s4 * s4;
  const double e0 = 0.3333333333333335 + 0.19999999999949752 * s2;
  const double e1 = 0.14285714312987743 + 0.1111110556739754 * s2;
  const double e2 = 0.09091444562630861 + 0.07665860800278021 * s2;
  const double p = (e0 + e1 * s4) + (e2 + 0.07308224842521703 * s4) * s8;
  const double tail = 2.0 * s * s2 * p;  // 2 (s^3/3 + s^5/5 + ...)
  return e * ln2_hi + ((e * ln2_lo + tail) + 2.0 * s);
}

}  // namespace ssdrag::detail
