// Determinism: 1 and 2 threads give bit-identical trajectories; resuming from state() gives the same bits
// as an uninterrupted run (with removals, rebuilds and open contacts around the checkpoint); body
// acceleration acts on free particles only.
#include <gtest/gtest.h>

#include <cstring>

#include "../engine/test_support.hpp"

namespace ssdrag::dem::test {
namespace {

// Enough particles (and pairs) that the parallel loops really run on two threads (detail/parallel.hpp).
SimulationSetup stream_like(int threads) {
  const double d = 5.0e-4;
  SimulationSetup s = one_material(glass_table1(), 0.95, 0.15, 5.0e-7);
  s.particles = cloud(2600, d, {-6e-3, -6e-3, 2.55e-3}, {6e-3, 6e-3, 1.2e-2}, {0, 0, -2.0}, 0.15, 10, 4);
  s.particles.push_back(particle(1, 10 * d, {0, 0, 0}, {}, true));
  s.bounds.lo = {-5.9e-3, -5.9e-3, -3.0e-3};  // cuts the cloud's edges: particles are removed early on
  s.bounds.hi = {5.9e-3, 5.9e-3, 2e-2};
  s.threads = threads;
  return s;
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }
bool same_bits(const Vec3& a, const Vec3& b) { return same_bits(a.x, b.x) && same_bits(a.y, b.y) && same_bits(a.z, b.z); }

void expect_identical(const Simulation& a, const Simulation& b) {
  const ParticleState pa = a.particles(), pb = b.particles();
  ASSERT_EQ(pa.id, pb.id);
  for (std::size_t i = 0; i < pa.id.size(); ++i) {
    ASSERT_TRUE(same_bits(pa.position_m[i], pb.position_m[i])) << "position of id " << pa.id[i];
    ASSERT_TRUE(same_bits(pa.velocity_m_s[i], pb.velocity_m_s[i])) << "velocity of id " << pa.id[i];
    ASSERT_TRUE(same_bits(pa.angular_velocity_rad_s[i], pb.angular_velocity_rad_s[i])) << "spin of id " << pa.id[i];
  }
  ASSERT_TRUE(same_bits(a.fixed_force_N(0), b.fixed_force_N(0)));
  ASSERT_EQ(a.fixed_contacts(0), b.fixed_contacts(0));
  ASSERT_EQ(a.contact_pairs(), b.contact_pairs());
  ASSERT_EQ(a.removed_count(), b.removed_count());
  ASSERT_TRUE(same_bits(a.removed_momentum_kg_m_s(), b.removed_momentum_kg_m_s()));
  ASSERT_EQ(a.step_count(), b.step_count());
}

TEST(Determinism, OneAndTwoThreadsBitIdentical) {
  Simulation one(stream_like(1)), two(stream_like(2));
  std::size_t contacts = 0;
  for (int k = 0; k < 2000; ++k) {
    one.step();
    two.step();
    contacts += one.fixed_contacts(0);
    if (k % 500 == 499) expect_identical(one, two);
  }
  expect_identical(one, two);
  EXPECT_GT(contacts, 100u);
  EXPECT_GT(one.removed_count(), 0u);
}

TEST(Determinism, ResumeFromStateIsBitIdentical) {
  for (const int threads : {1, 2}) {
    const SimulationSetup setup = stream_like(threads);
    Simulation full(setup);
    Simulation first(setup);
    const int n1 = 777, n2 = 1200;
    for (int k = 0; k < n1; ++k) { full.step(); first.step(); }
    const EngineState st = first.state();
    EXPECT_FALSE(st.history.empty()) << "the checkpoint should cut through open contacts";
    Simulation resumed(setup, st);
    expect_identical(full, resumed);
    for (int k = 0; k < n2; ++k) {
      full.step();
      resumed.step();
    }
    expect_identical(full, resumed);
    EXPECT_GT(full.removed_count(), 0u);
    // A second checkpoint of the resumed run resumes identically as well.
    Simulation again(setup, resumed.state());
    for (int k = 0; k < 300; ++k) { full.step(); again.step(); }
    expect_identical(full, again);
  }
}

// Stronger than required: nothing is accumulated across threads, so even a resume with another thread count
// continues bit for bit.
TEST(Determinism, ResumeWithAnotherThreadCountIsBitIdentical) {
  Simulation full(stream_like(1));
  for (int k = 0; k < 600; ++k) full.step();
  Simulation resumed(stream_like(2), full.state());
  for (int k = 0; k < 600; ++k) {
    full.step();
    resumed.step();
  }
  expect_identical(full, resumed);
}

TEST(Engine, BodyAccelerationOnFreeParticlesOnly) {
  SimulationSetup s = one_material(glass_table1(), 0.95, 0.15, 1e-5);
  s.particles = {particle(1, 5e-4, {0, 0, 0.1}), particle(2, 5e-4, {0, 0, 0}, {}, true)};
  s.body_acceleration_m_s2 = {0, 0, -9.81};
  Simulation sim(s);
  for (int k = 0; k < 1000; ++k) sim.step();
  const ParticleState p = sim.particles();
  const double t = sim.time_s();
  EXPECT_NEAR(t, 1e-2, 1e-15);
  EXPECT_NEAR(p.velocity_m_s[0].z, -9.81 * t, 1e-12);
  EXPECT_NEAR(p.position_m[0].z, 0.1 - 0.5 * 9.81 * t * t, 1e-12);  // Verlet is exact for constant a
  EXPECT_EQ(p.velocity_m_s[1].z, 0.0);
  EXPECT_EQ(p.position_m[1].z, 0.0);
}

TEST(Engine, RemovalCountsParticlesAndMomentum) {
  SimulationSetup s = one_material(glass_table1(), 0.95, 0.15, 1e-5);
  s.particles = {particle(1, 5e-4, {0, 0, 0}, {0, 0, -1.0}), particle(2, 5e-4, {0.01, 0, 0}, {0.5, 0, 0}),
                 particle(3, 5e-4, {-0.01, 0, 0})};
  s.bounds.lo = {-0.05, -0.05, -0.005};
  s.bounds.hi = {0.015, 0.05, 0.05};
  Simulation sim(s);
  for (int k = 0; k < 2000; ++k) sim.step();
  EXPECT_EQ(sim.removed_count(), 2u);
  EXPECT_EQ(sim.particle_count(), 1u);
  const double m = sphere_mass(2500.0, 5e-4);
  EXPECT_DOUBLE_EQ(sim.removed_momentum_kg_m_s().z, -m * 1.0);
  EXPECT_DOUBLE_EQ(sim.removed_momentum_kg_m_s().x, m * 0.5);
  const ParticleState ps = sim.particles();
  EXPECT_EQ(ps.id[0], 3u);
  EXPECT_EQ(ps.diameter_m[0], 5e-4);
  EXPECT_EQ(ps.density_kg_m3[0], 2500.0);
  EXPECT_EQ(ps.material[0], 0u);
  EXPECT_EQ(ps.fixed[0], 0u);
}

}  // namespace
}  // namespace ssdrag::dem::test
