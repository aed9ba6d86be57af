/// \file free_flight_catch_up.cpp
/// \brief Lazy free flight brought up to date (see free_flight_catch_up.hpp).
#include "free_flight_catch_up.hpp"

#include <algorithm>
#include <limits>

#include "active_kernels.hpp"  // SSDRAG_DEM_CLONES
#include "dem/detail/free_flight.hpp"

namespace ssdrag::dem::fast {

namespace {

/// Lanes of the addition loop (independent addition chains kept in flight). 64: a stream along one axis puts
/// all additions on that axis, and 8 AVX-512 chains hide the add latency (16 lanes: the run ~4 % slower).
constexpr int kLanes = 64;
/// Particles further behind than this many steps are brought up to date by detail::repeated_add (exact jumps
/// within binades, ~0.1 us per axis) instead of the addition loop (~0.05 ns per addition and lane).
constexpr std::uint64_t kJumpAfterSteps = 2048;
/// A chunk costs its longest gap's additions whatever its number of particles (the lanes run in step), a jump
/// ~0.2 us per particle: in a list of m < kLanes particles each one jumps beyond kJumpPerParticleSteps * m
/// steps (one particle made active mid-epoch: beyond 64 steps).
constexpr std::uint64_t kJumpPerParticleSteps = 64;

/// c[l] += inc[l], n times, for kLanes independent lanes: additions only (nothing to contract into an FMA),
/// so every instruction set gives the same bits; compiled for AVX-512 and AVX2 as well, picked at run time.
SSDRAG_DEM_CLONES void add_repeatedly(double* c, const double* inc, std::uint64_t n) {
  alignas(64) double x[kLanes];
  alignas(64) double d[kLanes];
  for (int l = 0; l < kLanes; ++l) { x[l] = c[l]; d[l] = inc[l]; }
  for (std::uint64_t k = 0; k < n; ++k) {
#pragma omp simd
    for (int l = 0; l < kLanes; ++l) x[l] += d[l];
  }
  for (int l = 0; l < kLanes; ++l) c[l] = x[l];
}

/// A free particle's kicks with F = 0 and g = 0: v += h (0 * (1/m) + 0) = v + 0 (only turns -0 into +0);
/// their number does not matter, once is all of them.
void zero_force_kicks(const FreeFlightArrays& p, std::uint32_t i) {
  p.vx[i] += 0.0; p.vy[i] += 0.0; p.vz[i] += 0.0;
  p.wx[i] += 0.0; p.wy[i] += 0.0; p.wz[i] += 0.0;
}

/// Brings particles ids[0..m) (m <= kLanes) to step s: the zero-force kicks and s - tp additions per axis.
void catch_up_chunk(const FreeFlightArrays& p, const std::uint32_t* ids, int m, std::uint64_t s, double dt) {
  alignas(64) double c[3][kLanes], inc[3][kLanes];
  std::uint64_t n[kLanes];
  std::uint64_t nmin = std::numeric_limits<std::uint64_t>::max();
  bool any_nonzero[3] = {false, false, false};
  for (int l = 0; l < kLanes; ++l) {
    if (l < m) {
      const std::uint32_t i = ids[l];
      zero_force_kicks(p, i);
      c[0][l] = p.x[i]; c[1][l] = p.y[i]; c[2][l] = p.z[i];
      inc[0][l] = dt * p.vx[i]; inc[1][l] = dt * p.vy[i]; inc[2][l] = dt * p.vz[i];
      n[l] = s - p.tp[i];
      nmin = std::min(nmin, n[l]);
    } else {
      c[0][l] = c[1][l] = c[2][l] = 0.0;
      inc[0][l] = inc[1][l] = inc[2][l] = 0.0;
      n[l] = 0;
    }
    for (int a = 0; a < 3; ++a) any_nonzero[a] = any_nonzero[a] || inc[a][l] != 0.0;
  }
  for (int l = m; l < kLanes; ++l) n[l] = nmin;
  for (int a = 0; a < 3; ++a) {
    double* ca = c[a];
    const double* ia = inc[a];
    if (!any_nonzero[a]) {
      // x + 0 repeated equals x + 0 once (only -0 becomes +0); any n >= 1 gives the same result.
      for (int l = 0; l < kLanes; ++l) if (n[l] > 0) ca[l] += ia[l];
      continue;
    }
    add_repeatedly(ca, ia, nmin);
    for (int l = 0; l < m; ++l) {
      double v = ca[l];
      for (std::uint64_t k = nmin; k < n[l]; ++k) v += ia[l];
      ca[l] = v;
    }
  }
  for (int l = 0; l < m; ++l) {
    const std::uint32_t i = ids[l];
    p.x[i] = c[0][l]; p.y[i] = c[1][l]; p.z[i] = c[2][l];
    p.tp[i] = s;
  }
}

/// Brings particle i to step s: the zero-force kicks, then s - tp additions per axis, by exact jumps.
void jump(const FreeFlightArrays& p, std::uint32_t i, std::uint64_t s, double dt) {
  zero_force_kicks(p, i);
  const std::uint64_t n = s - p.tp[i];
  p.x[i] = detail::repeated_add(p.x[i], dt * p.vx[i], n);
  p.y[i] = detail::repeated_add(p.y[i], dt * p.vy[i], n);
  p.z[i] = detail::repeated_add(p.z[i], dt * p.vz[i], n);
  p.tp[i] = s;
}

}  // namespace

std::uint64_t FreeFlightCatchUp::run(const FreeFlightArrays& p, std::vector<std::uint32_t>& ids, std::uint64_t s,
                                     double dt, int threads) {
  if (ids.empty()) return 0;
  std::uint64_t total = 0;
  for (const std::uint32_t i : ids) total += s - p.tp[i];
  // Far behind: exact jumps, one particle at a time (moved to the front). The others are ordered by their gap
  // (a counting sort: gaps <= kJumpAfterSteps), so that the lanes of a chunk need the same additions.
  const std::uint64_t jump_after = std::min<std::uint64_t>(kJumpAfterSteps, kJumpPerParticleSteps * ids.size());
  const auto mid = std::partition(ids.begin(), ids.end(), [&](std::uint32_t i) { return s - p.tp[i] > jump_after; });
  const auto far = static_cast<std::size_t>(mid - ids.begin());
  for (std::size_t k = 0; k < far; ++k) jump(p, ids[k], s, dt);
  if (ids.size() - far > 1) {
    gap_count_.assign(kJumpAfterSteps + 2, 0);
    for (std::size_t k = far; k < ids.size(); ++k) ++gap_count_[s - p.tp[ids[k]] + 1];
    for (std::size_t g = 0; g + 1 < gap_count_.size(); ++g) gap_count_[g + 1] += gap_count_[g];
    sorted_gap_.resize(ids.size() - far);
    for (std::size_t k = far; k < ids.size(); ++k) sorted_gap_[gap_count_[s - p.tp[ids[k]]]++] = ids[k];
    std::copy(sorted_gap_.begin(), sorted_gap_.end(), ids.begin() + static_cast<std::ptrdiff_t>(far));
  }
  const auto chunks = static_cast<std::int64_t>((ids.size() - far + kLanes - 1) / kLanes);
  auto chunk = [&](std::int64_t c) {
    const auto first = far + static_cast<std::size_t>(c) * kLanes;
    const int m = static_cast<int>(std::min<std::size_t>(kLanes, ids.size() - first));
    catch_up_chunk(p, ids.data() + first, m, s, dt);
  };
  if (threads > 1 && chunks >= 64 && total >= (std::uint64_t{1} << 24)) {
#pragma omp parallel for schedule(dynamic, 8) num_threads(threads)
    for (std::int64_t c = 0; c < chunks; ++c) chunk(c);
  } else {
    for (std::int64_t c = 0; c < chunks; ++c) chunk(c);
  }
  return total;
}

}  // namespace ssdrag::dem::fast
