// Reference-path cost of the DEM engine: a block of Table 1 glass spheres (d_s = 0.5 mm, solid fraction
// ~0.1, 0.5 m/s) already in contact with a fixed big sphere of d_b = 5 d_s or 15 d_s, dt = 2.5e-7 s.
// Reports ns per particle-step; args: particles, size ratio, threads.
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <vector>

#include "dem/setup.hpp"
#include "dem/simulation.hpp"

namespace {

using namespace ssdrag::dem;

SimulationSetup block(std::size_t n, double ratio, int threads) {
  const double ds = 5e-4, db = ratio * ds;
  SimulationSetup s;
  s.materials = {{"glass", 2500.0, 1.0e9, 0.2}};
  s.pair_contact = {{0.95, 0.15}};
  s.time_step_s = 2.5e-7;
  s.threads = threads;
  // Particles on a jittered cubic lattice with spacing giving solid fraction ~0.1.
  const double a = ds * std::cbrt(3.14159265358979 / 6.0 / 0.1);
  const auto side = static_cast<std::size_t>(std::ceil(std::sqrt(static_cast<double>(n) / 4.0)));
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(-0.1, 0.1);
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t ix = k % side, iy = (k / side) % side, iz = k / (side * side);
    ParticleInit p;
    p.id = k + 2;
    p.diameter_m = ds;
    p.position_m = {(static_cast<double>(ix) - 0.5 * static_cast<double>(side) + u(rng)) * a,
                    (static_cast<double>(iy) - 0.5 * static_cast<double>(side) + u(rng)) * a,
                    0.5 * db + 0.6 * ds + (static_cast<double>(iz) + u(rng)) * a};
    p.velocity_m_s = {0.0, 0.0, -0.5};
    s.particles.push_back(p);
  }
  ParticleInit big;
  big.id = 1;
  big.diameter_m = db;
  big.fixed = true;
  s.particles.push_back(big);
  return s;
}

void BM_StreamBlock(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const auto ratio = static_cast<double>(state.range(1));
  const auto threads = static_cast<int>(state.range(2));
  Simulation sim(block(n, ratio, threads));
  for (int k = 0; k < 6000; ++k) sim.step();  // into contact with the big sphere
  std::uint64_t steps = 0, contacts = 0;
  for (auto _ : state) {
    sim.step();
    ++steps;
    contacts += sim.fixed_contacts(0);
  }
  // items = particle-steps; ns per particle-step = 1e9 / items_per_second (real time)
  state.SetItemsProcessed(static_cast<std::int64_t>(steps * sim.particle_count()));
  state.counters["mean_big_contacts"] = static_cast<double>(contacts) / static_cast<double>(steps);
}

BENCHMARK(BM_StreamBlock)
    ->Args({20000, 5, 1})
    ->Args({20000, 15, 1})
    ->Args({20000, 5, 2})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
