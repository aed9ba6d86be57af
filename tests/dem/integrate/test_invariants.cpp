// Invariants of a small cloud of Table 1 glass spheres (d_s = 0.5 mm) passing a fixed big sphere of
// d_b = 15 d_s: momentum bookkeeping between the fixed particle, the free particles and the removed ones,
// and energy conservation for e = 1, mu = 0 with an error that shrinks with dt.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "../engine/test_support.hpp"

namespace ssdrag::dem::test {
namespace {

constexpr double kDs = 5.0e-4;
constexpr double kDb = 15 * kDs;

SimulationSetup cloud_setup(double e, double mu, double dt, std::size_t n, double speed) {
  SimulationSetup s = one_material(glass_table1(), e, mu, dt);
  const double rb = 0.5 * kDb;
  s.particles = cloud(n, kDs, {-3e-3, -3e-3, rb + 0.3e-3}, {3e-3, 3e-3, rb + 6.0e-3}, {0, 0, -speed}, 0.05, 100, 21);
  s.particles.push_back(particle(1, kDb, {0, 0, 0}, {}, true));
  return s;
}

TEST(Invariants, ImpulseOnFixedEqualsMomentumLostBySmallParticles) {
  const double dt = 5.0e-7;
  SimulationSetup s = cloud_setup(0.95, 0.15, dt, 300, 1.0);
  s.bounds.lo = {-6e-3, -6e-3, -0.5 * kDb - 1.0e-3};  // particles leaving below the big one are removed
  s.bounds.hi = {6e-3, 6e-3, 2e-2};
  s.threads = 2;
  Simulation sim(s);
  const Vec3 p0 = free_momentum(sim.particles());
  // Velocity Verlet applies each force evaluation F^k as two half kicks: dt/2 at the end of step k and dt/2
  // at the start of step k+1, so the impulse delivered up to step n is dt (F^0/2 + F^1 + ... + F^(n-1) + F^n/2).
  Vec3 impulse = 0.5 * dt * sim.fixed_force_N(0);
  std::size_t max_contacts = 0;
  const int steps = 26000;
  for (int k = 0; k < steps; ++k) {
    sim.step();
    const Vec3 f = sim.fixed_force_N(0);
    impulse += (k + 1 < steps ? dt : 0.5 * dt) * f;
    max_contacts = std::max(max_contacts, sim.fixed_contacts(0));
  }
  const Vec3 p1 = free_momentum(sim.particles()) + sim.removed_momentum_kg_m_s();
  const Vec3 dp = p1 - p0;
  const double scale = norm(p0);
  std::printf("[invariants] impulse on fixed %.9e %.9e %.9e; small dp %.9e %.9e %.9e; removed %llu; max contacts %zu\n",
              impulse.x, impulse.y, impulse.z, dp.x, dp.y, dp.z,
              static_cast<unsigned long long>(sim.removed_count()), max_contacts);
  std::printf("[invariants] |dp + impulse| / |p0| = %.3e\n", norm(dp + impulse) / scale);
  EXPECT_LT(impulse.z, -0.05 * scale);  // a substantial share of the downward momentum went into the big one
  EXPECT_GT(sim.removed_count(), 50u);
  EXPECT_GE(max_contacts, 3u);
  EXPECT_LT(norm(dp + impulse), 1e-12 * scale);
}

double energy_error(double dt) {
  SimulationSetup s = cloud_setup(1.0, 0.0, dt, 150, 1.0);
  Simulation sim(s);
  const double e0 = kinetic_energy(sim.particles());
  const auto steps = static_cast<int>(std::lround(1.2e-2 / dt));
  std::size_t contacts_seen = 0;
  for (int k = 0; k < steps; ++k) {
    sim.step();
    if (k % 50 == 0) contacts_seen += sim.contact_pairs().size();
  }
  // Finish the contacts still open so no elastic energy is stored.
  for (int k = 0; k < steps && !sim.contact_pairs().empty(); ++k) sim.step();
  EXPECT_TRUE(sim.contact_pairs().empty());
  EXPECT_GT(contacts_seen, 20u);
  const double e1 = kinetic_energy(sim.particles());
  return (e1 - e0) / e0;
}

TEST(Invariants, ElasticFrictionlessEnergyConservedAndErrorShrinksWithDt) {
  // The cloud's collision sequence itself changes with dt (many-body, chaotic), so the error is compared
  // over a factor 16 in dt: ~11, ~40 and ~80 steps per contact time at 1 m/s.
  const double err_coarse = energy_error(2.0e-6);
  const double err_mid = energy_error(5.0e-7);
  const double err_fine = energy_error(1.25e-7);
  std::printf("[invariants] cloud, e = 1, mu = 0: relative KE change %.3e (dt 2e-6), %.3e (5e-7), %.3e (1.25e-7)\n",
              err_coarse, err_mid, err_fine);
  EXPECT_LT(std::fabs(err_coarse), 3e-3);
  EXPECT_LT(std::fabs(err_mid), 0.25 * std::fabs(err_coarse));
  EXPECT_LT(std::fabs(err_fine), 0.25 * std::fabs(err_mid));
  EXPECT_LT(std::fabs(err_fine), 1e-5);
}

// RMS energy error of independent binary impacts (random impact parameter and contact phase) on the fixed
// big sphere: a clean convergence measurement, free of the cloud's chaotic collision sequence.
double binary_rms_energy_error(double dt) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  double sum = 0.0;
  const int n = 20;
  for (int t = 0; t < n; ++t) {
    SimulationSetup s = one_material(glass_table1(), 1.0, 0.0, dt);
    const double rb = 0.5 * kDb, rs = 0.5 * kDs;
    const double b = 0.8 * rb * u(rng), gap = 1e-5 * u(rng);
    const double z = std::sqrt((rb + rs) * (rb + rs) - b * b) + gap;
    s.particles = {particle(1, kDs, {b, 0, z}, {0, 0, -1.0}), particle(2, kDb, {0, 0, 0}, {}, true)};
    Simulation sim(s);
    const double e0 = kinetic_energy(sim.particles());
    bool touched = false;
    for (int k = 0; k < 200000; ++k) {
      sim.step();
      if (sim.fixed_contacts(0) > 0) touched = true;
      else if (touched) break;
    }
    EXPECT_TRUE(touched);
    const double err = (kinetic_energy(sim.particles()) - e0) / e0;
    sum += err * err;
  }
  return std::sqrt(sum / n);
}

TEST(Invariants, BinaryImpactEnergyErrorConvergesFasterThanFirstOrder) {
  const double coarse = binary_rms_energy_error(1.0e-6), fine = binary_rms_energy_error(2.5e-7);
  std::printf("[invariants] binary impacts, e = 1, mu = 0: RMS relative KE error %.3e (dt 1e-6), %.3e (2.5e-7)\n",
              coarse, fine);
  EXPECT_LT(coarse, 1e-2);
  EXPECT_LT(fine, coarse / 10.0);  // dt / 4: at least ~dt^1.7; measured ~dt^2.7
}

}  // namespace
}  // namespace ssdrag::dem::test
