#pragma once
/// \file windows.hpp
/// \brief From the raw series (force on the big particle, CV samples) to per-window fields, Syamlal's
/// prediction, omega (eq. 12), the quasi-steady period and the per-CV summary. Pure computation, no I/O:
/// the on-the-fly Averager and the recomputation from a run file share it.
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "dem/averaging/control_volumes.hpp"
#include "dem/averaging/options.hpp"
#include "dem/vec3.hpp"

namespace ssdrag::dem::averaging {

/// Sums of the force on the big particle over consecutive steps (last_step - steps, last_step].
struct ForceBin {
  std::uint64_t last_step = 0;
  std::uint64_t steps = 0;
  Vec3 sum_force_N{};         ///< sum over the steps of the net contact force on the big particle [N]
  double sum_contacts = 0.0;  ///< sum over the steps of the number of big-small contacts
};

/// What the averaging is computed from.
struct RawSeries {
  std::vector<ForceBin> force;           ///< ascending, contiguous
  std::vector<std::uint64_t> sample_step;  ///< steps of the CV samples, ascending
  std::vector<double> sample_sums;       ///< [samples][CV][sample_fields], see control_volumes.hpp
};

/// Per-window and per-CV results (row-major arrays; w windows, m CVs).
struct Results {
  std::size_t windows = 0, cvs = 0;
  std::uint64_t window_steps = 0;
  std::vector<double> edge_m, edge_rel;        ///< [m]; edge / (d_s + d_b)
  std::vector<double> t_start, t_end;          ///< [w] s
  std::vector<double> force_mean_N;            ///< [w,3] time mean of the force on the big particle
  std::vector<double> contacts_mean;           ///< [w] time-mean number of big-small contacts
  std::vector<std::uint64_t> force_steps;      ///< [w] steps summed (N_t when the series is complete)
  std::vector<std::uint64_t> samples;          ///< [w] CV samples in the window
  std::vector<double> alpha_s, alpha_b;        ///< [w,m] window means of the solids fractions
  std::vector<double> u_s, u_b;                ///< [w,m,3] mass-weighted window means [m/s]
  std::vector<double> F_dem, F_sy;             ///< [w,m,3] on the big phase [N m^-3]
  std::vector<double> omega;                   ///< [w,m] along the mean slip direction; NaN if undefined
  std::vector<std::uint8_t> steady;            ///< [w] 1 in the quasi-steady period
  double alpha_plateau = 0.0;                  ///< plateau alpha_s of the largest CV (steady rule)
  std::vector<double> omega_mean, omega_sem, alpha_s_mean, delta_star;  ///< [m]
  std::vector<std::uint64_t> steady_windows;   ///< [m] steady windows with a finite omega
  std::vector<std::uint64_t> sem_block;        ///< [m] block length (windows) that gave omega_sem
};

/// Computes everything. `edges_m` are the CVs of the samples (size m); Config gives windows, mixture, rules.
/// Windows are (w N_t, (w+1) N_t] in steps, w < floor(total_steps / N_t); a force bin or sample belongs to the
/// window holding its (last) step. Windows without samples get NaN fields; omega is NaN where Syamlal's
/// prediction along the slip is zero.
[[nodiscard]] Results compute(const Config& config, const std::vector<double>& edges_m, const RawSeries& raw);

/// The steady rule of docs/averaging.md on one alpha_s series (the largest CV): plateau = median of the
/// windows with alpha_s >= half the maximum; candidates within tolerance x plateau (and `usable`);
/// the longest run of candidates, `trim` windows dropped at each end. Returns the flags; plateau out.
[[nodiscard]] std::vector<std::uint8_t> detect_steady(std::span<const double> alpha_s, std::span<const std::uint8_t> usable,
                                                      double tolerance, std::uint64_t trim, double& plateau);

/// Standard error of the mean of correlated values by block averaging (Flyvbjerg & Petersen 1989): blocks of
/// 1, 2, 4, ... values while at least `block_min` blocks remain; the largest standard error over those levels.
/// NaN for fewer than 2 values. `block` receives the block length that gave it.
[[nodiscard]] double block_standard_error(std::span<const double> x, std::uint64_t block_min, std::uint64_t& block);

}  // namespace ssdrag::dem::averaging
