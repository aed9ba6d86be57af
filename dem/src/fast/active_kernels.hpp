#pragma once
/// \file active_kernels.hpp
/// \brief The fast path's per-step loops over its active particles and listed pairs, written over raw arrays
/// so they vectorise (and are compiled for AVX-512 and AVX2 as well, picked at run time). Each does exactly
/// the reference engine's operations per element (integrate/velocity_verlet.cpp, contact/geometry.hpp), in
/// the same order, without FMA contraction: the results are the reference's bits on every instruction set.
#include <cstddef>
#include <cstdint>

#include "dem/vec3.hpp"

/// The kernels' instruction-set versions (GCC function multi-versioning: an ifunc picks one at load time).
/// SSDRAG_NO_MULTIVERSION (set by -DSSDRAG_SANITIZE): one baseline version, since the ifunc resolvers run
/// before a sanitizer's runtime is set up and crash an instrumented program at start.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && !defined(SSDRAG_NO_MULTIVERSION)
#define SSDRAG_DEM_CLONES __attribute__((target_clones("avx512f", "avx2", "default")))
#else
#define SSDRAG_DEM_CLONES
#endif

namespace ssdrag::dem::fast::kernels {

/// The active particles' arrays (length n), as stored by FastSimulation.
struct ActiveArrays {
  std::size_t n = 0;
  double *x, *y, *z, *vx, *vy, *vz, *wx, *wy, *wz;
  double *fx, *fy, *fz, *tx, *ty, *tz;
  const double *inv_mass, *inv_inertia;
  const double* free_flag;     ///< 1 for free particles, 0 for fixed ones (the body force's mask)
  const double* cruiser_flag;  ///< 1 for particles that were cruisers at the last build
  const double *refx, *refy, *refz;  ///< positions at the epoch start (or when the particle joined it)
  const double* allow2;              ///< squared co-moving displacement allowed in the epoch [m^2]
  const double *rvx, *rvy, *rvz;     ///< velocity of the reference path (the one at the epoch start)
  const double* dev2;                ///< squared deviation from the reference path allowed [m^2] (or inf)
  /// kick_drift_check's output, ceil(n / kDeviationBlock) entries: 1 where a particle of the block left its
  /// reference path by more than its allowance (so a re-heat visits those blocks only), else 0.
  std::uint8_t* deviated_block = nullptr;
  /// The same blocking: 1 where a free particle of the block is outside the bounds (so a removal visits only
  /// those blocks), else 0.
  std::uint8_t* outside_block = nullptr;
  /// The same blocking: 1 where a cruiser of the block changed velocity (so a promotion visits only those
  /// blocks), else 0.
  std::uint8_t* deflected_block = nullptr;
};

/// Particles per entry of ActiveArrays::deviated_block.
inline constexpr std::size_t kDeviationBlock = 64;

/// What the first half of a step found.
struct FirstHalf {
  bool outside = false;            ///< a free particle is outside the bounds (removal needed)
  bool moved_far = false;          ///< a particle moved more than `allow` in the co-moving frame
  bool cruiser_deflected = false;  ///< a cruiser's velocity is no longer v0
  bool deviated = false;           ///< a particle left its reference path by more than its allowance
  bool too_fast = false;           ///< a deviation grew faster than the cold margin allows in one step
};

struct FirstHalfParams {
  double half_dt_s, dt_s;
  Vec3 g_m_s2;    ///< body acceleration
  Vec3 shift_m;   ///< co-moving displacement since the epoch start

  Vec3 v0_m_s;    ///< the cruisers' velocity
  double tau_s;     ///< time since the epoch start
  double max_step2; ///< squared largest deviation growth per step [m^2]
  Vec3 lo_m, hi_m;  ///< bounds
  /// The previous step's second half kick was not applied (FastSimulation defers it into this pass: one
  /// sweep over the active arrays per step instead of two); the forces are still that step's.
  bool pending_kick = false;
};

/// [The previous step's second half kick, if pending,] the half kick, drift, and the checks of the step
/// (bounds, displacement, deflected cruisers, deviations: bounds, deflections and deviations also per block
/// in a.outside_block, a.deflected_block and a.deviated_block), in one sweep
/// over blocks of kDeviationBlock particles (per block the kicks and drift, then the checks).
FirstHalf kick_drift_check(const ActiveArrays& a, const FirstHalfParams& p);

/// Sets f, t to zero and contacts[k] to 0 for every active particle.
void clear_sums(const ActiveArrays& a, std::uint32_t* contacts);

/// touch[q] = 1 for listed pairs whose spheres overlap (the test of contact::make_geometry, same rounding;
/// contact2[q] = (R_a + R_b)^2 of pair q, computed as it does), 0 otherwise; the indices of the touching pairs
/// are written to touching (ascending), their count returned.
std::size_t touching_pairs(std::size_t np, const std::uint32_t* pa, const std::uint32_t* pb, const double* x,
                           const double* y, const double* z, const double* contact2, std::uint8_t* touch,
                           std::uint32_t* touching);

/// far[k] = 1 where active particle k moved more than its allowance in the co-moving frame (kick_drift_check's
/// displacement test, same rounding), else 0: what a re-reference looks for, over all n.
void moved_far_flags(std::size_t n, const double* x, const double* y, const double* z, const double* refx,
                     const double* refy, const double* refz, const double* allow2, const Vec3& shift_m,
                     std::uint8_t* far);

/// near[m] = 1 where particle m (radius r[m], half-skin h[m]) lies within the list reach of a particle at
/// (xi, yi, zi) with radius ri and half-skin hi: |x_i - x_m| < ri + r[m] + hi + h[m] (a re-reference's pair test,
/// same rounding), else 0.
void within_reach(std::size_t n, double xi, double yi, double zi, double ri, double hi, const double* x,
                  const double* y, const double* z, const double* r, const double* h, std::uint8_t* near);

}  // namespace ssdrag::dem::fast::kernels
