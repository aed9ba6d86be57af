/// \file windows.cpp
/// \brief Window means, Syamlal's prediction, omega, the quasi-steady period and block standard errors.
#include "dem/averaging/windows.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "ssdrag/error.hpp"
#include "ssdrag/syamlal.hpp"

namespace ssdrag::dem::averaging {
namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();

}  // namespace

std::vector<std::uint8_t> detect_steady(std::span<const double> alpha, std::span<const std::uint8_t> usable,
                                        double tolerance, std::uint64_t trim, double& plateau) {
  const std::size_t w = alpha.size();
  std::vector<std::uint8_t> steady(w, 0);
  plateau = nan;
  double amax = 0.0;
  for (const double a : alpha) {
    if (std::isfinite(a)) amax = std::max(amax, a);
  }
  if (!(amax > 0.0)) return steady;
  std::vector<double> high;
  for (const double a : alpha) {
    if (std::isfinite(a) && a >= 0.5 * amax) high.push_back(a);
  }
  std::sort(high.begin(), high.end());
  const std::size_t h = high.size();
  plateau = h % 2 == 1 ? high[h / 2] : 0.5 * (high[h / 2 - 1] + high[h / 2]);
  // Longest run of candidates (the first one on ties).
  std::size_t best_start = 0, best_len = 0;
  for (std::size_t i = 0; i < w;) {
    const auto candidate = [&](std::size_t k) {
      return std::isfinite(alpha[k]) && std::abs(alpha[k] - plateau) <= tolerance * plateau &&
             (usable.empty() || usable[k] != 0);
    };
    if (!candidate(i)) { ++i; continue; }
    std::size_t j = i;
    while (j < w && candidate(j)) ++j;
    if (j - i > best_len) { best_len = j - i; best_start = i; }
    i = j;
  }
  if (best_len <= 2 * trim) return steady;
  for (std::size_t k = best_start + trim; k < best_start + best_len - trim; ++k) steady[k] = 1;
  return steady;
}

double block_standard_error(std::span<const double> x, std::uint64_t block_min, std::uint64_t& block) {
  block = 0;
  const std::size_t n = x.size();
  if (n < 2) return nan;
  double best = -1.0;
  for (std::size_t b = 1; b == 1 || n / b >= block_min; b *= 2) {
    const std::size_t nb = n / b;
    if (nb < 2) break;
    std::vector<double> means(nb, 0.0);
    for (std::size_t k = 0; k < nb; ++k) {
      for (std::size_t i = 0; i < b; ++i) means[k] += x[k * b + i];
      means[k] /= static_cast<double>(b);
    }
    double mean = 0.0;
    for (const double v : means) mean += v;
    mean /= static_cast<double>(nb);
    double ss = 0.0;
    for (const double v : means) ss += (v - mean) * (v - mean);
    const double se = std::sqrt(ss / (static_cast<double>(nb) * static_cast<double>(nb - 1)));
    if (se > best) { best = se; block = b; }
  }
  return best;
}

Results compute(const Config& cfg, const std::vector<double>& edges_m, const RawSeries& raw) {
  const std::size_t m = edges_m.size();
  if (m == 0) throw ssdrag::InvalidArgument("averaging: no control volume");
  if (raw.sample_sums.size() != raw.sample_step.size() * m * sample_fields) {
    throw ssdrag::InvalidArgument("averaging: the CV samples do not match the number of CVs");
  }
  const std::uint64_t nt = cfg.window_steps();
  const std::size_t w = static_cast<std::size_t>(cfg.window_count());
  const double unit = cfg.mixture.d_s_m + cfg.mixture.d_b_m;
  Results r;
  r.windows = w;
  r.cvs = m;
  r.window_steps = nt;
  r.edge_m = edges_m;
  for (const double e : edges_m) r.edge_rel.push_back(e / unit);
  r.delta_star = r.edge_rel;
  r.t_start.resize(w);
  r.t_end.resize(w);
  for (std::size_t k = 0; k < w; ++k) {
    r.t_start[k] = static_cast<double>(k * nt) * cfg.time_step_s;
    r.t_end[k] = static_cast<double>((k + 1) * nt) * cfg.time_step_s;
  }
  const auto window_of = [nt](std::uint64_t step) -> std::size_t {
    return step == 0 ? std::numeric_limits<std::size_t>::max() : static_cast<std::size_t>((step - 1) / nt);
  };

  // Force: time means per window.
  r.force_mean_N.assign(3 * w, 0.0);
  r.contacts_mean.assign(w, 0.0);
  r.force_steps.assign(w, 0);
  for (const ForceBin& b : raw.force) {
    const std::size_t k = window_of(b.last_step);
    if (k >= w) continue;
    r.force_mean_N[3 * k] += b.sum_force_N.x;
    r.force_mean_N[3 * k + 1] += b.sum_force_N.y;
    r.force_mean_N[3 * k + 2] += b.sum_force_N.z;
    r.contacts_mean[k] += b.sum_contacts;
    r.force_steps[k] += b.steps;
  }
  for (std::size_t k = 0; k < w; ++k) {
    const double n = static_cast<double>(r.force_steps[k]);
    for (std::size_t a = 0; a < 3; ++a) r.force_mean_N[3 * k + a] = n > 0 ? r.force_mean_N[3 * k + a] / n : nan;
    r.contacts_mean[k] = n > 0 ? r.contacts_mean[k] / n : nan;
  }

  // CV samples: sums per window.
  std::vector<double> sums(w * m * sample_fields, 0.0);
  r.samples.assign(w, 0);
  for (std::size_t s = 0; s < raw.sample_step.size(); ++s) {
    const std::size_t k = window_of(raw.sample_step[s]);
    if (k >= w) continue;
    ++r.samples[k];
    const double* src = raw.sample_sums.data() + s * m * sample_fields;
    double* dst = sums.data() + k * m * sample_fields;
    for (std::size_t i = 0; i < m * sample_fields; ++i) dst[i] += src[i];
  }

  r.alpha_s.assign(w * m, nan);
  r.alpha_b.assign(w * m, nan);
  r.u_s.assign(3 * w * m, nan);
  r.u_b.assign(3 * w * m, nan);
  r.F_dem.assign(3 * w * m, nan);
  r.F_sy.assign(3 * w * m, nan);
  r.omega.assign(w * m, nan);
  for (std::size_t k = 0; k < w; ++k) {
    for (std::size_t j = 0; j < m; ++j) {
      const std::size_t km = k * m + j;
      const double vol = edges_m[j] * edges_m[j] * edges_m[j];
      // <F_DEM>: eq. (11) with the volume normalisation (default) or also per contact.
      const double denominator = cfg.options.normalization == ForceNormalization::volume ? vol : vol * r.contacts_mean[k];
      for (std::size_t a = 0; a < 3; ++a) {
        r.F_dem[3 * km + a] = denominator > 0.0 ? r.force_mean_N[3 * k + a] / denominator
                                         : (std::isfinite(r.force_mean_N[3 * k + a]) ? 0.0 : nan);
      }
      if (r.samples[k] == 0) continue;
      const double ns = static_cast<double>(r.samples[k]);
      const double* s = sums.data() + km * sample_fields;
      r.alpha_s[km] = s[volume_s] / ns / vol;
      r.alpha_b[km] = s[volume_b] / ns / vol;
      Vec3 us{}, ub{};
      if (s[mass_s] > 0.0) us = Vec3{s[px_s], s[py_s], s[pz_s]} * (1.0 / s[mass_s]);
      if (s[mass_b] > 0.0) ub = Vec3{s[px_b], s[py_b], s[pz_b]} * (1.0 / s[mass_b]);
      r.u_s[3 * km] = us.x; r.u_s[3 * km + 1] = us.y; r.u_s[3 * km + 2] = us.z;
      r.u_b[3 * km] = ub.x; r.u_b[3 * km + 1] = ub.y; r.u_b[3 * km + 2] = ub.z;
      // Syamlal, eq. (10), with this window's means: the force on the small phase is K (u_b - u_s), so the big
      // phase receives K (u_s - u_b).
      const Vec3 slip_dir = us - ub;  // direction in which the small phase pushes the big one
      const double slip = norm(slip_dir);
      const double as = r.alpha_s[km], ab = r.alpha_b[km];
      if (!(as >= 0.0) || !(ab >= 0.0) || !(as + ab < 1.0)) continue;
      const double K = ssdrag::syamlal_coefficient(cfg.mixture, as, ab, slip);
      const Vec3 fsy = slip_dir * K;
      r.F_sy[3 * km] = fsy.x; r.F_sy[3 * km + 1] = fsy.y; r.F_sy[3 * km + 2] = fsy.z;
      // omega (eq. 12) along the mean slip direction.
      const double fsy_along = K * slip;
      if (fsy_along > 0.0 && slip > 0.0) {
        const Vec3 fd{r.F_dem[3 * km], r.F_dem[3 * km + 1], r.F_dem[3 * km + 2]};
        r.omega[km] = dot(fd, slip_dir) / slip / fsy_along;
      }
    }
  }

  // Quasi-steady period from the largest CV's alpha_s; a window is usable if every CV has a finite omega.
  std::vector<double> a_ref(w);
  std::vector<std::uint8_t> usable(w, 1);
  for (std::size_t k = 0; k < w; ++k) {
    a_ref[k] = r.alpha_s[k * m + (m - 1)];
    for (std::size_t j = 0; j < m; ++j) {
      if (!std::isfinite(r.omega[k * m + j])) usable[k] = 0;
    }
  }
  r.steady = detect_steady(a_ref, usable, cfg.options.steady_tolerance, cfg.options.steady_trim, r.alpha_plateau);

  r.omega_mean.assign(m, nan);
  r.omega_sem.assign(m, nan);
  r.alpha_s_mean.assign(m, nan);
  r.steady_windows.assign(m, 0);
  r.sem_block.assign(m, 0);
  for (std::size_t j = 0; j < m; ++j) {
    std::vector<double> om, al;
    for (std::size_t k = 0; k < w; ++k) {
      if (r.steady[k] == 0 || !std::isfinite(r.omega[k * m + j])) continue;
      om.push_back(r.omega[k * m + j]);
      al.push_back(r.alpha_s[k * m + j]);
    }
    r.steady_windows[j] = om.size();
    if (om.empty()) continue;
    double so = 0.0, sa = 0.0;
    for (std::size_t i = 0; i < om.size(); ++i) { so += om[i]; sa += al[i]; }
    r.omega_mean[j] = so / static_cast<double>(om.size());
    r.alpha_s_mean[j] = sa / static_cast<double>(om.size());
    r.omega_sem[j] = block_standard_error(om, cfg.options.block_min, r.sem_block[j]);
  }
  return r;
}

}  // namespace ssdrag::dem::averaging
