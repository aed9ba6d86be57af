// Runs a case file's DEM for a given number of steps with the fast or the reference engine and prints one
// line of key=value results: particles, steps, wall time, ns per particle-step, the mean force on the first
// fixed particle over all steps (z and |F|), contact-steps, removed count, and fast-path counters. Used by
// tools/bench_dem_vs_liggghts.sh (issue 6). No output files: this measures the engine alone.
//   bench_dem_fast_case CASE.toml --steps N [--engine fast|reference] [--threads T]
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "dem/case/build_case.hpp"
#include "dem/case/case_file.hpp"
#include "dem/fast/fast_simulation.hpp"
#include "dem/simulation.hpp"

namespace {

using namespace ssdrag::dem;

template <class Engine>
int run(const BuiltCase& bc, std::uint64_t steps, const char* name) {
  const auto t0 = std::chrono::steady_clock::now();
  Engine sim(bc.setup);
  const auto t1 = std::chrono::steady_clock::now();
  double sum_fz = 0.0, sum_fx = 0.0, sum_fy = 0.0;
  std::uint64_t contact_steps = 0;
  for (std::uint64_t k = 0; k < steps; ++k) {
    sim.step();
    const Vec3 f = sim.fixed_force_N(0);
    sum_fx += f.x; sum_fy += f.y; sum_fz += f.z;
    contact_steps += sim.fixed_contacts(0);
  }
  const auto t2 = std::chrono::steady_clock::now();
  const double wall = std::chrono::duration<double>(t2 - t0).count();
  const double run_s = std::chrono::duration<double>(t2 - t1).count();
  const double n = static_cast<double>(bc.setup.particles.size());
  const double ps = n * static_cast<double>(steps);
  std::printf("engine=%s threads=%d particles=%zu steps=%llu wall_s=%.3f setup_s=%.3f ns_per_particle_step=%.4f "
              "mean_fx_N=%.9e mean_fy_N=%.9e mean_fz_N=%.9e contact_steps=%llu removed=%llu",
              name, bc.setup.threads, bc.setup.particles.size(), static_cast<unsigned long long>(steps), wall,
              std::chrono::duration<double>(t1 - t0).count(), 1e9 * run_s / ps,
              sum_fx / static_cast<double>(steps), sum_fy / static_cast<double>(steps),
              sum_fz / static_cast<double>(steps), static_cast<unsigned long long>(contact_steps),
              static_cast<unsigned long long>(sim.removed_count()));
  if constexpr (std::is_same_v<Engine, fast::FastSimulation>) {
    const auto st = sim.stats();
    std::printf(" epochs=%llu regrids=%llu active_frac=%.5f pairs_per_step=%.1f caught_up_frac=%.4f",
                static_cast<unsigned long long>(st.epochs), static_cast<unsigned long long>(st.regrids),
                static_cast<double>(st.active_steps) / ps,
                static_cast<double>(st.pair_steps) / static_cast<double>(steps),
                static_cast<double>(st.caught_up_steps) / ps);
  }
  std::printf("\n");
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s CASE.toml --steps N [--engine fast|reference] [--threads T]\n", argv[0]);
    return 2;
  }
  std::string engine = "fast";
  std::uint64_t steps = 0;
  int threads = 1;
  for (int a = 2; a + 1 < argc; a += 2) {
    const std::string k = argv[a], v = argv[a + 1];
    if (k == "--steps") steps = std::strtoull(v.c_str(), nullptr, 10);
    else if (k == "--engine") engine = v;
    else if (k == "--threads") threads = std::atoi(v.c_str());
    else { std::fprintf(stderr, "unknown option %s\n", k.c_str()); return 2; }
  }
  const BuiltCase bc = build_case(load_case(argv[1]), threads);
  if (steps == 0) steps = bc.steps;
  if (engine == "fast") return run<fast::FastSimulation>(bc, steps, "fast");
  if (engine == "reference") return run<Simulation>(bc, steps, "reference");
  std::fprintf(stderr, "--engine must be fast or reference\n");
  return 2;
}
