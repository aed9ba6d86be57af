/// \file bench_averaging.cpp
/// \brief The on-the-fly averaging's per-sample cost on real samples of a case: the engine's side
/// (FastSimulation::particles_near, particles_near_later) and the sum (ControlVolumes::accumulate).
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

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <functional>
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

/// The case (SSDRAG_BENCH_CASE, default paper_db10) and the step the samples start at (SSDRAG_BENCH_STEPS).
struct Case {
  CaseSpec spec;
  BuiltCase built;
  averaging::Config cfg;
  std::string file;
  std::uint64_t steps = 0;
  [[nodiscard]] double half_m() const { return 0.5 * cfg.edges_m().back(); }
};

const Case& the_case() {
  static const Case c = [] {
    const char* path = std::getenv("SSDRAG_BENCH_CASE");
    const std::string file = path != nullptr ? path : SSDRAG_SOURCE_DIR "/data/cases/paper_db10.toml";
    const char* steps_env = std::getenv("SSDRAG_BENCH_STEPS");
    const std::uint64_t steps = steps_env != nullptr ? std::strtoull(steps_env, nullptr, 10) : 400000;
    CaseSpec spec = load_case(file);
    BuiltCase built = build_case(spec, 1);
    averaging::Config cfg = *averaging::config_from_case(spec, true);
    return Case{std::move(spec), std::move(built), std::move(cfg), file, steps};
  }();
  return c;
}

struct Samples {
  std::vector<ParticleState> states;
  averaging::ControlVolumes cvs;
  std::size_t particles = 0;  ///< in all samples together
};

const Samples& samples() {
  static const Samples s = [] {
    const Case& c = the_case();
    Samples out{{}, averaging::ControlVolumes(c.cfg.centre_m, c.cfg.edges_m()), 0};
    fast::FastSimulation sim(c.built.setup);
    sim.advance(c.steps);
    for (int k = 0; k < 16; ++k) {
      sim.advance(100);
      out.states.push_back(sim.particles_near(c.cfg.centre_m, c.half_m()));
      out.particles += out.states.back().position_m.size();
    }
    std::printf("%s at step %llu: 16 samples, %zu particles each on average, %zu CVs\n", c.file.c_str(),
                static_cast<unsigned long long>(c.steps), out.particles / 16, out.cvs.size());
    return out;
  }();
  return s;
}

/// The engine's side of a one-thread run's sample: FastSimulation::particles_near into the last sample's
/// buffers, every 100 steps from SSDRAG_BENCH_STEPS on (the steps in between untimed; each iteration one
/// sample, so the samples move on through the run as the benchmark repeats).
void BM_ParticlesNear(benchmark::State& state) {
  const Case& c = the_case();
  fast::FastSimulation sim(c.built.setup);
  sim.advance(c.steps);
  ParticleState buffer;
  std::size_t particles = 0;
  for (auto _ : state) {
    sim.advance(100);
    const auto t0 = std::chrono::steady_clock::now();
    sim.particles_near(c.cfg.centre_m, c.half_m(), buffer);
    const auto t1 = std::chrono::steady_clock::now();
    state.SetIterationTime(std::chrono::duration<double>(t1 - t0).count());
    particles += buffer.position_m.size();
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(particles));  // particles sampled
}
BENCHMARK(BM_ParticlesNear)->UseManualTime()->Iterations(2000)->Unit(benchmark::kMicrosecond);

/// The same for a two-thread run: the engine's part (particles_near_later) and the part the averaging worker
/// does (calling the returned function), both timed here, each also as a counter [us per sample].
void BM_ParticlesNearLater(benchmark::State& state) {
  const Case& c = the_case();
  fast::FastSimulation sim(c.built.setup);
  sim.advance(c.steps);
  double engine_s = 0.0, worker_s = 0.0;
  std::size_t particles = 0;
  for (auto _ : state) {
    sim.advance(100);
    const auto t0 = std::chrono::steady_clock::now();
    std::function<ParticleState()> later = sim.particles_near_later(c.cfg.centre_m, c.half_m());
    const auto t1 = std::chrono::steady_clock::now();
    const ParticleState p = later();
    const auto t2 = std::chrono::steady_clock::now();
    engine_s += std::chrono::duration<double>(t1 - t0).count();
    worker_s += std::chrono::duration<double>(t2 - t1).count();
    state.SetIterationTime(std::chrono::duration<double>(t2 - t0).count());
    particles += p.position_m.size();
  }
  const auto n = static_cast<double>(state.iterations());
  state.counters["engine_us"] = 1e6 * engine_s / n;
  state.counters["worker_us"] = 1e6 * worker_s / n;
  state.SetItemsProcessed(static_cast<std::int64_t>(particles));  // particles sampled
}
BENCHMARK(BM_ParticlesNearLater)->UseManualTime()->Iterations(2000)->Unit(benchmark::kMicrosecond);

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
