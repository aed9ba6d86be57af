/// \file bench_averaging.cpp
/// \brief The on-the-fly averaging's per-sample cost: ControlVolumes::accumulate on real samples of a case.
///
/// A one-thread `ssdrag-dem run` of the paper's cases spent a quarter of its time summing its control-volume
/// samples (every 100 steps, ~8,000 particles in the largest CV at d_b = 10 d_s, ~30,000 in the dense campaign
/// cases; docs/PERFORMANCE.md, "The command-line run"); this times that sum alone. The samples are the run's
/// own: the case is built with build_case, the fast engine runs to `SSDRAG_BENCH_STEPS` (default 400,000 =
/// 0.1 s, mid-run: the stream surrounds every CV), and 16 samples 100 steps apart are taken as the run takes
/// them (FastSimulation::particles_near around the big sphere, the largest CV's half-edge).
///
///   build/benchmarks/dem/bench_dem_averaging                       # data/cases/paper_db10.toml
///   SSDRAG_BENCH_CASE=data/campaigns/reference/db15_f16.toml build/benchmarks/dem/bench_dem_averaging
#include <benchmark/benchmark.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "dem/averaging/control_volumes.hpp"
#include "dem/averaging/options.hpp"
#include "dem/averaging/overlap.hpp"
#include "dem/case/build_case.hpp"
#include "dem/case/case_file.hpp"
#include "dem/fast/fast_simulation.hpp"

namespace {

using namespace ssdrag::dem;

struct Samples {
  std::vector<ParticleState> states;
  averaging::ControlVolumes cvs;
  std::size_t particles = 0;  ///< in all samples together
};

const Samples& samples() {
  static const Samples s = [] {
    const char* path = std::getenv("SSDRAG_BENCH_CASE");
    const std::string file = path != nullptr ? path : SSDRAG_SOURCE_DIR "/data/cases/paper_db10.toml";
    const char* steps_env = std::getenv("SSDRAG_BENCH_STEPS");
    const std::uint64_t steps = steps_env != nullptr ? std::strtoull(steps_env, nullptr, 10) : 400000;
    const CaseSpec spec = load_case(file);
    const BuiltCase bc = build_case(spec, 1);
    const std::optional<averaging::Config> cfg = averaging::config_from_case(spec, true);
    Samples out{{}, averaging::ControlVolumes(cfg->centre_m, cfg->edges_m()), 0};
    fast::FastSimulation sim(bc.setup);
    sim.advance(steps);
    const double half = 0.5 * cfg->edges_m().back();
    for (int k = 0; k < 16; ++k) {
      sim.advance(100);
      out.states.push_back(sim.particles_near(cfg->centre_m, half));
      out.particles += out.states.back().position_m.size();
    }
    std::printf("%s at step %llu: 16 samples, %zu particles each on average, %zu CVs\n", file.c_str(),
                static_cast<unsigned long long>(steps), out.particles / 16, out.cvs.size());
    return out;
  }();
  return s;
}

/// The samples' sums, each into zeroed sums as Averager::add_sample does: the 16 samples in turn (~0.5 MB
/// each at d_b = 10 d_s, so mostly from memory), or (argument 1) the first one 16 times (from cache, as in a
/// one-thread run, where the sample was just written).
void BM_Accumulate(benchmark::State& state) {
  const Samples& s = samples();
  const bool cached = state.range(0) == 1;
  std::vector<double> sums(s.cvs.size() * averaging::sample_fields);
  for (auto _ : state) {
    for (const ParticleState& p : s.states) {
      std::fill(sums.begin(), sums.end(), 0.0);
      s.cvs.accumulate(cached ? s.states.front() : p, sums);
      benchmark::DoNotOptimize(sums.data());
    }
  }
  const std::size_t per_round = cached ? 16 * s.states.front().position_m.size() : s.particles;
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * per_round));  // particles
}
BENCHMARK(BM_Accumulate)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

/// The exact volumes alone: sphere_box_volume for every (particle, CV) pair of the samples where the
/// particle's sphere crosses the CV's faces (what accumulate cannot take as 0 or the whole sphere).
void BM_CutVolumes(benchmark::State& state) {
  const Samples& s = samples();
  struct Cut {
    Vec3 c;
    double r;
    averaging::Box box;
  };
  std::vector<Cut> cuts;
  std::size_t by_axes[4] = {0, 0, 0, 0};
  for (const ParticleState& p : s.states) {
    for (std::size_t i = 0; i < p.position_m.size(); ++i) {
      const double r = 0.5 * p.diameter_m[i];
      for (const double e : s.cvs.edges_m()) {
        const averaging::Box b = averaging::cube(s.cvs.centre_m(), e);
        const Vec3& c = p.position_m[i];
        const double lo[3] = {b.lo.x - c.x, b.lo.y - c.y, b.lo.z - c.z}, hi[3] = {b.hi.x - c.x, b.hi.y - c.y, b.hi.z - c.z};
        int axes = 0;
        bool apart = false;
        for (int a = 0; a < 3; ++a) {
          apart = apart || lo[a] >= r || hi[a] <= -r;
          axes += lo[a] > -r || hi[a] < r ? 1 : 0;
        }
        if (apart || axes == 0) continue;
        cuts.push_back({c, r, b});
        ++by_axes[axes];
      }
    }
  }
  for (auto _ : state) {
    double sum = 0.0;
    for (const Cut& k : cuts) sum += averaging::sphere_box_volume(k.c, k.r, k.box);
    benchmark::DoNotOptimize(sum);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * cuts.size()));  // volumes
  state.counters["faces_per_sample"] = static_cast<double>(by_axes[1]) / 16.0;
  state.counters["edges_per_sample"] = static_cast<double>(by_axes[2]) / 16.0;
  state.counters["corners_per_sample"] = static_cast<double>(by_axes[3]) / 16.0;
}
BENCHMARK(BM_CutVolumes)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
