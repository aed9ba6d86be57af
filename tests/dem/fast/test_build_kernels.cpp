// The epoch build's batched kernels (dem/src/fast/build_kernels.hpp) against the scalar expressions they
// replace, value for value (bit for bit): random values and the edges (outside the grid or the bounds, zero
// and signed-zero velocities, NaN, lengths that are not a multiple of the lanes).
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

#include "build_kernels.hpp"
#include "cruiser_grid_view.hpp"
#include "dem/vec3.hpp"

namespace {

namespace fast = ssdrag::dem::fast;
namespace kernels = ssdrag::dem::fast::kernels;

std::uint64_t bits(double v) { return std::bit_cast<std::uint64_t>(v); }

TEST(BuildKernels, QueryCellsAreForNearsCells) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> pos(-0.2, 1.2), cut(0.0, 0.05);
  kernels::QueryGrid g;
  g.lo[0] = 0.01; g.lo[1] = -0.02; g.lo[2] = 0.0;
  g.inv_cell_m = 1.0 / 0.013;
  g.dim[0] = 77; g.dim[1] = 3; g.dim[2] = 1;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> qx, qy, qz, c;
  for (int k = 0; k < 20003; ++k) {
    qx.push_back(pos(rng)); qy.push_back(pos(rng) * 0.05); qz.push_back(pos(rng) * 0.01); c.push_back(cut(rng));
  }
  for (const double e : {0.01, -0.0, 0.0, 1e300, -1e300, nan, 0.01 + 77 * 0.013, 0.01 + 76.5 * 0.013}) {
    qx.push_back(e); qy.push_back(0.0); qz.push_back(0.0); c.push_back(0.0);
    qx.push_back(0.5); qy.push_back(e); qz.push_back(e); c.push_back(0.001);
  }
  const std::size_t n = qx.size();
  std::vector<std::int32_t> c0(3 * n), c1(3 * n);
  std::vector<std::uint8_t> meets(n);
  kernels::query_cells(n, qx.data(), qy.data(), qz.data(), c.data(), g, c0.data(), c1.data(), meets.data());
  for (std::size_t k = 0; k < n; ++k) {
    const double q[3] = {qx[k], qy[k], qz[k]};
    bool ok = true;
    for (int a = 0; a < 3; ++a) {  // CruiserGridView::for_near's range
      const std::int64_t lo = std::max<std::int64_t>(0, fast::cell_clamped(q[a] - c[k], g.lo[a], g.inv_cell_m, g.dim[a]));
      const std::int64_t hi =
          std::min<std::int64_t>(g.dim[a] - 1, fast::cell_clamped(q[a] + c[k], g.lo[a], g.inv_cell_m, g.dim[a]));
      ok = ok && lo <= hi;
      if (lo <= hi) {
        ASSERT_EQ(c0[3 * k + a], lo) << k << " axis " << a;
        ASSERT_EQ(c1[3 * k + a], hi) << k << " axis " << a;
      }
    }
    ASSERT_EQ(meets[k] != 0, ok) << k;
  }
}

TEST(BuildKernels, ExitTimesGiveExitStepFrom) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> pos(-0.01, 0.11), vel(-1.0, 1.0);
  const double lo[3] = {0.0, -0.02, -0.05}, hi[3] = {0.1, 0.02, 0.05}, dt = 2.5e-7;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> x, y, z, vx, vy, vz;
  for (int k = 0; k < 10007; ++k) {
    x.push_back(pos(rng)); y.push_back(pos(rng) * 0.4 - 0.02); z.push_back(pos(rng) - 0.05);
    vx.push_back(vel(rng)); vy.push_back(vel(rng) * 0.1); vz.push_back(vel(rng) * 0.1);
  }
  for (const double v : {0.0, -0.0, 1e-300, -1e-300, 0.5, -0.5, nan, 1e300}) {
    for (const double xe : {0.0, 0.1, 0.05, -0.0, nan}) {
      x.push_back(xe); y.push_back(0.0); z.push_back(-0.05); vx.push_back(v); vy.push_back(-v); vz.push_back(0.0);
    }
  }
  const std::size_t n = x.size();
  std::vector<double> t(n);
  kernels::exit_times(n, x.data(), y.data(), z.data(), vx.data(), vy.data(), vz.data(), lo, hi, dt, t.data());
  for (const std::uint64_t s : {std::uint64_t{0}, std::uint64_t{123456}}) {
    for (std::size_t k = 0; k < n; ++k) {
      const double xk[3] = {x[k], y[k], z[k]}, vk[3] = {vx[k], vy[k], vz[k]};
      ASSERT_EQ(fast::exit_step_of_time(t[k], s), fast::exit_step_from(xk, vk, s, lo, hi, dt)) << k;
    }
  }
}

TEST(BuildKernels, SpeedsHalfSkinsMinimaAndDeadlineAsScalar) {
  std::mt19937_64 rng(13);
  std::uniform_real_distribution<double> vel(-1.0, 1.0), rad(2.4e-4, 2.6e-4);
  const ssdrag::dem::Vec3 v0{0.5, 0.0, -0.0};
  const double dt = 2.5e-7, skin = 6.25e-5, margin = skin / 128.0, target = 500.0;
  for (const std::size_t n : {std::size_t{0}, std::size_t{1}, std::size_t{7}, std::size_t{8}, std::size_t{9},
                              std::size_t{4099}}) {
    std::vector<double> vx(n), vy(n), vz(n), r(n), u(n), h(n);
    std::vector<std::uint8_t> fixed(n), lazy(n);
    for (std::size_t k = 0; k < n; ++k) {
      const int kind = static_cast<int>(rng() % 8);
      vx[k] = kind == 0 ? v0.x : vel(rng); vy[k] = kind == 0 ? 0.0 : vel(rng) * 0.1; vz[k] = kind == 0 ? -0.0 : vel(rng);
      if (kind == 1) vx[k] = 1e-9 + v0.x;  // far deadline
      if (kind == 2) vx[k] = 5000.0;       // below one step
      r[k] = rad(rng);
      fixed[k] = kind == 3 ? 1 : 0;
      lazy[k] = kind == 4 ? 0 : 1;
    }
    kernels::speeds_relative(n, vx.data(), vy.data(), vz.data(), v0.x, v0.y, v0.z, u.data());
    for (std::size_t k = 0; k < n; ++k) {
      ASSERT_EQ(bits(u[k]), bits(ssdrag::dem::norm(ssdrag::dem::Vec3{vx[k], vy[k], vz[k]} - v0))) << k;
    }
    const double h_max = kernels::half_skins(n, u.data(), fixed.data(), dt, target, 0.5 * skin, 2.0 * skin,
                                             3.5 * skin, 0.5 * skin, h.data());
    double h_ref_max = 0.5 * skin;
    for (std::size_t k = 0; k < n; ++k) {
      const double hk = fixed[k] != 0 ? 3.5 * skin : std::clamp(u[k] * dt * target, 0.5 * skin, 2.0 * skin);
      ASSERT_EQ(bits(h[k]), bits(hk)) << k;
      if (fixed[k] == 0) h_ref_max = std::max(h_ref_max, hk);
    }
    ASSERT_EQ(bits(h_max), bits(h_ref_max));
    double r_min = 1e300;
    for (const double v : r) r_min = std::min(r_min, v);
    ASSERT_EQ(bits(n == 0 ? 1e300 : std::min(1e300, kernels::min_value(n, r.data()))), bits(r_min));
    const std::uint64_t s = 1000;
    std::uint64_t deadline = s + 1000;
    for (std::size_t k = 0; k < n; ++k) {  // the engine's loop before the kernel
      if (lazy[k] == 0 || !(u[k] > 0.0)) continue;
      const double kf = std::floor((h[k] - margin) / (u[k] * dt));
      const std::uint64_t ks = kf >= 1.0 ? static_cast<std::uint64_t>(std::min(kf, 1e15)) : 1;
      deadline = std::min(deadline, s + ks);
    }
    std::uint64_t got = s + 1000;
    const double ks = kernels::min_deadline_steps(n, h.data(), u.data(), lazy.data(), margin, dt);
    if (ks <= 1e15) got = std::min(got, s + static_cast<std::uint64_t>(ks));
    ASSERT_EQ(got, deadline) << n;
  }
}

}  // namespace
