#include "calibrate/bootstrap.hpp"

#include <algorithm>
#include <cmath>
#include <random>

namespace ssdrag::calibrate {
namespace {

std::size_t auto_block(std::size_t w) {
  return std::max<std::size_t>(1, static_cast<std::size_t>(std::lround(std::cbrt(static_cast<double>(w)))));
}

/// Uniform integer in [0, n) without the library distribution (reproducible across standard libraries).
std::size_t uniform_index(std::mt19937_64& rng, std::size_t n) {
  return static_cast<std::size_t>((static_cast<double>(rng() >> 11) * 0x1.0p-53) * static_cast<double>(n));
}

double quantile(std::vector<double>& v, double q) {
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const auto i = static_cast<std::size_t>(std::floor(pos));
  const std::size_t j = std::min(i + 1, v.size() - 1);
  const double t = pos - static_cast<double>(i);
  return v[i] * (1.0 - t) + v[j] * t;
}

}  // namespace

BootstrapResult block_bootstrap(const Dataset& data, const FitResult& fit, const FitOptions& fit_options,
                                const BootstrapOptions& options) {
  BootstrapResult out;
  out.level = options.level;
  if (options.replicates == 0) return out;
  const std::size_t p = fit.p;
  // Points of each run, and the run's steady window count.
  std::vector<std::vector<std::size_t>> run_points(data.runs.size());
  for (std::size_t i = 0; i < data.points.size(); ++i) run_points[data.points[i].run].push_back(i);
  std::vector<double> base_mean(data.points.size(), 0.0);
  for (std::size_t i = 0; i < data.points.size(); ++i) {
    const auto& w = data.points[i].window_omega;
    double s = 0.0;
    for (double v : w) s += v;
    base_mean[i] = w.empty() ? 0.0 : s / static_cast<double>(w.size());
  }
  std::vector<Observation> obs = observations_of(data.points);
  std::mt19937_64 rng(options.seed ^ 0x9e3779b97f4a7c15ull);
  std::vector<std::size_t> index;
  out.block_length = 0;
  for (std::size_t rep = 0; rep < options.replicates; ++rep) {
    for (std::size_t r = 0; r < data.runs.size(); ++r) {
      if (run_points[r].empty()) continue;
      const std::size_t w = data.points[run_points[r].front()].window_omega.size();
      if (w == 0) continue;
      const std::size_t b = std::min(w, options.block_length > 0 ? options.block_length : auto_block(w));
      if (out.block_length == 0) out.block_length = b;
      index.clear();
      while (index.size() < w) {
        const std::size_t start = uniform_index(rng, w - b + 1);
        for (std::size_t k = 0; k < b && index.size() < w; ++k) index.push_back(start + k);
      }
      for (std::size_t i : run_points[r]) {
        const auto& win = data.points[i].window_omega;
        double s = 0.0;
        for (std::size_t k : index) s += win[k];
        obs[i].omega = data.points[i].omega + s / static_cast<double>(w) - base_mean[i];
      }
    }
    auto [theta, chi2] = refine(*fit.form, obs, fit_options, fit.theta, fit.lower, fit.upper);
    if (!std::isfinite(chi2) || chi2 >= 1.0e300) {
      ++out.failed;
      continue;
    }
    out.theta.push_back(std::move(theta));
  }
  const std::size_t m = out.theta.size();
  out.covariance.assign(p * p, 0.0);
  out.sigma.assign(p, 0.0);
  if (m >= 2) {
    std::vector<double> mean(p, 0.0);
    for (const auto& t : out.theta) {
      for (std::size_t k = 0; k < p; ++k) mean[k] += t[k] / static_cast<double>(m);
    }
    for (const auto& t : out.theta) {
      for (std::size_t a = 0; a < p; ++a) {
        for (std::size_t b = 0; b < p; ++b) {
          out.covariance[a * p + b] += (t[a] - mean[a]) * (t[b] - mean[b]) / static_cast<double>(m - 1);
        }
      }
    }
    for (std::size_t k = 0; k < p; ++k) out.sigma[k] = std::sqrt(out.covariance[k * p + k]);
  }
  return out;
}

std::vector<Band> omega_band(const FitResult& fit, const BootstrapResult& boot, const std::vector<CorrectionPoint>& x) {
  std::vector<Band> out(x.size());
  if (boot.theta.size() < 2) {
    for (std::size_t i = 0; i < x.size(); ++i) {
      const double w = fit.omega(x[i]);
      out[i] = {w, w};
    }
    return out;
  }
  const double qlo = 0.5 * (1.0 - boot.level), qhi = 0.5 * (1.0 + boot.level);
  std::vector<double> v(boot.theta.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    for (std::size_t r = 0; r < boot.theta.size(); ++r) v[r] = fit.form->value(boot.theta[r], x[i]);
    out[i].lo = quantile(v, qlo);
    out[i].hi = quantile(v, qhi);
  }
  return out;
}

std::vector<Band> omega_band_delta(const CorrectionForm& form, std::span<const double> theta,
                                   std::span<const double> covariance, const std::vector<CorrectionPoint>& x,
                                   double level) {
  // Normal quantile z with erf(z / sqrt 2) = level, by bisection.
  double a = 0.0, b = 10.0;
  for (int it = 0; it < 100; ++it) {
    const double m = 0.5 * (a + b);
    (std::erf(m / std::sqrt(2.0)) < level ? a : b) = m;
  }
  const double z = 0.5 * (a + b);
  const std::size_t p = form.parameter_count();
  std::vector<double> g(p);
  std::vector<Band> out(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double w = form.value_and_gradient(theta, x[i], g);
    double var = 0.0;
    if (covariance.size() == p * p) {
      for (std::size_t r = 0; r < p; ++r) {
        for (std::size_t c = 0; c < p; ++c) var += g[r] * covariance[r * p + c] * g[c];
      }
    }
    const double h = z * std::sqrt(std::max(0.0, var));
    out[i] = {w - h, w + h};
  }
  return out;
}

}  // namespace ssdrag::calibrate
