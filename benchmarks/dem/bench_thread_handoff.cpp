// What it costs two threads to hand work to each other once (issue 6's "2 threads >= 1.7x faster than 1"):
// a spin hand-off through two atomics, the cheapest synchronisation a per-step split of the fast engine could
// use (an OpenMP fork/join costs more). One iteration is one round trip: the main thread publishes step i,
// the partner answers i, the main thread sees it. Compare with the engine's per-step work (~2.4 us for the
// full d_b = 5 d_s case, docs/PERFORMANCE.md "Threads").
#include <benchmark/benchmark.h>

#include <atomic>
#include <cstdint>
#include <thread>

namespace {

#if defined(__x86_64__)
inline void relax() { __builtin_ia32_pause(); }
#else
inline void relax() {}
#endif

void BM_SpinHandoffRoundTrip(benchmark::State& state) {
  alignas(64) std::atomic<std::int64_t> ping{0};
  alignas(64) std::atomic<std::int64_t> pong{0};
  std::atomic<bool> stop{false};
  std::thread partner([&] {
    std::int64_t seen = 0;
    while (!stop.load(std::memory_order_relaxed)) {
      const std::int64_t p = ping.load(std::memory_order_acquire);
      if (p != seen) {
        seen = p;
        pong.store(p, std::memory_order_release);
      } else {
        relax();
      }
    }
  });
  std::int64_t i = 0;
  for (auto _ : state) {
    ++i;
    ping.store(i, std::memory_order_release);
    while (pong.load(std::memory_order_acquire) != i) relax();
  }
  stop.store(true);
  partner.join();
  // Real time per iteration is the round trip (UseRealTime); the counter says so in seconds per hand-off.
  state.counters["round_trip_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

}  // namespace

BENCHMARK(BM_SpinHandoffRoundTrip)->UseRealTime();
BENCHMARK_MAIN();
