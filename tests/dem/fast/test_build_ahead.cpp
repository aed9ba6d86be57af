// The build ahead (dem/src/fast/build_ahead.hpp) shared between its helper thread and the engine's: the same
// pairs, exits and cruiser pairs as the helper finds alone, whichever thread took which chunk; a build at
// another step than planned stops it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <utility>
#include <vector>

#include "build_ahead.hpp"
#include "cruiser_grid_view.hpp"

namespace {

using ssdrag::dem::fast::BuildAhead;
using ssdrag::dem::fast::CruiserGridView;

constexpr double kRadius = 2.5e-4, kSkin = 6.25e-5, kBox = 0.03;

/// Cruisers at random co-moving positions, binned as the engine's regrid does (cells 2 r + skin, CSR in cell
/// order, positions copied per entry).
struct Cruisers {
  std::vector<std::uint32_t> start, items;
  std::vector<double> x, y, z, r;
  CruiserGridView view;

  Cruisers(std::size_t n, std::uint32_t first_id, std::mt19937_64& rng) {
    std::uniform_real_distribution<double> u(0.0, kBox);
    std::vector<double> px(n), py(n), pz(n);
    for (std::size_t k = 0; k < n; ++k) { px[k] = u(rng); py[k] = u(rng); pz[k] = u(rng); }
    view.cell_m = 2.0 * kRadius + kSkin;
    view.inv_cell_m = 1.0 / view.cell_m;
    for (int a = 0; a < 3; ++a) {
      view.lo[a] = 0.0;
      view.dim[a] = static_cast<std::int64_t>(std::floor(kBox * view.inv_cell_m)) + 1;
    }
    const auto cell_of = [&](std::size_t k) {
      const double q[3] = {px[k], py[k], pz[k]};
      std::int64_t c[3];
      for (int a = 0; a < 3; ++a) c[a] = std::min(view.dim[a] - 1, view.cell(q[a], a));
      return static_cast<std::size_t>((c[2] * view.dim[1] + c[1]) * view.dim[0] + c[0]);
    };
    start.assign(static_cast<std::size_t>(view.dim[0] * view.dim[1] * view.dim[2]) + 1, 0);
    for (std::size_t k = 0; k < n; ++k) ++start[cell_of(k) + 1];
    for (std::size_t c = 1; c < start.size(); ++c) start[c] += start[c - 1];
    std::vector<std::uint32_t> cursor(start.begin(), start.end() - 1);
    std::vector<std::size_t> order(n);
    for (std::size_t k = 0; k < n; ++k) order[cursor[cell_of(k)]++] = k;
    for (const std::size_t k : order) {
      items.push_back(first_id + static_cast<std::uint32_t>(k));
      x.push_back(px[k]); y.push_back(py[k]); z.push_back(pz[k]); r.push_back(kRadius);
    }
    view.start = start.data(); view.items = items.data();
    view.x = x.data(); view.y = y.data(); view.z = z.data(); view.r = r.data();
    view.empty = n == 0;
  }
};

std::vector<BuildAhead::Lazy> lazy_particles(std::size_t n, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, kBox), v(-1.0, 1.0), h(0.5 * kSkin, 2.0 * kSkin);
  std::vector<BuildAhead::Lazy> out;
  for (std::uint32_t i = 0; i < n; ++i) {
    BuildAhead::Lazy q;
    q.id = i;
    q.tp = 1000 + rng() % 400;  // the build is at step 2000
    q.x = u(rng); q.y = u(rng); q.z = u(rng);
    q.vx = v(rng); q.vy = v(rng); q.vz = v(rng);
    q.radius_m = (i % 50 == 0) ? 3.0 * kRadius : kRadius;  // a few large ones: not in the small grid
    q.half_skin_m = h(rng);
    out.push_back(q);
  }
  return out;
}

BuildAhead::Plan plan_at(std::uint64_t step) {
  BuildAhead::Plan pl;
  pl.step = step;
  pl.shift_m[2] = -1e-4;
  pl.r_min_m = kRadius;
  pl.skin_m = kSkin;
  pl.margin_m = 1e-9;
  pl.r_cruiser_max_m = kRadius;
  pl.dt_s = 2.5e-7;
  for (int a = 0; a < 3; ++a) { pl.bounds_lo[a] = -0.001; pl.bounds_hi[a] = kBox + 0.001; }
  return pl;
}

struct Found {
  std::vector<std::uint64_t> pairs, exits;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> with_cruisers;
};

Found found(const BuildAhead& b) {
  Found f;
  f.pairs = b.lazy_pairs();
  std::sort(f.pairs.begin(), f.pairs.end());
  for (std::size_t m = 0; m < b.with_cruiser_lazy().size(); ++m)
    f.with_cruisers.emplace_back(b.with_cruiser_lazy()[m], b.with_cruiser_cruiser()[m]);
  std::sort(f.with_cruisers.begin(), f.with_cruisers.end());
  f.exits = b.exit_steps();
  return f;
}

TEST(BuildAhead, SharedWithTheEngineFindsWhatTheHelperFindsAlone) {
  std::mt19937_64 rng(7);
  constexpr std::size_t kLazy = 60000;
  const std::vector<BuildAhead::Lazy> lazy = lazy_particles(kLazy, rng);
  const Cruisers cruisers(20000, kLazy, rng);
  const BuildAhead::Plan plan = plan_at(2000);

  BuildAhead alone(kLazy);
  std::vector<BuildAhead::Lazy> copy = lazy;
  alone.start(plan, copy, cruisers.view);
  alone.wait();
  ASSERT_TRUE(alone.ready_for(plan.step, plan.r_min_m));
  const Found a = found(alone);
  EXPECT_GT(a.pairs.size(), 1000u);  // the case is what it claims: many pairs of both kinds
  EXPECT_GT(a.with_cruisers.size(), 1000u);

  // The engine's thread claims chunks from the moment start() returns; the helper needs a wake-up first, and
  // 60,000 entries are ~1,000 chunks: both threads take some (unless this thread lost its core for the whole
  // ~10 ms of the work in every round -- the results must be the same however the work was shared).
  BuildAhead shared(kLazy);
  std::size_t helped = 0;
  for (int round = 0; round < 3; ++round) {  // the buffers are reused from build to build
    copy = lazy;
    shared.start(plan, copy, cruisers.view);
    shared.help_and_wait(plan.step);
    ASSERT_TRUE(shared.ready_for(plan.step, plan.r_min_m));
    helped += shared.helped();
    const Found b = found(shared);
    EXPECT_EQ(a.pairs, b.pairs) << "round " << round;
    EXPECT_EQ(a.with_cruisers, b.with_cruisers) << "round " << round;
    EXPECT_EQ(a.exits, b.exits) << "round " << round;
  }
  EXPECT_GT(helped, 0u);  // else this did not test the sharing
}

TEST(BuildAhead, ABuildAtAnotherStepStopsItAndUsesNothing) {
  std::mt19937_64 rng(11);
  std::vector<BuildAhead::Lazy> lazy = lazy_particles(20000, rng);
  const Cruisers cruisers(5000, 20000, rng);
  BuildAhead b(20000);
  b.start(plan_at(2000), lazy, cruisers.view);
  b.help_and_wait(1999);  // an epoch ended early: stopped, or dropped if it was done already
  EXPECT_EQ(b.helped(), 0u);
  EXPECT_FALSE(b.ready_for(2000, kRadius));
  EXPECT_FALSE(b.ready_for(1999, kRadius));
  // The next hand-over works as ever.
  std::vector<BuildAhead::Lazy> again = lazy_particles(20000, rng);
  b.start(plan_at(2600), again, cruisers.view);
  b.help_and_wait(2600);
  EXPECT_TRUE(b.ready_for(2600, kRadius));
  EXPECT_FALSE(b.lazy_pairs().empty());
}

}  // namespace
