/// \file free_flight_catch_up.cpp
/// \brief Lazy free flight brought up to date (see free_flight_catch_up.hpp).
#include "free_flight_catch_up.hpp"

#include <algorithm>
#include <bit>
#include <cmath>

#include "active_kernels.hpp"  // SSDRAG_DEM_CLONES
#include "dem/detail/free_flight.hpp"

namespace ssdrag::dem::fast {

namespace {

/// Particles per chunk of the catch-up (gathered, advanced lane by lane, scattered back).
constexpr int kLanes = 64;

constexpr std::uint64_t kExponentMask = 0x7ff, kFractionMask = (std::uint64_t{1} << 52) - 1;
constexpr std::uint64_t kMagnitudeMask = ~(std::uint64_t{1} << 63);
/// bits(2^52): OR-ed with an integer k < 2^52 it is the double 2^52 + k (exactly), so k = that - 2^52 with
/// two vector instructions (AVX2 has no 64-bit integer to double conversion).
constexpr std::uint64_t kTwo52Bits = 0x4330000000000000;
constexpr double kTwo52 = 4503599627370496.0;

[[gnu::always_inline]] inline double small_integer_as_double(std::uint64_t k) {
  return std::bit_cast<double>(kTwo52Bits | k) - kTwo52;
}

/// A free particle's kicks with F = 0 and g = 0: v += h (0 * (1/m) + 0) = v + 0 (only turns -0 into +0);
/// their number does not matter, once is all of them.
void zero_force_kicks(const FreeFlightArrays& p, std::uint32_t i) {
  p.vx[i] += 0.0; p.vy[i] += 0.0; p.vz[i] += 0.0;
  p.wx[i] += 0.0; p.wy[i] += 0.0; p.wz[i] += 0.0;
}

/// Rounds of the vector pass after the first one (each: three plain additions, then a jump to the binade's
/// edge or to the end), over the lanes that still have steps left (moved to the front: a particle crossing
/// zero crosses ~30 binades, its neighbours in the block none); lanes left after them go on one by one.
constexpr int kVectorRounds = 64;

/// One vector pass over lanes [0, w): x[l] after up to left[l] additions of c[l] (three, then a jump to the end
/// or to its binade's edge), left[l] the additions still to go. Returns nonzero if any are.
[[gnu::always_inline]] inline std::uint64_t vector_round(double* x, const double* c, std::uint64_t* left, int w) {
  std::uint64_t any_left = 0;
  // detail::repeated_add's loop body, lane by lane without branches (free_flight.hpp says why it is
  // exact): three plain additions x1, x2, x3; if they are normal numbers of one sign and binade, the
  // increment d = x3 - x2 holds while the mantissa of x3 + j d stays in [2^52 + 1, 2^53 - 1], and x3 + j d
  // is exact. Written with 64-bit lanes only (flags as 0/1 integers, no short-circuit) so that GCC
  // vectorises it (on its own: with "omp simd" GCC 12 left this loop scalar in every clone).
  for (int l = 0; l < w; ++l) {
    const double x0 = x[l], cl = c[l];
    const double x1 = x0 + cl, x2 = x1 + cl, x3 = x2 + cl;
    const std::uint64_t nl = left[l];
    const auto b1 = std::bit_cast<std::uint64_t>(x1), b2 = std::bit_cast<std::uint64_t>(x2),
               b3 = std::bit_cast<std::uint64_t>(x3);
    const std::uint64_t top = b3 >> 52, exponent = top & kExponentMask;
    const std::uint64_t many = static_cast<std::uint64_t>(nl > 3);
    const std::uint64_t jumpable = many & static_cast<std::uint64_t>((nl >> 52) == 0) &
                                   static_cast<std::uint64_t>((b1 >> 52) == top) &
                                   static_cast<std::uint64_t>((b2 >> 52) == top) &
                                   static_cast<std::uint64_t>(exponent != 0) &
                                   static_cast<std::uint64_t>(exponent != kExponentMask);
    const std::uint64_t m2 = b2 & kMagnitudeMask, m3 = b3 & kMagnitudeMask;
    const bool outward = m3 > m2;  // |x| grows
    // K = |d| / u: the mantissas' difference (one binade: < 2^52 when jumpable); the mantissa of x3 with
    // its leading bit and the steps after x3, as doubles (exact: below 2^53).
    const double k = small_integer_as_double((outward ? m3 - m2 : m2 - m3) & kFractionMask);
    const double mantissa = std::bit_cast<double>(kTwo52Bits | (b3 & kFractionMask));
    const double room = outward ? (2.0 * kTwo52 - 1.0) - mantissa : mantissa - (kTwo52 + 1.0);
    const double steps_after = small_integer_as_double(nl & kFractionMask) - 3.0;
    // floor(room / K) is exact: room + K < 2^53, so the quotient never rounds up to the next integer.
    // K = 0: x3 + c rounds to x3 from here on (every step left is taken).
    double j = k > 0.0 ? std::floor(room / k) : steps_after;
    j = std::max(0.0, std::min(j, steps_after));
    const double plain = nl == 0 ? x0 : (nl == 1 ? x1 : (nl == 2 ? x2 : x3));
    x[l] = jumpable != 0 ? x3 + j * (x3 - x2) : plain;
    const std::uint64_t jumps = jumpable != 0 ? (std::bit_cast<std::uint64_t>(j + kTwo52) & kFractionMask) : 0;
    const std::uint64_t rest = many != 0 ? nl - 3 - jumps : 0;
    left[l] = rest;
    any_left |= rest;
  }
  return any_left;
}

/// repeated_add_lanes for lanes [0, w) of one block (w <= kLanes).
SSDRAG_DEM_CLONES void repeated_add_block(double* x, const double* c, const std::uint64_t* n, int w) {
  alignas(64) std::uint64_t left[kLanes];
  for (int l = 0; l < w; ++l) left[l] = n[l];
  if (vector_round(x, c, left, w) == 0) return;
  // The lanes with steps left, moved to the front (lane[k]: where entry k came from).
  alignas(64) double xk[kLanes], ck[kLanes];
  alignas(64) std::uint64_t lk[kLanes];
  int lane[kLanes];
  int m = 0;
  for (int l = 0; l < w; ++l) {
    if (left[l] == 0) continue;
    lane[m] = l; xk[m] = x[l]; ck[m] = c[l]; lk[m] = left[l];
    ++m;
  }
  for (int round = 0; round < kVectorRounds && m > 0; ++round) {
    if (vector_round(xk, ck, lk, m) == 0) break;
    int kept = 0;
    for (int k = 0; k < m; ++k) {
      if (lk[k] == 0) { x[lane[k]] = xk[k]; continue; }
      lane[kept] = lane[k]; xk[kept] = xk[k]; ck[kept] = ck[k]; lk[kept] = lk[k];
      ++kept;
    }
    m = kept;
  }
  for (int k = 0; k < m; ++k) x[lane[k]] = lk[k] == 0 ? xk[k] : detail::repeated_add(xk[k], ck[k], lk[k]);
}

/// Brings particles ids[0..m) (m <= kLanes) to step s: the zero-force kicks and s - tp additions per axis.
void catch_up_chunk(const FreeFlightArrays& p, const std::uint32_t* ids, int m, std::uint64_t s, double dt) {
  alignas(64) double c[3][kLanes], inc[3][kLanes];
  alignas(64) std::uint64_t n[kLanes];
  bool any_nonzero[3] = {false, false, false};
  for (int l = 0; l < m; ++l) {
    const std::uint32_t i = ids[l];
    zero_force_kicks(p, i);
    c[0][l] = p.x[i]; c[1][l] = p.y[i]; c[2][l] = p.z[i];
    inc[0][l] = dt * p.vx[i]; inc[1][l] = dt * p.vy[i]; inc[2][l] = dt * p.vz[i];
    n[l] = s - p.tp[i];
    for (int a = 0; a < 3; ++a) any_nonzero[a] = any_nonzero[a] || inc[a][l] != 0.0;
  }
  for (int a = 0; a < 3; ++a) {
    if (any_nonzero[a]) {
      repeated_add_block(c[a], inc[a], n, m);
    } else {
      // x + 0 repeated equals x + 0 once (only -0 becomes +0); any n >= 1 gives the same result.
      for (int l = 0; l < m; ++l) if (n[l] > 0) c[a][l] += inc[a][l];
    }
  }
  for (int l = 0; l < m; ++l) {
    const std::uint32_t i = ids[l];
    p.x[i] = c[0][l]; p.y[i] = c[1][l]; p.z[i] = c[2][l];
    p.tp[i] = s;
  }
}

}  // namespace

void repeated_add_lanes(double* x, const double* c, const std::uint64_t* n, std::size_t m) {
  for (std::size_t b0 = 0; b0 < m; b0 += kLanes)
    repeated_add_block(x + b0, c + b0, n + b0, static_cast<int>(std::min<std::size_t>(kLanes, m - b0)));
}

std::uint64_t advance_free_flight(const FreeFlightArrays& p, const std::vector<std::uint32_t>& ids, std::uint64_t s,
                                  double dt) {
  return advance_free_flight(p, ids.data(), ids.size(), s, dt);
}

std::uint64_t advance_free_flight(const FreeFlightArrays& p, const std::uint32_t* ids, std::size_t n, std::uint64_t s,
                                  double dt) {
  std::uint64_t total = 0;
  for (std::size_t k = 0; k < n; ++k) total += s - p.tp[ids[k]];
  for (std::size_t first = 0; first < n; first += kLanes) {
    const int m = static_cast<int>(std::min<std::size_t>(kLanes, n - first));
    catch_up_chunk(p, ids + first, m, s, dt);
  }
  return total;
}

}  // namespace ssdrag::dem::fast
