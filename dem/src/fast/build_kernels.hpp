#pragma once
/// \file build_kernels.hpp
/// \brief Loops of the epoch builds over the non-cruisers, over arrays packed once per build (the build's
/// loops gathered each particle's data by index from the setup-order arrays in every pass), written so they
/// vectorise (and compiled for AVX-512 and AVX2 as well, see active_kernels.hpp). Each does exactly the
/// scalar code's operations per element, in the same order (no FMA contraction): the same bits.
#include <cstddef>
#include <cstdint>

namespace ssdrag::dem::fast::kernels {

/// The cruiser grid as the batched queries read it (CruiserGridView's lo, inv_cell_m, dim).
struct QueryGrid {
  double lo[3] = {0, 0, 0};
  double inv_cell_m = 1.0;
  std::int64_t dim[3] = {1, 1, 1};  ///< each below 2^31 (callers check)
};

/// For n queries at (qx, qy, qz) with reach cut [m], the cells CruiserGridView::for_near visits: per axis
/// c0 = max(0, cell(q - cut)), c1 = min(dim - 1, cell(q + cut)) with cell_clamped's expression (dense_grid.hpp),
/// written to c0[3 k + a], c1[3 k + a]; meets[k] = 1 where every axis has c0 <= c1 (the box meets the grid),
/// else 0 (for_near returns at once).
void query_cells(std::size_t n, const double* qx, const double* qy, const double* qz, const double* cut,
                 const QueryGrid& g, std::int32_t* c0, std::int32_t* c1, std::uint8_t* meets);

/// For n particles at (x, y, z) with velocities (vx, vy, vz): t[k], the time in steps until the centre could
/// leave the box [lo, hi] at constant velocity (exit_step_from's quotient and minima), or -1 where it is
/// outside now; exit_step_of_time turns it into exit_step_from's step.
void exit_times(std::size_t n, const double* x, const double* y, const double* z, const double* vx,
                const double* vy, const double* vz, const double lo[3], const double hi[3], double dt_s, double* t);

/// u[k] = |(vx, vy, vz)[k] - v0|, as norm(velocity - v0) computes it.
void speeds_relative(std::size_t n, const double* vx, const double* vy, const double* vz, double v0x, double v0y,
                     double v0z, double* u);

/// The smallest of x[0, n) (std::min's value; +inf for n = 0). Non-NaN values without signed zeros of both
/// signs (radii, half-skins): the minimum does not depend on the order, so it is taken in independent lanes.
double min_value(std::size_t n, const double* x);

/// The build's half-skins: h[k] = h_fixed where fixed[k], else std::clamp(u[k] * dt * target_steps, h_lo,
/// h_hi) (the engine's half_skin_for); returns std::max of h_start and the free particles' h.
double half_skins(std::size_t n, const double* u, const std::uint8_t* fixed, double dt_s, double target_steps,
                  double h_lo, double h_hi, double h_fixed, double h_start, double* h);

/// The epoch deadline's term: over the k with use[k] != 0 and u[k] > 0, the smallest
/// kk = min(max_or_1(floor((h[k] - margin) / (u[k] dt))), 1e15), where max_or_1(k) = k >= 1 ? k : 1 (the
/// engine's steps to the deadline, as a double: its conversion is monotone, so the minimum of the steps is
/// that of kk); +inf where no k counts.
double min_deadline_steps(std::size_t n, const double* h, const double* u, const std::uint8_t* use, double margin_m,
                          double dt_s);

}  // namespace ssdrag::dem::fast::kernels
