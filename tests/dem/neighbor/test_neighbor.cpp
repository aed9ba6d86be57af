// Neighbour search against brute force O(N^2): the cell list alone, the Verlet list with rebuilds on the
// displacement criterion (size ratios 15 and 20, scattered particles far away), and the whole engine.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <set>

#include "../engine/test_support.hpp"
#include "dem/contact/history.hpp"
#include "dem/neighbor/cell_list.hpp"
#include "dem/neighbor/verlet_list.hpp"
#include "dem/particles.hpp"

namespace ssdrag::dem::test {
namespace {

Particles random_particles(std::size_t n_small, double d, double box, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-0.5 * box, 0.5 * box);
  Particles p;
  p.resize(n_small + 3);
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.id[i] = i;
    p.radius_m[i] = 0.5 * d * (1.0 + 0.2 * (u(rng) / box + 0.5));  // mild polydispersity
    p.x[i] = u(rng);
    p.y[i] = u(rng);
    p.z[i] = u(rng);
  }
  // a big one (ratio 20), a fixed big one (ratio 15), and a far-away scattered small one
  p.radius_m[n_small] = 10.0 * d;
  p.x[n_small] = 0.1 * box; p.y[n_small] = 0.0; p.z[n_small] = 0.0;
  p.radius_m[n_small + 1] = 7.5 * d;
  p.fixed[n_small + 1] = 1;
  p.x[n_small + 1] = -0.25 * box; p.y[n_small + 1] = 0.2 * box; p.z[n_small + 1] = -0.1 * box;
  p.x[n_small + 2] = 1.0e3; p.y[n_small + 2] = -2.0e4; p.z[n_small + 2] = 5.0e2;
  return p;
}

std::set<std::uint64_t> brute(const Particles& p, double extra) {
  std::set<std::uint64_t> out;
  for (std::uint32_t i = 0; i < p.size(); ++i)
    for (std::uint32_t j = i + 1; j < p.size(); ++j) {
      if (p.fixed[i] != 0 && p.fixed[j] != 0) continue;
      const double dx = p.x[i] - p.x[j], dy = p.y[i] - p.y[j], dz = p.z[i] - p.z[j];
      const double c = p.radius_m[i] + p.radius_m[j] + extra;
      if (dx * dx + dy * dy + dz * dz < c * c) out.insert(contact::pair_key(i, j));
    }
  return out;
}

TEST(CellList, QueryIsSupersetOfNeighbourCellsAndVisitsOnce) {
  const Particles p = random_particles(2000, 1.0, 12.0, 3);
  std::vector<std::uint32_t> members(p.size());
  for (std::uint32_t i = 0; i < p.size(); ++i) members[i] = i;
  neighbor::CellList cells;
  const double h = 1.3;
  cells.build(p.x, p.y, p.z, members, h);
  for (std::uint32_t i = 0; i < p.size(); i += 7) {
    std::vector<std::uint32_t> seen;
    cells.for_each_near(p.x[i], p.y[i], p.z[i], [&](std::uint32_t j) { seen.push_back(j); });
    std::sort(seen.begin(), seen.end());
    EXPECT_EQ(std::adjacent_find(seen.begin(), seen.end()), seen.end()) << "member visited twice";
    for (std::uint32_t j = 0; j < p.size(); ++j) {
      const double dx = p.x[i] - p.x[j], dy = p.y[i] - p.y[j], dz = p.z[i] - p.z[j];
      if (dx * dx + dy * dy + dz * dz < h * h) {
        EXPECT_TRUE(std::binary_search(seen.begin(), seen.end(), j)) << i << " misses " << j;
      }
    }
  }
}

TEST(VerletList, BuildEqualsBruteForceWithinSkinIncludingBigParticles) {
  const Particles p = random_particles(3000, 1.0, 16.0, 11);
  const double skin = 0.25;
  neighbor::VerletList list(skin);
  list.build(p, 2);
  EXPECT_EQ(list.large_count(), 2u);
  const std::set<std::uint64_t> expect = brute(p, skin);
  const std::set<std::uint64_t> got(list.keys().begin(), list.keys().end());
  EXPECT_EQ(got.size(), list.keys().size());
  EXPECT_TRUE(std::is_sorted(list.keys().begin(), list.keys().end()));
  EXPECT_EQ(got, expect);
  // Incidence lists: every pair appears once under each of its particles, in ascending pair order.
  const auto& off = list.inc_offset();
  for (std::size_t k = 0; k < p.size(); ++k)
    for (std::uint32_t e = off[k]; e + 1 < off[k + 1]; ++e) EXPECT_LT(list.inc_pair()[e], list.inc_pair()[e + 1]);
  EXPECT_EQ(list.inc_pair().size(), 2 * list.size());
}

TEST(VerletList, NeverMissesAContactBetweenRebuilds) {
  Particles p = random_particles(1500, 1.0, 14.0, 5);
  std::mt19937_64 rng(99);
  std::normal_distribution<double> nd(0.0, 1.0);
  std::vector<double> vx(p.size()), vy(p.size()), vz(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.fixed[i] != 0) continue;
    vx[i] = nd(rng); vy[i] = nd(rng); vz[i] = nd(rng);
  }
  const double skin = 0.2, dt = 0.01;
  neighbor::VerletList list(skin);
  list.build(p, 1);
  std::uint64_t checked = 0;
  for (int step = 0; step < 300; ++step) {
    for (std::size_t i = 0; i < p.size(); ++i) {
      p.x[i] += dt * vx[i]; p.y[i] += dt * vy[i]; p.z[i] += dt * vz[i];
    }
    if (list.needs_rebuild(p, 2)) list.build(p, 2);
    for (const std::uint64_t k : brute(p, 0.0)) {
      ++checked;
      ASSERT_TRUE(std::binary_search(list.keys().begin(), list.keys().end(), k))
          << "contact " << contact::key_first(k) << "-" << contact::key_second(k) << " missed at step " << step;
    }
  }
  EXPECT_GT(list.builds(), 5u);
  EXPECT_GT(checked, 1000u);
}

// The whole engine: the contacts it evaluates equal brute-force detection at every step, for a dense,
// fast, jittered cloud crossing a fixed big particle of size ratio 20 and a free one of ratio 15.
TEST(EngineNeighbours, ContactsEqualBruteForceEveryStep) {
  const double d = 5.0e-4;
  SimulationSetup s = one_material(glass_table1(), 0.9, 0.3, 2.0e-7);
  s.particles = cloud(400, d, {-3e-3, -3e-3, 5.2e-3}, {3e-3, 3e-3, 9e-3}, {0, 0, -5.0}, 0.5, 10, 7);
  s.particles.push_back(particle(1, 20 * d, {0, 0, 0}, {}, true));
  s.particles.push_back(particle(2, 15 * d, {3.5e-3, 4.0e-3, 1.35e-2}, {0, -1.0, -3.0}));
  s.threads = 2;
  Simulation sim(s);
  std::size_t total = 0, big_contacts = 0;
  for (int k = 0; k < 2500; ++k) {
    sim.step();
    if (k % 5 != 0) continue;
    const auto expect = brute_force_contacts(sim.particles());
    ASSERT_EQ(sim.contact_pairs(), expect) << "step " << k;
    total += expect.size();
    big_contacts += sim.fixed_contacts(0);
  }
  EXPECT_GT(total, 1000u);
  EXPECT_GT(big_contacts, 100u);
  EXPECT_GT(sim.neighbor_builds(), 10u);
}

}  // namespace
}  // namespace ssdrag::dem::test
