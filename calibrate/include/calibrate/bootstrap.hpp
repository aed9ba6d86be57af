#pragma once
/// \file bootstrap.hpp
/// \brief Moving-block bootstrap over the steady windows, giving parameter spread and bands on omega.
///
/// Each replicate resamples, per run, ceil(w / b) blocks of b consecutive steady windows (start drawn
/// uniformly among the w - b + 1 possible starts) and truncates to w windows. The same resampled window
/// sequence is used for every CV edge of the run, because the edges of one run see the same particles and
/// their windows are correlated. A point's replicate value is omega_i + mean(resampled windows) -
/// mean(all its steady windows): this keeps the file's omega_mean definition (which may be a ratio of means)
/// and moves it by the resampled fluctuation. The sems (weights) are kept. Each replicate is refitted by the
/// local optimiser from the full-data optimum. Block length b defaults to max(1, round(w^(1/3))).
#include <cstddef>
#include <cstdint>
#include <vector>

#include "calibrate/dataset.hpp"
#include "calibrate/fit.hpp"

namespace ssdrag::calibrate {

struct BootstrapOptions {
  std::size_t replicates = 200;   ///< 0 disables the bootstrap
  std::size_t block_length = 0;   ///< windows per block; 0: round(w^(1/3)) per run
  double level = 0.95;            ///< central band level
  std::uint64_t seed = 1;
};

struct BootstrapResult {
  std::vector<std::vector<double>> theta;  ///< one parameter vector per successful replicate
  std::vector<double> covariance;          ///< sample covariance of theta, p x p row-major
  std::vector<double> sigma;               ///< sqrt of its diagonal
  std::size_t failed = 0;                  ///< replicates whose refit did not return a finite chi^2
  std::size_t block_length = 0;            ///< the block length used (the first run's when automatic)
  double level = 0.95;
};

/// Bootstraps `fit` over the dataset's windows. Deterministic for a given seed.
BootstrapResult block_bootstrap(const Dataset& data, const FitResult& fit, const FitOptions& fit_options,
                                const BootstrapOptions& options);

/// Pointwise band of omega at `x`: the (1-level)/2 and (1+level)/2 quantiles over the replicates.
struct Band {
  double lo = 0.0;
  double hi = 0.0;
};
std::vector<Band> omega_band(const FitResult& fit, const BootstrapResult& boot, const std::vector<CorrectionPoint>& x);

/// Delta-method band omega +- z sqrt(g^T C g) (g = d omega / d theta, z the normal quantile of `level`),
/// for a model known only by its parameters and covariance (the `report` command on a model file).
std::vector<Band> omega_band_delta(const CorrectionForm& form, std::span<const double> theta,
                                   std::span<const double> covariance, const std::vector<CorrectionPoint>& x,
                                   double level);

}  // namespace ssdrag::calibrate
