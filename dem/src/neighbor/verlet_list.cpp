#include "dem/neighbor/verlet_list.hpp"

#include <algorithm>
#include <cassert>
#include <limits>

#include <omp.h>

#include "dem/contact/history.hpp"
#include "dem/detail/parallel.hpp"

namespace ssdrag::dem::neighbor {

using contact::pair_key;

void VerletList::build(const Particles& p, int threads) {
  const std::size_t n = p.size();
  ++builds_;
  // Size classes: the cells follow the small particles; anything larger than twice the smallest is "large".
  double r_min = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < n; ++i) r_min = std::min(r_min, p.radius_m[i]);
  small_.clear();
  large_.clear();
  double r_small_max = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    if (p.radius_m[i] > 2.0 * r_min) {
      large_.push_back(static_cast<std::uint32_t>(i));
    } else {
      small_.push_back(static_cast<std::uint32_t>(i));
      r_small_max = std::max(r_small_max, p.radius_m[i]);
    }
  }
  const double cell = 2.0 * r_small_max + skin_;
  if (!small_.empty()) cells_.build(p.x, p.y, p.z, small_, cell);

  const int nt = std::max(threads, 1);
  per_thread_.resize(static_cast<std::size_t>(nt));
  for (auto& v : per_thread_) v.clear();
  const std::size_t ns = small_.size();
#pragma omp parallel num_threads(nt) if (detail::go_parallel(nt, ns))
  {
    std::vector<std::uint64_t>& out = per_thread_[static_cast<std::size_t>(omp_get_thread_num())];
#pragma omp for schedule(static)
    for (std::size_t k = 0; k < ns; ++k) {
      const std::uint32_t i = small_[k];
      const double xi = p.x[i], yi = p.y[i], zi = p.z[i], ri = p.radius_m[i];
      const bool fi = p.fixed[i] != 0;
      cells_.for_each_near(xi, yi, zi, [&](std::uint32_t j) {
        if (j <= i) return;
        if (fi && p.fixed[j] != 0) return;
        const double dx = xi - p.x[j], dy = yi - p.y[j], dz = zi - p.z[j];
        const double cut = ri + p.radius_m[j] + skin_;
        if (dx * dx + dy * dy + dz * dz < cut * cut) out.push_back(pair_key(i, j));
      });
    }
  }
  keys_.clear();
  for (const auto& v : per_thread_) keys_.insert(keys_.end(), v.begin(), v.end());

  // Large particles against every other particle (large-large pairs once).
  std::vector<std::uint8_t>& is_large = is_large_;
  is_large.assign(n, 0);
  for (const std::uint32_t l : large_) is_large[l] = 1;
  for (const std::uint32_t l : large_) {
    const double xl = p.x[l], yl = p.y[l], zl = p.z[l], rl = p.radius_m[l];
    const bool fl = p.fixed[l] != 0;
    for (std::uint32_t k = 0; k < n; ++k) {
      if (k == l || (is_large[k] != 0 && k < l)) continue;
      if (fl && p.fixed[k] != 0) continue;
      const double dx = xl - p.x[k], dy = yl - p.y[k], dz = zl - p.z[k];
      const double cut = rl + p.radius_m[k] + skin_;
      if (dx * dx + dy * dy + dz * dz < cut * cut) keys_.push_back(l < k ? pair_key(l, k) : pair_key(k, l));
    }
  }
  std::sort(keys_.begin(), keys_.end());
  assert(std::adjacent_find(keys_.begin(), keys_.end()) == keys_.end());

  first_.resize(keys_.size());
  second_.resize(keys_.size());
  for (std::size_t q = 0; q < keys_.size(); ++q) {
    first_[q] = contact::key_first(keys_[q]);
    second_[q] = contact::key_second(keys_[q]);
  }
  build_incidence(n);
  ref_x_ = p.x;
  ref_y_ = p.y;
  ref_z_ = p.z;
}

void VerletList::build_incidence(std::size_t n) {
  inc_offset_.assign(n + 1, 0);
  for (std::size_t q = 0; q < keys_.size(); ++q) {
    ++inc_offset_[first_[q] + 1];
    ++inc_offset_[second_[q] + 1];
  }
  for (std::size_t k = 0; k < n; ++k) inc_offset_[k + 1] += inc_offset_[k];
  inc_pair_.resize(2 * keys_.size());
  inc_side_.resize(2 * keys_.size());
  std::vector<std::uint32_t> cursor(inc_offset_.begin(), inc_offset_.end() - 1);
  for (std::size_t q = 0; q < keys_.size(); ++q) {  // ascending q: each particle's list is in pair order
    const std::uint32_t a = cursor[first_[q]]++;
    inc_pair_[a] = static_cast<std::uint32_t>(q);
    inc_side_[a] = 0;
    const std::uint32_t b = cursor[second_[q]]++;
    inc_pair_[b] = static_cast<std::uint32_t>(q);
    inc_side_[b] = 1;
  }
}

bool VerletList::needs_rebuild(const Particles& p, int threads) const {
  const std::size_t n = p.size();
  if (ref_x_.size() != n) return true;
  double max2 = 0.0;
#pragma omp parallel for schedule(static) num_threads(std::max(threads, 1)) reduction(max : max2) \
    if (detail::go_parallel(threads, n))
  for (std::size_t i = 0; i < n; ++i) {
    const double dx = p.x[i] - ref_x_[i], dy = p.y[i] - ref_y_[i], dz = p.z[i] - ref_z_[i];
    max2 = std::max(max2, dx * dx + dy * dy + dz * dz);
  }
  const double half = 0.5 * skin_;
  return max2 > half * half;
}

void VerletList::remove_particles(const std::vector<std::uint32_t>& old_to_new,
                                  std::vector<std::uint32_t>& kept_pairs) {
  kept_pairs.clear();
  std::size_t w = 0;
  for (std::size_t q = 0; q < keys_.size(); ++q) {
    const std::uint32_t a = old_to_new[first_[q]], b = old_to_new[second_[q]];
    if (a == Particles::kRemoved || b == Particles::kRemoved) continue;
    kept_pairs.push_back(static_cast<std::uint32_t>(q));
    first_[w] = a;
    second_[w] = b;
    keys_[w] = pair_key(a, b);
    ++w;
  }
  keys_.resize(w);
  first_.resize(w);
  second_.resize(w);
  std::size_t n = 0;
  for (std::size_t i = 0; i < old_to_new.size(); ++i) {
    if (old_to_new[i] == Particles::kRemoved) continue;
    ref_x_[n] = ref_x_[i];
    ref_y_[n] = ref_y_[i];
    ref_z_[n] = ref_z_[i];
    ++n;
  }
  ref_x_.resize(n);
  ref_y_.resize(n);
  ref_z_.resize(n);
  build_incidence(n);
}

}  // namespace ssdrag::dem::neighbor
