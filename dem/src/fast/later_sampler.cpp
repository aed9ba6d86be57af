/// \file later_sampler.cpp
/// \brief Samples finished off the engine's thread (see later_sampler.hpp).
#include "later_sampler.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <numeric>
#include <string>

#include "ssdrag/error.hpp"

namespace ssdrag::dem::fast {

namespace {

double along(const Vec3& v, int axis) { return axis == 0 ? v.x : (axis == 1 ? v.y : v.z); }

}  // namespace

void FreeFlightCopies::resize(std::size_t n) {
  index.resize(n); id.resize(n); material.resize(n); fixed.resize(n); radius_m.resize(n); density_kg_m3.resize(n);
  x.resize(n); y.resize(n); z.resize(n); vx.resize(n); vy.resize(n); vz.resize(n);
  wx.resize(n); wy.resize(n); wz.resize(n); tp.resize(n);
}

LaterSampler::LaterSampler(FreeFlightCopies cr, std::size_t particles, const Vec3& v0, double dt, double margin)
    : particles_(particles), v0_(v0), dt_(dt), margin_(margin) {
  const double av[3] = {std::abs(v0.x), std::abs(v0.y), std::abs(v0.z)};
  axis_ = av[0] > av[1] && av[0] > av[2] ? 0 : (av[1] > av[2] ? 1 : 2);
  const double va = along(v0, axis_);
  const std::size_t n = cr.size();
  std::vector<double> q(n);
  tp_min_ = n > 0 ? cr.tp[0] : 0;
  for (std::size_t k = 0; k < n; ++k) {
    if (cr.index[k] >= particles) throw ssdrag::InvalidArgument("LaterSampler: a cruiser's index is past the particles");
    const double xa = axis_ == 0 ? cr.x[k] : (axis_ == 1 ? cr.y[k] : cr.z[k]);
    q[k] = xa - va * (dt * static_cast<double>(cr.tp[k]));
    tp_min_ = std::min(tp_min_, cr.tp[k]);
    last_step_ = std::max(last_step_, cr.tp[k]);
    r_max_ = std::max(r_max_, cr.radius_m[k]);
    x_max_ = std::max({x_max_, std::abs(cr.x[k]), std::abs(cr.y[k]), std::abs(cr.z[k])});
  }
  std::vector<std::uint32_t> order(n);
  std::iota(order.begin(), order.end(), 0u);
  std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) { return q[a] < q[b]; });
  c_.resize(n);
  q_.resize(n);
  entry_of_.assign(particles, 0xffffffffu);
  for (std::size_t e = 0; e < n; ++e) {
    const std::size_t k = order[e];
    q_[e] = q[k];
    c_.index[e] = cr.index[k]; c_.id[e] = cr.id[k]; c_.material[e] = cr.material[k]; c_.fixed[e] = cr.fixed[k];
    c_.radius_m[e] = cr.radius_m[k]; c_.density_kg_m3[e] = cr.density_kg_m3[k];
    c_.x[e] = cr.x[k]; c_.y[e] = cr.y[k]; c_.z[e] = cr.z[k];
    c_.vx[e] = cr.vx[k]; c_.vy[e] = cr.vy[k]; c_.vz[e] = cr.vz[k];
    c_.wx[e] = cr.wx[k]; c_.wy[e] = cr.wy[k]; c_.wz[e] = cr.wz[k];
    c_.tp[e] = cr.tp[k];
    entry_of_[cr.index[k]] = static_cast<std::uint32_t>(e);
  }
  cross_[0] = axis_ == 0 ? 1 : 0;
  cross_[1] = axis_ == 2 ? 1 : 2;
  for (int t = 0; t < 2; ++t) {
    const int a = cross_[t];
    const double* x = a == 0 ? c_.x.data() : (a == 1 ? c_.y.data() : c_.z.data());
    const double vb = along(v0, a);
    u_[t].resize(n);
    for (std::size_t e = 0; e < n; ++e) u_[t][e] = x[e] - vb * (dt * static_cast<double>(c_.tp[e]));
  }
}

void LaterSampler::near_cruisers(std::uint64_t s, const Vec3& c, double half, const std::vector<std::uint64_t>& lazy) {
  kept_.assign((particles_ + 63) / 64, 0);
  if (q_.empty()) return;
  // Candidates by the free-flight extrapolation x + v dt n: it differs from the additions by rounding only, at
  // most ~n ulp of the largest coordinate per axis (err, with a factor 4 to spare), and the margin on top.
  const auto n_max = static_cast<double>(s - tp_min_);
  const double err = 4.0 * (n_max + 2.0) * std::ldexp(x_max_ + norm(v0_) * dt_ * n_max, -52);
  const double reach = half + r_max_ + 2.0 * margin_ + err;
  const double qc = along(c, axis_) - along(v0_, axis_) * (dt_ * static_cast<double>(s));
  const auto first = std::lower_bound(q_.begin(), q_.end(), qc - reach - err) - q_.begin();
  const auto last = std::upper_bound(q_.begin(), q_.end(), qc + reach + err) - q_.begin();
  // Across the stream by u (the extrapolation of u differs from the extrapolated position by rounding, far
  // below err): an entry further than reach + err from the cube along either axis cannot be in it.
  const auto across = [&](int t) { return along(c, cross_[t]) - along(v0_, cross_[t]) * (dt_ * static_cast<double>(s)); };
  const double u0 = across(0), u1 = across(1), u_reach = reach + err;
  const double *ua = u_[0].data(), *ub = u_[1].data();
  candidates_.clear();
  behind_.clear();
  for (auto e = static_cast<std::size_t>(first); e < static_cast<std::size_t>(last); ++e) {
    if (!(std::max(std::abs(ua[e] - u0), std::abs(ub[e] - u1)) < u_reach)) continue;
    const std::uint32_t i = c_.index[e];
    if (((lazy[i >> 6] >> (i & 63)) & 1u) == 0) continue;  // active, dropped or removed now: not the copy's
    const double t = dt_ * static_cast<double>(s - c_.tp[e]);
    if (cube_distance(c_.x[e] + c_.vx[e] * t, c_.y[e] + c_.vy[e] * t, c_.z[e] + c_.vz[e] * t, c) >= reach) continue;
    candidates_.push_back(static_cast<std::uint32_t>(e));
    if (c_.tp[e] < s) behind_.push_back(static_cast<std::uint32_t>(e));
  }
  advance_free_flight(c_.arrays(), behind_, s, dt_);
  for (const std::uint32_t e : candidates_) {
    if (cube_distance(c_.x[e], c_.y[e], c_.z[e], c) < half + c_.radius_m[e])
      kept_[c_.index[e] >> 6] |= std::uint64_t{1} << (c_.index[e] & 63);
  }
}

void LaterSampler::near_lazy(const NearHandover& h) {
  constexpr std::uint32_t kNone = 0xffffffffu;
  const std::uint64_t s = h.step;
  if (seen_of_.size() != particles_) seen_of_.assign(particles_, kNone);
  const FreeFlightCopies& nw = h.lazy_new;
  for (std::size_t k = 0; k < nw.size(); ++k) {
    std::uint32_t& e = seen_of_[nw.index[k]];
    if (e == kNone) {
      e = static_cast<std::uint32_t>(seen_.size());
      seen_.resize(e + 1);
      ref_tp_.push_back(0);
      seen_.index[e] = nw.index[k]; seen_.id[e] = nw.id[k]; seen_.material[e] = nw.material[k];
      seen_.fixed[e] = nw.fixed[k]; seen_.radius_m[e] = nw.radius_m[k]; seen_.density_kg_m3[e] = nw.density_kg_m3[k];
    }
    seen_.x[e] = nw.x[k]; seen_.y[e] = nw.y[k]; seen_.z[e] = nw.z[k];
    seen_.vx[e] = nw.vx[k]; seen_.vy[e] = nw.vy[k]; seen_.vz[e] = nw.vz[k];
    seen_.wx[e] = nw.wx[k]; seen_.wy[e] = nw.wy[k]; seen_.wz[e] = nw.wz[k];
    seen_.tp[e] = nw.tp[k];
    ref_tp_[e] = nw.tp[k];
  }
  behind_.clear();
  lazy_kept_.clear();
  for (std::size_t k = 0; k < h.lazy_index.size(); ++k) {
    const std::uint32_t e = seen_of_[h.lazy_index[k]];
    if (e == kNone || ref_tp_[e] != h.lazy_tp[k]) {
      throw ssdrag::InvalidArgument("LaterSampler: particle " + std::to_string(h.lazy_index[k]) +
                                    " handed over without its state (a hand-over finished out of order or skipped)");
    }
    lazy_kept_.push_back(e);
    if (seen_.tp[e] < s) behind_.push_back(e);
  }
  advance_free_flight(seen_.arrays(), behind_, s, dt_);
  std::size_t kept = 0;
  for (const std::uint32_t e : lazy_kept_) {
    if (cube_distance(seen_.x[e], seen_.y[e], seen_.z[e], h.centre_m) < h.half_m + seen_.radius_m[e]) lazy_kept_[kept++] = e;
  }
  lazy_kept_.resize(kept);
}

ParticleState LaterSampler::finish(const NearHandover& h) {
  const std::uint64_t s = h.step;
  if (s < last_step_) {
    throw ssdrag::InvalidArgument("LaterSampler: a sample of step " + std::to_string(s) + " after one of step " +
                                  std::to_string(last_step_) + " (samples are finished in the order taken)");
  }
  last_step_ = s;
  near_cruisers(s, h.centre_m, h.half_m, h.lazy_cruisers);
  near_lazy(h);
  // Three ascending lists merged: the active particles, the lazy non-cruisers, the lazy cruisers (bits).
  std::size_t n = h.active_index.size() + lazy_kept_.size();
  for (const std::uint64_t w : kept_) n += static_cast<std::size_t>(std::popcount(w));
  ParticleState m;
  resize_sample(m, n);
  const auto put_copy = [&m](std::size_t k, const FreeFlightCopies& f, std::size_t e) {
    m.id[k] = f.id[e];
    m.material[k] = f.material[e];
    m.diameter_m[k] = 2.0 * f.radius_m[e];
    m.density_kg_m3[k] = f.density_kg_m3[e];
    m.fixed[k] = f.fixed[e];
    m.position_m[k] = {f.x[e], f.y[e], f.z[e]};
    m.velocity_m_s[k] = {f.vx[e], f.vy[e], f.vz[e]};
    m.angular_velocity_rad_s[k] = {f.wx[e], f.wy[e], f.wz[e]};
  };
  constexpr std::uint32_t kEnd = 0xffffffffu;
  std::size_t ia = 0, il = 0, w = 0;
  std::uint64_t bits = kept_.empty() ? 0 : kept_[0];
  const auto next_cruiser = [&]() -> std::uint32_t {
    while (bits == 0) {
      if (++w >= kept_.size()) return kEnd;
      bits = kept_[w];
    }
    return static_cast<std::uint32_t>(64 * w + static_cast<std::size_t>(std::countr_zero(bits)));
  };
  for (std::size_t k = 0; k < n; ++k) {
    const std::uint32_t a = ia < h.active_index.size() ? h.active_index[ia] : kEnd;
    const std::uint32_t l = il < lazy_kept_.size() ? seen_.index[lazy_kept_[il]] : kEnd;
    const std::uint32_t cr = next_cruiser();
    if (a < l && a < cr) {
      const ParticleState& act = h.active;
      m.id[k] = act.id[ia]; m.material[k] = act.material[ia]; m.diameter_m[k] = act.diameter_m[ia];
      m.density_kg_m3[k] = act.density_kg_m3[ia]; m.fixed[k] = act.fixed[ia];
      m.position_m[k] = act.position_m[ia]; m.velocity_m_s[k] = act.velocity_m_s[ia];
      m.angular_velocity_rad_s[k] = act.angular_velocity_rad_s[ia];
      ++ia;
    } else if (l < cr) {
      put_copy(k, seen_, lazy_kept_[il]);
      ++il;
    } else {
      put_copy(k, c_, entry_of_[cr]);
      bits &= bits - 1;
    }
  }
  return m;
}

}  // namespace ssdrag::dem::fast
