/// \file relaxed_stream.cpp
/// \brief Dense streams: small random spheres relaxed apart at full size, then shaken (see relaxed_stream.hpp).
#include "dem/case/relaxed_stream.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <string>

#include "placement.hpp"

namespace ssdrag::dem {

namespace {

/// a^(1/3) for a in (0, 1] by Newton's iteration: the same bits everywhere (std::cbrt's last bit is the
/// library's), and d' decides every position of the stream.
double cube_root(double a) {
  double x = 1.0;
  for (int k = 0; k < 60; ++k) x = (2.0 * x + a / (x * x)) / 3.0;
  return x;
}

Vec3 clamped(const Vec3& p, const Vec3& lo, const Vec3& hi) {
  return {std::clamp(p.x, lo.x, hi.x), std::clamp(p.y, lo.y, hi.y), std::clamp(p.z, lo.z, hi.z)};
}

}  // namespace

StreamResult place_relaxed_stream(const StreamBox& box, const std::vector<Obstacle>& obstacles,
                                  std::uint64_t sweeps, RelaxationStats* stats) {
  RelaxationStats st;
  const double d = box.diameter_m, r = 0.5 * d;
  const Vec3 lo{box.lo_m.x + r, box.lo_m.y + r, box.lo_m.z + r};  // where the centres may be
  const Vec3 hi{box.hi_m.x - r, box.hi_m.y - r, box.hi_m.z - r};
  const std::uint64_t n = stream_count(box);

  // 1. Random sequential addition of spheres of d' <= d (fraction 0.25 of them), centres in [lo, hi], kept
  //    the full d / 2 clear of the obstacles (their diameters enlarged by d - d').
  constexpr double kRsaFraction = 0.25;
  const double ds = box.solid_fraction > kRsaFraction ? d * cube_root(kRsaFraction / box.solid_fraction) : d;
  st.rsa_diameter_m = ds;
  StreamBox small = box;
  small.diameter_m = ds;
  const Vec3 grow{r - 0.5 * ds, r - 0.5 * ds, r - 0.5 * ds};
  small.lo_m = box.lo_m + grow;
  small.hi_m = box.hi_m - grow;
  const Vec3 e = small.hi_m - small.lo_m;
  small.solid_fraction = static_cast<double>(n) * (std::numbers::pi / 6.0 * ds * ds * ds) / (e.x * e.y * e.z);
  std::vector<Obstacle> enlarged = obstacles;
  for (Obstacle& o : enlarged) o.diameter_m += d - ds;
  StreamResult res = place_stream(small, enlarged);
  res.requested_count = n;
  st.failure = "the random sequential addition of the smaller spheres gave up (stream.max_attempts)";
  const auto finish = [&](bool complete) {
    res.complete = complete;
    res.achieved_solid_fraction = placement::achieved_fraction(box, res.centres_m.size());
    if (stats != nullptr) *stats = st;
    return res;
  };
  if (!res.complete || res.centres_m.size() != n) return finish(false);
  st.failure.clear();
  std::vector<Vec3>& x = res.centres_m;

  const std::vector<Obstacle> near = placement::obstacles_near(obstacles, lo, hi, d);

  placement::SphereGrid grid(lo, hi, d, x.size());
  for (std::size_t i = 0; i < x.size(); ++i) grid.insert(static_cast<int>(i), x[i]);

  // 2. Relaxation at d: pairs closer than D are pushed apart (D a hair above d, so that a sweep that finds
  //    none closer than d ends it).
  const double d2 = d * d;
  const double D = d * (1.0 + 1.0e-6), D2 = D * D;
  // Given up when the overlaps stop decreasing (a sphere wedged between a face and an explicit particle
  // would otherwise cost the full budget: ~35 ms a sweep at 165,000 spheres).
  constexpr std::uint64_t kMaxRelaxationSweeps = 20000, kStalledSweeps = 500;
  std::uint64_t fewest = std::numeric_limits<std::uint64_t>::max(), fewest_at = 0;
  const auto none_overlap = [&]() {
    for (std::size_t i = 0; i < x.size(); ++i) {
      if (placement::hits_obstacle(x[i], near, d) || grid.overlaps(x[i], static_cast<int>(i), x, d2)) return false;
    }
    return true;
  };
  for (;;) {
    std::uint64_t overlapping = 0;
    for (std::size_t i = 0; i < x.size(); ++i) {
      const int self = static_cast<int>(i);
      Vec3 push{};
      bool touched = false;
      grid.for_near(x[i], [&](int q) {
        if (q == self) return;
        const Vec3 dx = x[i] - x[static_cast<std::size_t>(q)];
        const double r2 = dot(dx, dx);
        if (!(r2 < D2)) return;
        touched = true;
        overlapping += r2 < d2 && q > self ? 1 : 0;  // each pair once
        const double dist = std::sqrt(r2);
        // The whole overlap, applied at once (Gauss-Seidel: an isolated pair is apart after the first of the
        // two turns): fewer sweeps than half of it each (49 against 169 at 0.45 for the paper's 165,012
        // spheres; 75 against 167 at 0.50).
        if (dist > 0.0) push = push + dx * ((D - dist) / dist);
      });
      for (const auto& o : near) {  // out of the obstacles, to a hair beyond their reach (as the pairs)
        const Vec3 q = x[i] + push - o.centre_m;
        const double reach = 0.5 * (o.diameter_m + d), beyond = reach * (1.0 + 1.0e-6);
        const double q2 = dot(q, q);
        if (q2 < beyond * beyond && q2 > 0.0) {
          push = push + q * (beyond / std::sqrt(q2) - 1.0);
          touched = true;
          overlapping += q2 < reach * reach ? 1 : 0;
        }
      }
      if (!touched) continue;
      x[i] = clamped(x[i] + push, lo, hi);
      grid.moved(self, x[i]);
    }
    ++st.relaxation_sweeps;
    // A sweep that found no pair closer than d may still have nudged one below it (by the hair of the pairs
    // between d and D): the end is a pass that moves nothing and finds none.
    if (overlapping == 0 && none_overlap()) break;
    if (overlapping < fewest) {
      fewest = overlapping;
      fewest_at = st.relaxation_sweeps;
    }
    if (st.relaxation_sweeps >= kMaxRelaxationSweeps || st.relaxation_sweeps - fewest_at >= kStalledSweeps) {
      st.failure = "the relaxation stopped making progress after " + std::to_string(st.relaxation_sweeps) +
                   " sweeps (" +
                   (fewest > 0 ? std::to_string(fewest) + " overlapping pairs or obstacle contacts left"
                               : std::string("pairs kept being pushed back within a hair of contact")) +
                   ")";
      return finish(false);
    }
  }

  // 3. Hard-sphere Monte Carlo.
  std::mt19937_64 rng(box.seed + 1);
  double delta = 0.05 * d;
  for (std::uint64_t sweep = 0; sweep < sweeps; ++sweep) {
    std::uint64_t accepted = 0;
    for (std::size_t i = 0; i < x.size(); ++i) {
      const double ux = unit_interval(rng()), uy = unit_interval(rng()), uz = unit_interval(rng());
      const Vec3 p{x[i].x + delta * (2.0 * ux - 1.0), x[i].y + delta * (2.0 * uy - 1.0),
                   x[i].z + delta * (2.0 * uz - 1.0)};
      if (p.x < lo.x || p.x > hi.x || p.y < lo.y || p.y > hi.y || p.z < lo.z || p.z > hi.z) continue;
      const int self = static_cast<int>(i);
      if (grid.overlaps(p, self, x, d2) || placement::hits_obstacle(p, near, d)) continue;
      x[i] = p;
      grid.moved(self, p);
      ++accepted;
    }
    st.proposals += x.size();
    st.accepted += accepted;
    const double rate = x.empty() ? 0.4 : static_cast<double>(accepted) / static_cast<double>(x.size());
    if (rate > 0.5) delta = std::min(0.5 * d, delta * 1.1);  // towards 30-50 % acceptance
    if (rate < 0.3) delta *= 0.9;
  }
  st.final_step_m = delta;

  placement::sort_by_height(x);
  res.attempts += st.proposals;
  return finish(true);
}

}  // namespace ssdrag::dem
