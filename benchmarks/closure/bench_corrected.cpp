// Batched corrected coefficient (one thread) against the memory-bandwidth bound of the same bytes.
//
// Each cell reads alpha_s, alpha_b, slip, delta and writes K: 40 bytes. BM_StreamBound moves exactly those
// bytes with a trivial kernel (a STREAM-like pass); its cells/s is the bound. Run:
//   build/benchmarks/bench_closure --benchmark_counters_tabular=true
// and compare cells_per_s of BM_Corrected/<form>/<n> with BM_StreamBound/<n> for the same n.
#include <benchmark/benchmark.h>

#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "ssdrag/ssdrag.hpp"

namespace {

struct Cells {
  std::vector<double> alpha_s, alpha_b, slip, delta, K;
  explicit Cells(std::size_t n) : alpha_s(n), alpha_b(n), slip(n), delta(n), K(n) {
    std::mt19937_64 rng(42);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (std::size_t i = 0; i < n; ++i) {
      alpha_s[i] = 0.3 * u(rng);
      alpha_b[i] = 0.2 * u(rng);
      slip[i] = u(rng);
      delta[i] = 3e-3 + 1.5e-2 * u(rng);
    }
  }
};

ssdrag::Mixture paper_mixture() {
  ssdrag::Mixture m;
  m.d_s_m = 5e-4;
  m.d_b_m = 5e-3;
  m.rho_s_kg_m3 = m.rho_b_kg_m3 = 2500.0;
  m.restitution = 0.95;
  m.friction = 0.15;
  return m;
}

/// A model of `form` with every term active; "default": the built-in default model (what a solver gets).
ssdrag::CorrectionModel model_for(const std::string& form) {
  if (form == "default") return ssdrag::default_model();
  const ssdrag::CorrectionForm& f = ssdrag::correction_form(form);
  std::vector<double> theta(f.initial_guess().begin(), f.initial_guess().end());
  for (std::size_t k = 0; k < theta.size(); ++k) theta[k] += 0.1 * static_cast<double>(k + 1);  // all terms active
  ssdrag::ValidityBox box;
  box.delta_star = {1.0, 6.0};
  box.ratio = {5.0, 15.0};
  box.alpha_s = {0.01, 0.3};
  return ssdrag::CorrectionModel(f, theta, box);
}

void set_counters(benchmark::State& state, std::size_t n) {
  const double cells = static_cast<double>(n);
  state.counters["cells_per_s"] = benchmark::Counter(cells, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["bytes_per_s"] = benchmark::Counter(40.0 * cells, benchmark::Counter::kIsIterationInvariantRate,
                                                     benchmark::Counter::OneK::kIs1024);
}

void BM_StreamBound(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  Cells c(n);
  for (auto _ : state) {
    const double* __restrict a = c.alpha_s.data();
    const double* __restrict b = c.alpha_b.data();
    const double* __restrict s = c.slip.data();
    const double* __restrict d = c.delta.data();
    double* __restrict K = c.K.data();
    for (std::size_t i = 0; i < n; ++i) K[i] = a[i] * b[i] + s[i] * d[i];
    benchmark::DoNotOptimize(c.K.data());
    benchmark::ClobberMemory();
  }
  set_counters(state, n);
}

void BM_Corrected(benchmark::State& state, const std::string& form) {
  const auto n = static_cast<std::size_t>(state.range(0));
  Cells c(n);
  const ssdrag::CorrectionModel model = model_for(form);
  const ssdrag::Mixture mix = paper_mixture();
  for (auto _ : state) {
    benchmark::DoNotOptimize(ssdrag::corrected_coefficient_n(model, mix, n, c.alpha_s.data(), c.alpha_b.data(),
                                                             c.slip.data(), c.delta.data(), c.K.data()));
    benchmark::ClobberMemory();
  }
  set_counters(state, n);
}

/// The built-in default with the per-cell fields (omega applied, clamp flags): 9 more bytes written per cell.
void BM_CorrectedFields(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  Cells c(n);
  std::vector<double> omega(n);
  std::vector<std::uint8_t> clamped(n);
  const ssdrag::CorrectionModel& model = ssdrag::default_model();
  const ssdrag::Mixture mix = paper_mixture();
  for (auto _ : state) {
    benchmark::DoNotOptimize(ssdrag::corrected_coefficient_n(model, mix, n, c.alpha_s.data(), c.alpha_b.data(),
                                                             c.slip.data(), c.delta.data(), c.K.data(),
                                                             ssdrag::CellFields{omega.data(), clamped.data()}));
    benchmark::ClobberMemory();
  }
  set_counters(state, n);
}

/// The coverage check of the same cells (uncovered_cells_n), for the built-in default: a diagnostic pass.
void BM_Covered(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  Cells c(n);
  std::vector<std::uint8_t> flags(n);
  const ssdrag::CorrectionModel& model = ssdrag::default_model();
  const ssdrag::Mixture mix = paper_mixture();
  for (auto _ : state) {
    benchmark::DoNotOptimize(ssdrag::uncovered_cells_n(model, mix, n, c.alpha_s.data(), c.alpha_b.data(),
                                                       c.slip.data(), c.delta.data(), flags.data()));
    benchmark::ClobberMemory();
  }
  set_counters(state, n);
}

void BM_Syamlal(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  Cells c(n);
  const ssdrag::Mixture mix = paper_mixture();
  for (auto _ : state) {
    ssdrag::syamlal_coefficient_n(mix, n, c.alpha_s.data(), c.alpha_b.data(), c.slip.data(), c.K.data());
    benchmark::ClobberMemory();
  }
  set_counters(state, n);
}

/// One call per cell (a solver's cell loop calling the single-point functions): their checks and the call
/// around the batched kernel, per cell; cells_per_s is calls per second.
void BM_ScalarSyamlal(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  Cells c(n);
  const ssdrag::Mixture mix = paper_mixture();
  for (auto _ : state) {
    for (std::size_t i = 0; i < n; ++i) c.K[i] = ssdrag::syamlal_coefficient(mix, c.alpha_s[i], c.alpha_b[i], c.slip[i]);
    benchmark::ClobberMemory();
  }
  set_counters(state, n);
}

void BM_ScalarCorrected(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  Cells c(n);
  const ssdrag::CorrectionModel& model = ssdrag::default_model();
  const ssdrag::Mixture mix = paper_mixture();
  for (auto _ : state) {
    for (std::size_t i = 0; i < n; ++i) {
      c.K[i] = ssdrag::corrected_coefficient(model, mix, c.alpha_s[i], c.alpha_b[i], c.slip[i], c.delta[i]);
    }
    benchmark::ClobberMemory();
  }
  set_counters(state, n);
}

// 1 << 22 cells = 160 MiB of traffic per pass (far beyond cache): the memory-bound regime the target is about.
// 1 << 12 cells stay in L1/L2 and show the compute cost.
constexpr int64_t kLarge = 1 << 22, kSmall = 1 << 12;

}  // namespace

BENCHMARK(BM_StreamBound)->Arg(kSmall)->Arg(kLarge);
BENCHMARK(BM_Syamlal)->Arg(kSmall)->Arg(kLarge);
BENCHMARK_CAPTURE(BM_Corrected, constant, std::string("constant"))->Arg(kSmall)->Arg(kLarge);
BENCHMARK_CAPTURE(BM_Corrected, exp_plateau, std::string("exp_plateau"))->Arg(kSmall)->Arg(kLarge);
BENCHMARK_CAPTURE(BM_Corrected, power_plateau, std::string("power_plateau"))->Arg(kSmall)->Arg(kLarge);
BENCHMARK_CAPTURE(BM_Corrected, filtered, std::string("filtered"))->Arg(kSmall)->Arg(kLarge);
BENCHMARK_CAPTURE(BM_Corrected, exp_blend, std::string("exp_blend"))->Arg(kSmall)->Arg(kLarge);
BENCHMARK_CAPTURE(BM_Corrected, default, std::string("default"))->Arg(kSmall)->Arg(kLarge);
BENCHMARK(BM_CorrectedFields)->Arg(kSmall)->Arg(kLarge);
BENCHMARK(BM_Covered)->Arg(kSmall)->Arg(kLarge);
BENCHMARK(BM_ScalarSyamlal)->Arg(kSmall);
BENCHMARK(BM_ScalarCorrected)->Arg(kSmall);
BENCHMARK_MAIN();
