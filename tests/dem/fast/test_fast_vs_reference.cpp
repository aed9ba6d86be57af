// The fast path against the reference engine, from the same initial state: every step's force on the fixed
// particles, their contact counts, the removed count and momentum, the contact set, and the final state agree
// bit for bit (tolerance zero). Why zero is the right tolerance: the fast path does the same floating-point
// operations in the same order on every particle that the reference does (free flight: the same n additions
// x += dt v; contacts: the same kernels, the same per-particle summation order), it only skips work whose
// result is known (zero forces). Any difference, even one ulp, is a bug (e.g. a missed contact).
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <deque>
#include <functional>
#include <map>
#include <random>
#include <set>
#include <string>
#include <tuple>
#include <type_traits>
#include <utility>
#include <vector>

#include "dem/case/build_case.hpp"
#include "dem/case/case_file.hpp"
#include "dem/fast/fast_simulation.hpp"
#include "dem/simulation.hpp"
#include "ssdrag/error.hpp"
#include "test_support.hpp"

namespace ssdrag::dem::test {
namespace {

using fast::FastSimulation;

bool same(const Vec3& a, const Vec3& b) {
  return std::bit_cast<std::uint64_t>(a.x) == std::bit_cast<std::uint64_t>(b.x) &&
         std::bit_cast<std::uint64_t>(a.y) == std::bit_cast<std::uint64_t>(b.y) &&
         std::bit_cast<std::uint64_t>(a.z) == std::bit_cast<std::uint64_t>(b.z);
}

void expect_same_state(const ParticleState& a, const ParticleState& b) {
  ASSERT_EQ(a.id, b.id);
  for (std::size_t i = 0; i < a.id.size(); ++i) {
    ASSERT_TRUE(same(a.position_m[i], b.position_m[i])) << "id " << a.id[i];
    ASSERT_TRUE(same(a.velocity_m_s[i], b.velocity_m_s[i])) << "id " << a.id[i];
    ASSERT_TRUE(same(a.angular_velocity_rad_s[i], b.angular_velocity_rad_s[i])) << "id " << a.id[i];
  }
}

/// Runs both engines for `steps`, comparing every step; the contact sets every `pairs_every` steps, also
/// against a brute-force search on the fast path's positions. Returns the number of contact-steps seen.
std::uint64_t compare(const SimulationSetup& s, std::uint64_t steps, std::uint64_t pairs_every,
                      std::uint64_t state_every = 0) {
  Simulation ref(s);
  FastSimulation fst(s);
  std::uint64_t contacts = 0;
  for (std::uint64_t k = 0; k <= steps; ++k) {
    if (k > 0) { ref.step(); fst.step(); }
    EXPECT_EQ(ref.fixed_count(), fst.fixed_count());
    for (std::size_t f = 0; f < ref.fixed_count(); ++f) {
      EXPECT_TRUE(same(ref.fixed_force_N(f), fst.fixed_force_N(f))) << "step " << k;
      EXPECT_EQ(ref.fixed_contacts(f), fst.fixed_contacts(f)) << "step " << k;
    }
    EXPECT_EQ(ref.removed_count(), fst.removed_count()) << "step " << k;
    EXPECT_TRUE(same(ref.removed_momentum_kg_m_s(), fst.removed_momentum_kg_m_s())) << "step " << k;
    EXPECT_EQ(ref.particle_count(), fst.particle_count());
    if (pairs_every > 0 && k % pairs_every == 0) {
      const auto cp = fst.contact_pairs();
      EXPECT_EQ(ref.contact_pairs(), cp) << "step " << k;
      EXPECT_EQ(brute_force_contacts(fst.particles()), cp) << "step " << k;
      contacts += cp.size();
    }
    if (state_every > 0 && k % state_every == 0) expect_same_state(ref.particles(), fst.particles());
    if (::testing::Test::HasFailure()) return contacts;
  }
  expect_same_state(ref.particles(), fst.particles());
  return contacts;
}

SimulationSetup small_case() {
  const CaseSpec c = load_case(std::string(SSDRAG_TEST_SOURCE_DIR) + "/data/cases/small_db5.toml");
  return build_case(c, 1).setup;
}

TEST(FastPath, SmallStreamCaseBitIdenticalEveryStep) {
  const SimulationSetup s = small_case();
  Simulation ref(s);
  FastSimulation fst(s);
  double sum_ref = 0.0, sum_fast = 0.0;
  std::uint64_t contact_steps = 0;
  const std::uint64_t steps = 8000;
  for (std::uint64_t k = 1; k <= steps; ++k) {
    ref.step();
    fst.step();
    ASSERT_TRUE(same(ref.fixed_force_N(0), fst.fixed_force_N(0))) << "step " << k;
    ASSERT_EQ(ref.fixed_contacts(0), fst.fixed_contacts(0)) << "step " << k;
    ASSERT_EQ(ref.removed_count(), fst.removed_count()) << "step " << k;
    sum_ref += ref.fixed_force_N(0).z;
    sum_fast += fst.fixed_force_N(0).z;
    contact_steps += ref.fixed_contacts(0);
  }
  EXPECT_GT(contact_steps, 200u);  // the stream did hit the big sphere
  EXPECT_EQ(sum_ref, sum_fast);     // the mean force, therefore, too
  expect_same_state(ref.particles(), fst.particles());
  EXPECT_TRUE(same(ref.removed_momentum_kg_m_s(), fst.removed_momentum_kg_m_s()));
}

/// A stream block at v0 with a big fixed sphere in the way, some particles flying against the stream.
SimulationSetup stress(std::size_t n, double speed, double fraction_spacing, std::size_t rebels, unsigned seed,
                       double jitter) {
  const double ds = 5e-4, db = 5 * ds;
  SimulationSetup s = one_material(glass_table1(), 0.95, 0.15, 2.5e-7);
  const double a = fraction_spacing * ds;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const auto side = static_cast<std::size_t>(std::ceil(std::cbrt(static_cast<double>(n))));
  std::uint64_t id = 10;
  s.particles.push_back(particle(1, db, {0.0, 0.0, 0.0}, {}, true));
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t ix = k % side, iy = (k / side) % side, iz = k / (side * side);
    const Vec3 x{(static_cast<double>(ix) - 0.5 * static_cast<double>(side)) * a + 0.1 * a * u(rng),
                 (static_cast<double>(iy) - 0.5 * static_cast<double>(side)) * a + 0.1 * a * u(rng),
                 0.5 * db + 0.6 * ds + static_cast<double>(iz) * a + 0.1 * a * u(rng)};
    Vec3 v{0.0, 0.0, -speed};
    if (jitter > 0.0) v = v + Vec3{jitter * u(rng), jitter * u(rng), jitter * u(rng)};
    s.particles.push_back(particle(id++, ds, x, v));
  }
  // Rebels: below the big sphere's equator, off axis, flying up into the block.
  for (std::size_t k = 0; k < rebels; ++k) {
    const Vec3 x{0.6 * db * u(rng), 0.6 * db * u(rng), -0.6 * db - 2.0 * ds * static_cast<double>(k)};
    if (std::hypot(x.x, x.y) < 0.5 * db + ds) continue;
    s.particles.push_back(particle(id++, ds, x, {0.2 * u(rng), 0.2 * u(rng), 2.0 * speed}));
  }
  s.bounds.lo = {-0.02, -0.02, -0.004};
  s.bounds.hi = {0.02, 0.02, 0.02};
  return s;
}

TEST(FastPath, DenseStreamHittingTheBigSphere) {
  // Spacing 1.1 d (solid fraction ~0.39): cruisers near-touch each other everywhere.
  const auto contacts = compare(stress(343, 0.5, 1.1, 0, 3, 0.0), 6000, 50);
  EXPECT_GT(contacts, 100u);
  // The comparison above went through every kind of build: full epochs, partial ones (deflected cruisers).
  FastSimulation fst(stress(343, 0.5, 1.1, 0, 3, 0.0));
  fst.advance(6000);
  EXPECT_GT(fst.stats().epochs, 2u);
  EXPECT_GT(fst.stats().promotions, 2u);
  EXPECT_GT(fst.stats().rereferences, 0u);  // non-cruisers that moved their h re-referenced mid-epoch
  EXPECT_GT(fst.stats().reheats, 0u);       // cold pairs made hot
  EXPECT_GT(fst.stats().pair_wakes, 150u);  // approaching pairs made hot mid-epoch (waking cold pairs)
}

TEST(FastPath, HighSpeedStreamWithRebelsReHittingIt) {
  const auto contacts = compare(stress(216, 5.0, 1.5, 12, 5, 0.0), 3000, 25, 500);
  EXPECT_GT(contacts, 20u);
  // ... through promotions, re-heated cold pairs and mid-epoch re-references alike.
  FastSimulation fst(stress(216, 5.0, 1.5, 12, 5, 0.0));
  fst.advance(3000);
  EXPECT_GT(fst.stats().promotions, 10u);
  EXPECT_GT(fst.stats().reheats, 10u);
  EXPECT_GT(fst.stats().rereferences, 10u);
  EXPECT_GT(fst.stats().pair_wakes, 100u);
}

TEST(FastPath, RandomVelocitiesNoCruisers) {
  const auto contacts = compare(stress(125, 2.0, 1.3, 6, 7, 0.5), 3000, 25, 500);
  EXPECT_GT(contacts, 10u);
  FastSimulation fst(stress(125, 2.0, 1.3, 6, 7, 0.5));
  fst.advance(3000);
  EXPECT_GT(fst.stats().reheats, 10u);  // every particle has its own velocity: many cold pairs, re-heated
  EXPECT_GT(fst.stats().pair_wakes, 80u);
}

TEST(FastPath, StreamLeavesTheBoundsAtTheReferencesSteps) {
  // The fast stream with rebels, in tight bounds: the block of cruisers leaves through the bottom and the
  // scattered particles through the sides. A lazy particle is made active only a few steps before its exit
  // estimate (cruisers from the regrid's exit order, non-cruisers from each build's queue), so that the step's
  // bounds check removes it when the reference does: the removed count and momentum are compared every step.
  SimulationSetup s = stress(216, 5.0, 1.5, 12, 5, 0.0);
  s.bounds.lo = {-0.0026, -0.0026, -0.0025};
  s.bounds.hi = {0.0026, 0.0026, 0.006};
  compare(s, 7000, 250, 1000);
  FastSimulation fst(s);
  fst.advance(7000);
  EXPECT_GT(fst.removed_count(), 180u);          // most of the stream left the bounds
  EXPECT_GT(fst.stats().exit_activations, 50u);  // made active mid-epoch to leave
  // On two threads the lazy non-cruisers' exit estimates come from the build ahead (build_ahead.hpp).
  s.threads = 2;
  compare(s, 7000, 250, 1000);
}

TEST(FastPath, EpochEndsAtItsDeadlineEvenWhileParticlesLeaveEveryStep) {
  // J, a lazy non-cruiser 1 m/s faster than the stream, ends the first epoch by its deadline (it may not move
  // more than its half-skin, 2 skins, in the co-moving frame: ~500 steps), and only the build then lists it with
  // K, a cruiser 160 um ahead of it (unlisted at the start: further than h_J + h_K); they touch at step ~640. A
  // layer of 330 cruisers leaves through the bottom of the bounds one or two per step from step ~380 to ~680:
  // the deadline step has a removal, and so has every step after it until after J meets K. A removal step must
  // still end the epoch at its deadline, or the J-K contact is missed.
  SimulationSetup s = one_material(glass_table1(), 0.95, 0.15, 2.5e-7);
  const double d = 5e-4, dt = 2.5e-7;
  const Vec3 v0{0.0, 0.0, -0.5};
  s.particles.push_back(particle(1, 5 * d, {-0.009, 0.0, 0.009}, {}, true));  // far from everything
  s.bounds.lo = {-0.012, -0.012, -0.002};
  s.bounds.hi = {0.012, 0.012, 0.012};
  std::uint64_t id = 10;
  for (int k = 0; k < 330; ++k) {  // exits at step ~380 + 0.9 k (the centre crosses lo.z)
    const double z = s.bounds.lo.z + (380.0 + 0.9 * k) * 0.5 * dt;
    s.particles.push_back(particle(id++, d, {-0.0055 + 1.1 * d * (k % 19), -0.0055 + 1.1 * d * (k / 19), z}, v0));
  }
  const Vec3 k_at{0.0, 0.0, 0.005};
  s.particles.push_back(particle(2, d, k_at, v0));                                               // K
  s.particles.push_back(particle(3, d, k_at - Vec3{d + 160e-6, 0.0, 0.0}, v0 + Vec3{1.0, 0.0, 0.0}));  // J
  compare(s, 800, 1, 200);
  Simulation ref(s);  // the case is what it claims: J and K touch, after the first deadline, while removals go on
  std::uint64_t first_touch = 0, removed_then = 0, removed_before = 0;
  for (std::uint64_t k = 1; k <= 800 && first_touch == 0; ++k) {
    removed_before = ref.removed_count();
    ref.step();
    for (const auto& [a, b] : ref.contact_pairs()) {
      if (a == 2 && b == 3) { first_touch = k; removed_then = ref.removed_count(); }
    }
  }
  EXPECT_GT(first_touch, 550u);
  EXPECT_LT(first_touch, 700u);
  EXPECT_GT(removed_then, removed_before);  // a particle left at that very step too
  FastSimulation fst(s);
  fst.advance(450);
  const auto listed = fst.listed_pairs();
  const auto is_jk = [](const fast::ListedPair& q) { return q.id_a == 2 && q.id_b == 3; };
  EXPECT_TRUE(std::none_of(listed.begin(), listed.end(), is_jk))
      << "J-K must be unlisted in the first epoch (else this does not test the deadline)";
}

TEST(FastPath, TouchingAtStartAndNearTouchingCruisers) {
  SimulationSetup s = one_material(glass_table1(), 0.95, 0.15, 2.5e-7);
  const double d = 5e-4;
  s.particles.push_back(particle(1, 5 * d, {0, 0, 0}, {}, true));
  // overlapping pair, a pair 1e-12 m apart, a pair exactly touching, all at the stream velocity
  const Vec3 v{0.0, 0.0, -1.0};
  s.particles.push_back(particle(2, d, {0.0, 0.0, 2.0 * d + 1e-4}, v));
  s.particles.push_back(particle(3, d, {0.0, d * 0.999, 2.0 * d + 1e-4}, v));
  s.particles.push_back(particle(4, d, {3 * d, 0.0, 2.0 * d}, v));
  s.particles.push_back(particle(5, d, {3 * d, 0.0, 3.0 * d + 1e-12}, v));
  s.particles.push_back(particle(6, d, {-3 * d, 0.0, 2.0 * d}, v));
  s.particles.push_back(particle(7, d, {-3 * d + d, 0.0, 2.0 * d}, v));
  for (int k = 0; k < 30; ++k)
    s.particles.push_back(particle(10 + static_cast<std::uint64_t>(k), d,
                                   {0.3 * d * (k % 5), 2.5 * d * (k / 5 - 2.5), 4.0 * d + 1.3 * d * (k % 3)}, v));
  s.bounds.lo = {-0.01, -0.01, -0.003};
  s.bounds.hi = {0.01, 0.01, 0.01};
  // (some of the 30 overlap each other by construction: also exact)
  compare(s, 4000, 10, 200);
}

TEST(FastPath, ResumeFromStateContinuesBitIdentical) {
  const SimulationSetup s = stress(216, 1.0, 1.4, 8, 11, 0.0);
  Simulation ref(s);
  FastSimulation fst(s);
  for (int k = 0; k < 1500; ++k) { ref.step(); fst.step(); }
  const EngineState es = fst.state();
  const EngineState er = ref.state();
  ASSERT_EQ(es.history.size(), er.history.size());
  FastSimulation resumed(s, es);
  FastSimulation from_ref(s, er);
  for (int k = 0; k < 1500; ++k) {
    ref.step();
    resumed.step();
    from_ref.step();
    ASSERT_TRUE(same(ref.fixed_force_N(0), resumed.fixed_force_N(0))) << k;
    ASSERT_TRUE(same(ref.fixed_force_N(0), from_ref.fixed_force_N(0))) << k;
  }
  expect_same_state(ref.particles(), resumed.particles());
}

TEST(FastPath, TwoThreadsSameAsOne) {
  SimulationSetup s = stress(343, 0.5, 1.2, 6, 13, 0.0);
  FastSimulation one(s);
  s.threads = 2;
  FastSimulation two(s);
  for (int k = 0; k < 2000; ++k) {
    one.step();
    two.step();
    ASSERT_TRUE(same(one.fixed_force_N(0), two.fixed_force_N(0))) << k;
  }
  expect_same_state(one.particles(), two.particles());
}

/// Steps a one-thread and a two-thread engine side by side and requires the same list of pairs at every step;
/// returns the two-thread engine's counters.
fast::FastStats same_lists_on_two_threads(SimulationSetup s, int steps) {
  FastSimulation one(s);
  s.threads = 2;
  FastSimulation two(s);
  const auto key = [](const fast::ListedPair& q) { return std::tuple(q.id_a, q.id_b, q.hot); };
  for (int k = 1; k <= steps; ++k) {
    one.step();
    two.step();
    EXPECT_TRUE(same(one.fixed_force_N(0), two.fixed_force_N(0))) << k;
    const auto a = one.listed_pairs(), b = two.listed_pairs();
    EXPECT_EQ(a.size(), b.size()) << "step " << k;
    if (a.size() != b.size()) return two.stats();
    for (std::size_t q = 0; q < a.size(); ++q) {
      EXPECT_EQ(key(a[q]), key(b[q])) << "step " << k << " pair " << q;
      EXPECT_TRUE(same(a[q].position_a_m, b[q].position_a_m) && same(a[q].position_b_m, b[q].position_b_m));
      if (key(a[q]) != key(b[q])) return two.stats();
    }
    if (k % 37 == 0) expect_same_state(one.particles_near({0.0, 0.0, 0.0}, 2e-3), two.particles_near({0.0, 0.0, 0.0}, 2e-3));
    if (k % 500 == 0) expect_same_state(one.particles(), two.particles());
  }
  expect_same_state(one.particles(), two.particles());
  EXPECT_EQ(one.stats().epochs, two.stats().epochs);
  EXPECT_EQ(one.stats().builds_ahead, 0u);
  return two.stats();
}

TEST(FastPath, BuildsFoundAheadListTheSamePairsAsOneThread) {
  // With two threads each epoch build takes the lazy non-cruisers' pairs (among themselves and with the
  // cruisers) and exit checks found ahead on the second thread (dem/src/fast/build_ahead.hpp). The list must be
  // the one-thread build's, pair for pair, at every step, also when lazy particles handed over are caught up
  // in between (every 37 steps a sample near the big sphere catches up the lazy ones there; every 500 a full
  // export), activated (rebels hitting the stream), or the build comes before the planned step (a fast stream:
  // epochs ended early, whose work found ahead must not be used), and lazy ones leave the bounds (found ahead).
  const fast::FastStats slow = same_lists_on_two_threads(stress(512, 0.5, 1.2, 12, 29, 0.0), 12000);
  EXPECT_GT(slow.builds_ahead, slow.epochs / 2);  // all but the first here
  EXPECT_GT(slow.pairs_ahead, 500u);
  const fast::FastStats fast_stream = same_lists_on_two_threads(stress(216, 5.0, 1.5, 12, 5, 0.0), 6000);
  EXPECT_GT(fast_stream.builds_ahead, 10u);
  EXPECT_GT(fast_stream.epochs - fast_stream.builds_ahead, 2u);  // builds at other steps than planned
}

TEST(FastPath, TwoThreadsLargeActiveSetMatchesReference) {
  // ~1700 particles with random velocities: all active, > 4096 pairs, on two threads (the fast engine steps on
  // the calling thread whatever the count, the reference threads its loops of >= 2048 items; both must agree).
  SimulationSetup s = stress(1728, 2.0, 1.2, 0, 19, 1.0);
  s.threads = 2;
  compare(s, 300, 100);
}

/// Steps the reference and the fast engine side by side; at every step every listed pair of the fast one holds
/// the reference's spring if the pair touches (the reference's contact history) and exactly +0 otherwise (the
/// reference zeroes a spring while its pair is apart; the fast engine zeroes only the pairs that touched at the
/// last evaluation, tracked through merges, removals and builds). Returns the steps with a listed pair that
/// touched at the last step and no longer does.
std::size_t springs_as_the_reference(const SimulationSetup& s, int steps) {
  Simulation ref(s);
  FastSimulation fst(s);
  std::size_t ended = 0;
  std::set<std::pair<std::uint64_t, std::uint64_t>> touched_before;
  for (int k = 1; k <= steps; ++k) {
    ref.step();
    fst.step();
    std::map<std::pair<std::uint64_t, std::uint64_t>, Vec3> history;
    for (const ContactHistoryEntry& h : ref.state().history) history[{h.id_a, h.id_b}] = h.spring_m;
    bool any_ended = false;
    for (const fast::ListedPair& q : fst.listed_pairs()) {
      const std::pair<std::uint64_t, std::uint64_t> ab{std::min(q.id_a, q.id_b), std::max(q.id_a, q.id_b)};
      const auto it = history.find(ab);
      if (it == history.end()) {
        any_ended = any_ended || touched_before.count(ab) != 0;
        const auto plus_zero_1 = [](double c) { return c == 0.0 && !std::signbit(c); };
        const bool plus_zero = plus_zero_1(q.spring_m.x) && plus_zero_1(q.spring_m.y) && plus_zero_1(q.spring_m.z);
        EXPECT_TRUE(plus_zero) << "step " << k << ": pair " << ab.first << "-" << ab.second << " apart with a spring";
        if (!plus_zero) return ended;
      } else {
        EXPECT_TRUE(q.hot) << "step " << k << ": pair " << ab.first << "-" << ab.second << " touches while cold";
        EXPECT_TRUE(same(q.spring_m, it->second)) << "step " << k << ": pair " << ab.first << "-" << ab.second;
      }
    }
    ended += any_ended ? 1 : 0;
    touched_before.clear();
    for (const auto& [ab, spring] : history) touched_before.insert(ab);
  }
  return ended;
}

TEST(FastPath, SpringsAreZeroWhileApartAsInTheReference) {
  // A dense stream (builds, promotions, re-references, wakes) and a fast one with rebels.
  EXPECT_GT(springs_as_the_reference(stress(343, 0.5, 1.1, 0, 3, 0.0), 3000), 20u);
  EXPECT_GT(springs_as_the_reference(stress(216, 5.0, 1.5, 12, 5, 0.0), 3000), 20u);
  // A dense cloud with random velocities cut by the bounds: particles with listed pairs leave every few steps
  // while pairs further down the list touch and part (removals drop pairs from the middle of the list).
  SimulationSetup cloud = stress(729, 0.0, 1.05, 0, 7, 1.0);
  cloud.bounds.lo = {-2.0e-3, -2.0e-3, 1.6e-3};
  cloud.bounds.hi = {2.0e-3, 2.0e-3, 6.2e-3};
  EXPECT_GT(springs_as_the_reference(cloud, 3000), 20u);
}

/// 27 small spheres (diameter d, ids 10-36) in a 3 x 3 x 3 block at x = 4 mm moving with (0, 0, -0.5) m/s:
/// the most common velocity of a small hand-made case, so v0, and far from what the case is about.
void add_far_stream(SimulationSetup& s, double d) {
  for (int k = 0; k < 27; ++k)
    s.particles.push_back(particle(10 + static_cast<std::uint64_t>(k), d,
                                   {0.004 + 1.5 * d * (k % 3), 1.5 * d * ((k / 3) % 3), 1.5 * d * (k / 9)},
                                   {0.0, 0.0, -0.5}));
}

TEST(FastPath, ColdPairIsReheatedWhenAHitPushesOneIntoTheOther) {
  // A and B fly side by side 20 um apart (a listed pair that stays apart at constant velocity: cold, both
  // lazy); C catches up with A from the side and pushes it into B. The fast path must make A-B hot before A
  // reaches B (re-heat), or the A-B contact would be missed. A stream of cruisers far away sets v0.
  SimulationSetup s = one_material(glass_table1(), 0.95, 0.15, 2.5e-7);
  const double d = 5e-4;
  s.particles.push_back(particle(1, 5 * d, {0.0, 0.0, -0.004}, {}, true));
  const Vec3 v{0.0, 0.02, -0.5};
  s.particles.push_back(particle(2, d, {0.0, 0.0, 0.0}, v));                                // A
  s.particles.push_back(particle(3, d, {d + 20e-6, 0.0, 0.0}, v));                          // B
  s.particles.push_back(particle(4, d, {-d - 30e-6, 0.0, 0.0}, v + Vec3{1.0, 0.0, 0.0}));   // C
  add_far_stream(s, d);  // cruisers far away: the stream that sets v0
  s.bounds.lo = {-0.01, -0.01, -0.01};
  s.bounds.hi = {0.01, 0.01, 0.01};
  const auto contacts = compare(s, 2000, 1, 100);
  EXPECT_GE(contacts, 2u);  // C-A, then A-B
  FastSimulation fst(s);
  fst.advance(2000);
  EXPECT_GE(fst.stats().reheats, 1u);
}

TEST(FastPath, ColdPairPushedTogetherFromBothSides) {
  // A and B fly side by side 0.8 um apart: further than 2 d + M (0.73 um: fast_simulation.cpp's
  // kDeviationInSkins, kColdMarginInSkins), so a cold pair, both lazy. C and D hit them from outside at the same
  // time and push them into each other: each may deviate at most d (0.12 um, plus one step's growth) before the
  // re-heat makes A-B hot; with four times that allowance the A-B contact would begin before the pair is
  // evaluated.
  SimulationSetup s = one_material(glass_table1(), 0.95, 0.15, 2.5e-7);
  const double d = 5e-4, half_gap = 0.4e-6;
  s.particles.push_back(particle(1, 5 * d, {0.0, 0.0, -0.004}, {}, true));
  const Vec3 v{0.0, 0.02, -0.5};
  s.particles.push_back(particle(2, d, {-0.5 * d - half_gap, 0.0, 0.0}, v));                          // A
  s.particles.push_back(particle(3, d, {0.5 * d + half_gap, 0.0, 0.0}, v));                           // B
  s.particles.push_back(particle(4, d, {-1.5 * d - half_gap - 30e-6, 0.0, 0.0}, v + Vec3{1.0, 0.0, 0.0}));  // C
  s.particles.push_back(particle(5, d, {1.5 * d + half_gap + 30e-6, 0.0, 0.0}, v - Vec3{1.0, 0.0, 0.0}));   // D
  add_far_stream(s, d);  // cruisers far away: the stream that sets v0
  s.bounds.lo = {-0.01, -0.01, -0.01};
  s.bounds.hi = {0.01, 0.01, 0.01};
  compare(s, 1500, 1, 100);
  Simulation ref(s);  // the case is what it claims: A and B do touch
  bool ab_touched = false;
  for (int k = 0; k < 1500 && !ab_touched; ++k) {
    ref.step();
    for (const auto& [a, b] : ref.contact_pairs()) ab_touched = ab_touched || (a == 2 && b == 3);
  }
  EXPECT_TRUE(ab_touched);
  FastSimulation fst(s);
  bool ab_cold = false;  // ... and A-B starts cold, not hot
  for (const auto& q : fst.listed_pairs()) ab_cold = ab_cold || (q.id_a == 2 && q.id_b == 3 && !q.hot);
  EXPECT_TRUE(ab_cold);
  fst.advance(1500);
  EXPECT_GE(fst.stats().reheats, 1u);
}

TEST(FastPath, ReReferenceFindsTheOnlySmallNonCruiser) {
  // P (a cruiser) bounces off the big sphere and flies back up into J, the only small non-cruiser at the build
  // (slower than the stream, lazy, too far from P to be listed with it). P moves its h before it reaches J:
  // the re-reference must find J in the build's grid of small non-cruisers, which once was not built for a
  // single particle (the P-J contact was then missed).
  SimulationSetup s = one_material(glass_table1(), 0.95, 0.15, 2.5e-7);
  const double d = 5e-4, db = 5 * d;
  s.particles.push_back(particle(1, db, {0.0, 0.0, 0.0}, {}, true));
  const Vec3 v0{0.0, 0.0, -0.5};
  const double zp = 0.5 * db + 0.5 * d + 10e-6;
  s.particles.push_back(particle(2, d, {0.0, 0.0, zp}, v0));                                // P
  s.particles.push_back(particle(3, d, {20e-6, 0.0, zp + d + 150e-6}, {0.0, 0.0, -0.4}));   // J
  add_far_stream(s, d);  // cruisers far away: the stream that sets v0
  s.bounds.lo = {-0.01, -0.01, -0.01};
  s.bounds.hi = {0.01, 0.01, 0.01};
  const auto contacts = compare(s, 1000, 1);
  FastSimulation fst(s);
  bool met = false;
  for (int k = 0; k < 1000 && !met; ++k) {
    fst.step();
    for (const auto& [a, b] : fst.contact_pairs()) met = met || (a == 2 && b == 3) || (a == 3 && b == 2);
  }
  EXPECT_TRUE(met);  // P and J touch within the epoch
  EXPECT_GE(fst.stats().rereferences, 1u);
  EXPECT_GE(contacts, 2u);
}

/// The particles of `all` whose sphere reaches into the cube (what particles_near promises), in order: the
/// test's own oracle, written without the engine's code.
ParticleState in_cube(const ParticleState& all, const Vec3& c, double half) {
  std::vector<std::size_t> keep;
  for (std::size_t i = 0; i < all.id.size(); ++i) {
    const double r = 0.5 * all.diameter_m[i];
    const Vec3& x = all.position_m[i];
    if (std::abs(x.x - c.x) < half + r && std::abs(x.y - c.y) < half + r && std::abs(x.z - c.z) < half + r)
      keep.push_back(i);
  }
  const auto pick = [&keep](const auto& v) {
    std::remove_cvref_t<decltype(v)> out;
    for (const std::size_t i : keep) out.push_back(v[i]);
    return out;
  };
  ParticleState out;
  out.id = pick(all.id);
  out.material = pick(all.material);
  out.diameter_m = pick(all.diameter_m);
  out.density_kg_m3 = pick(all.density_kg_m3);
  out.fixed = pick(all.fixed);
  out.position_m = pick(all.position_m);
  out.velocity_m_s = pick(all.velocity_m_s);
  out.angular_velocity_rad_s = pick(all.angular_velocity_rad_s);
  return out;
}

void expect_same_sample(const ParticleState& a, const ParticleState& b, const std::string& what) {
  ASSERT_EQ(a.id, b.id) << what;
  EXPECT_EQ(a.material, b.material) << what;
  EXPECT_EQ(a.fixed, b.fixed) << what;
  for (std::size_t i = 0; i < a.id.size(); ++i) {
    ASSERT_EQ(std::bit_cast<std::uint64_t>(a.diameter_m[i]), std::bit_cast<std::uint64_t>(b.diameter_m[i])) << what;
    ASSERT_EQ(std::bit_cast<std::uint64_t>(a.density_kg_m3[i]), std::bit_cast<std::uint64_t>(b.density_kg_m3[i])) << what;
    ASSERT_TRUE(same(a.position_m[i], b.position_m[i])) << what << ", id " << a.id[i];
    ASSERT_TRUE(same(a.velocity_m_s[i], b.velocity_m_s[i])) << what << ", id " << a.id[i];
    ASSERT_TRUE(same(a.angular_velocity_rad_s[i], b.angular_velocity_rad_s[i])) << what << ", id " << a.id[i];
  }
}

/// Three engines in lockstep: the reference, a fast one sampled now (particles_near, both forms: the one into
/// buffers that hold the last sample, of another cube, is called first every other time) and a fast one sampled
/// later (particles_near_later, each function called `lag` samples after it was made, while its engine steps
/// on). Every `every` steps each cube is sampled; every sample must equal the reference's particles in the
/// cube bit for bit, and sampling must not change either engine's forces. Returns the particles sampled.
std::size_t compare_samples(const SimulationSetup& s, std::uint64_t steps, std::uint64_t every, std::size_t lag,
                            const std::vector<std::pair<Vec3, double>>& cubes) {
  Simulation ref(s);
  FastSimulation now(s), later(s);
  struct Pending {
    std::function<ParticleState()> take;
    ParticleState expected;
    std::string what;
  };
  std::deque<Pending> queue;
  ParticleState into;  // reused: holds the previous sample (of the previous cube) when the next is taken
  std::size_t sampled = 0;
  const auto finish_one = [&]() {
    Pending& q = queue.front();
    expect_same_sample(q.take(), q.expected, q.what + " (later)");
    sampled += q.expected.id.size();
    queue.pop_front();
  };
  for (std::uint64_t k = 1; k <= steps && !::testing::Test::HasFailure(); ++k) {
    ref.step(); now.step(); later.step();
    if (!same(ref.fixed_force_N(0), now.fixed_force_N(0)) || !same(ref.fixed_force_N(0), later.fixed_force_N(0))) {
      ADD_FAILURE() << "force differs at step " << k;
      break;
    }
    if (k % every != 0) continue;
    const ParticleState all = ref.particles();
    for (std::size_t q = 0; q < cubes.size(); ++q) {
      const auto& [c, half] = cubes[q];
      const std::string what = "step " + std::to_string(k) + ", cube " + std::to_string(q);
      ParticleState expected = in_cube(all, c, half);
      if ((k / every) % 2 == 0) {
        now.particles_near(c, half, into);
        expect_same_sample(into, expected, what + " (now, into reused buffers)");
        expect_same_sample(now.particles_near(c, half), expected, what + " (now)");
      } else {
        expect_same_sample(now.particles_near(c, half), expected, what + " (now)");
        now.particles_near(c, half, into);
        expect_same_sample(into, expected, what + " (now, into reused buffers)");
      }
      queue.push_back({later.particles_near_later(c, half), std::move(expected), what});
    }
    while (queue.size() > lag * cubes.size()) finish_one();
  }
  while (!queue.empty() && !::testing::Test::HasFailure()) finish_one();
  return sampled;
}

TEST(FastPath, SamplesTakenLaterAreTheSamplesOfTheirStep) {
  // The cubes cut through the stream block (a face, an edge and a corner of it), one holds the big sphere; the
  // samples hold cruisers, scattered non-cruisers (lazy and active) and the fixed sphere.
  const std::vector<std::pair<Vec3, double>> cubes = {
      {{0.0, 0.0, 0.0}, 3.75e-3}, {{1.0e-3, 0.0, 2.5e-3}, 1.0e-3}, {{-1.2e-3, 1.1e-3, 3.0e-3}, 0.8e-3}};
  EXPECT_GT(compare_samples(stress(343, 0.5, 1.1, 0, 3, 0.0), 6000, 100, 3, cubes), 10000u);  // dense
  EXPECT_GT(compare_samples(stress(216, 5.0, 1.5, 12, 5, 0.0), 3000, 37, 2, cubes), 3000u);   // fast, rebels
  EXPECT_GT(compare_samples(stress(125, 2.0, 1.3, 6, 7, 0.5), 2000, 50, 1, cubes), 1000u);    // no cruisers
  // The paper's small case, the averaging's own cube (3 (d_s + d_b), around the big sphere).
  const SimulationSetup small = small_case();
  EXPECT_GT(compare_samples(small, 8000, 100, 4, {{{0.0, 0.0, 0.0}, 0.5 * 3.0 * 3.0e-3}}), 1000u);
}

TEST(FastPath, SampleIntoBuffersHoldingMoreIsTheSameSample) {
  // Buffers of a larger, unrelated state (and sizes differing per array): the sample replaces all of it; an
  // empty cube leaves them empty.
  const SimulationSetup s = stress(216, 0.5, 1.5, 0, 5, 0.0);
  FastSimulation a(s), b(s);
  a.advance(200);
  b.advance(200);
  ParticleState junk;
  junk.id.assign(5000, 7);
  junk.material.assign(4000, 1);
  junk.diameter_m.assign(5000, -1.0);
  junk.density_kg_m3.assign(3000, -1.0);
  junk.fixed.assign(5000, 1);
  junk.position_m.assign(5000, Vec3{1.0, 2.0, 3.0});
  junk.velocity_m_s.assign(6000, Vec3{4.0, 5.0, 6.0});
  junk.angular_velocity_rad_s.assign(5000, Vec3{7.0, 8.0, 9.0});
  ParticleState into = junk;
  b.particles_near({0.0, 0.0, 0.0}, 3e-3, into);
  const ParticleState expected = a.particles_near({0.0, 0.0, 0.0}, 3e-3);
  ASSERT_FALSE(expected.id.empty());
  expect_same_sample(into, expected, "into junk");
  EXPECT_EQ(into.material.size(), expected.id.size());
  EXPECT_EQ(into.density_kg_m3.size(), expected.id.size());
  EXPECT_EQ(into.velocity_m_s.size(), expected.id.size());
  EXPECT_EQ(into.angular_velocity_rad_s.size(), expected.id.size());
  EXPECT_EQ(into.fixed, expected.fixed);
  EXPECT_EQ(into.material, expected.material);
  into = junk;
  b.particles_near({1.0, 1.0, 1.0}, 1e-4, into);  // far from every particle
  expect_same_sample(into, a.particles_near({1.0, 1.0, 1.0}, 1e-4), "empty cube");
  EXPECT_TRUE(into.id.empty() && into.position_m.empty() && into.velocity_m_s.empty() && into.material.empty());
}

TEST(FastPath, SamplesTakenLaterMustBeFinishedInOrder) {
  {  // In order, then an earlier one again: refused, naming both steps.
    FastSimulation fst(stress(216, 0.5, 1.5, 0, 5, 0.0));
    fst.advance(10);
    auto first = fst.particles_near_later({0.0, 0.0, 0.0}, 3e-3);
    fst.advance(10);
    auto second = fst.particles_near_later({0.0, 0.0, 0.0}, 3e-3);
    EXPECT_FALSE(first().id.empty());
    EXPECT_FALSE(second().id.empty());
    try {
      (void)first();
      FAIL() << "a sample of an earlier step after a later one must be refused";
    } catch (const ssdrag::InvalidArgument& e) {
      EXPECT_NE(std::string(e.what()).find("sample of step 10 after one of step 20"), std::string::npos) << e.what();
    }
  }
  {  // Out of order: refused by whichever call finds it (the later one, if it needs a state the earlier one
     // carries; else the earlier one), never answered.
    FastSimulation fst(stress(216, 0.5, 1.5, 0, 5, 0.0));
    fst.advance(10);
    auto first = fst.particles_near_later({0.0, 0.0, 0.0}, 3e-3);
    fst.advance(10);
    auto second = fst.particles_near_later({0.0, 0.0, 0.0}, 3e-3);
    bool refused = false;
    try {
      (void)second();
      (void)first();
    } catch (const ssdrag::InvalidArgument& e) {
      refused = true;
      const std::string what = e.what();
      EXPECT_TRUE(what.find("sample of step 10 after one of step 20") != std::string::npos ||
                  what.find("finished out of order") != std::string::npos)
          << what;
    }
    EXPECT_TRUE(refused) << "samples finished out of order must be refused";
  }
}

TEST(FastPath, MostParticleStepsAreSkippedInADiluteStream) {
  const SimulationSetup s = stress(1000, 0.5, 2.0, 0, 17, 0.0);
  FastSimulation fst(s);
  fst.advance(4000);
  const auto st = fst.stats();
  EXPECT_LT(st.active_steps, 4000u * 1001u / 5u);  // well under a fifth of the particle-steps stepped
  EXPECT_GT(st.cruisers, 500u);
}

}  // namespace
}  // namespace ssdrag::dem::test
