// A small real stream case through the DEM engine and the run writer, with the averaging fed on the fly as
// the run program does: omega finite and positive, steady windows exist, the stored window values agree with
// the stored per-step force, the sample interval changes omega by much less than its standard error, and the
// recomputation from the run file reproduces the on-the-fly result.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "dem/averaging/averager.hpp"
#include "dem/averaging/run_file.hpp"
#include "dem/case/build_case.hpp"
#include "dem/case/case_file.hpp"
#include "dem/io/run_writer.hpp"
#include "dem/simulation.hpp"
#include "synthetic_file.hpp"

namespace av = ssdrag::dem::averaging;
namespace fs = std::filesystem;
using ssdrag::dem::Vec3;

namespace {

// d_b = 5 d_s as in the paper's first case, a 6 x 6 x 8 mm stream at 0.16 (Table 1 materials and step),
// 15 ms: the largest CV (1.5 (d_s + d_b) = 4.5 mm) is immersed from about 7.5 ms to 14.5 ms.
const char* stream_case = R"(
[materials.glass]
density = 2500.0
youngs_modulus = 1.0e9
poisson_ratio = 0.2

[contact]
restitution = 0.95
friction = 0.15

[big]
material = "glass"
diameter = 2.5e-3
position = [0.0, 0.0, 0.0]

[stream]
material = "glass"
diameter = 5.0e-4
width = 6.0e-3
height = 8.0e-3
solid_fraction = 0.16
velocity = [0.0, 0.0, -0.5]
gap = 2.5e-4
seed = 3

[time]
step = 2.5e-7
end = 15.0e-3

[averaging]
window = 5.0e-4
edges = [1.0, 1.5]
sample_every = 100

[output]
force_every = 1

[domain]
margin = 1.0e-3
downstream = 4.0e-3
)";

struct StreamRun {
  std::string path;
  av::Results fine;    // sample_every = 10
  av::Results coarse;  // sample_every = 100 (the one written)
  std::vector<Vec3> force;
};

const StreamRun& stream_run() {
  static std::optional<StreamRun> run;
  if (run) return *run;
  run.emplace();
  const fs::path dir = fs::temp_directory_path() / ("ssdrag-avg-stream-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  run->path = (dir / "stream.h5").string();
  const ssdrag::dem::CaseSpec c = ssdrag::dem::parse_case(stream_case, "stream.toml");
  const ssdrag::dem::BuiltCase b = ssdrag::dem::build_case(c, 1);
  const std::optional<av::Config> cfg = av::config_from_case(c);
  if (!cfg) throw std::runtime_error("no averaging configuration");
  av::Averager coarse(*cfg);
  av::Config fine_cfg = *cfg;
  fine_cfg.options.sample_every = 10;
  av::Averager fine(fine_cfg);

  ssdrag::dem::io::RunWriter writer(ssdrag::dem::io::RunPaths::for_output(run->path), b.fixed_ids.size(),
                                    c.output.force_every);
  writer.start_fresh();
  ssdrag::dem::Simulation sim(b.setup);
  std::vector<Vec3> f(1);
  std::vector<std::size_t> n(1);
  for (std::uint64_t s = 1; s <= b.steps; ++s) {
    sim.step();
    f[0] = sim.fixed_force_N(0);
    n[0] = sim.fixed_contacts(0);
    writer.add_step(sim.time_s(), f, n);
    run->force.push_back(f[0]);
    coarse.add_step(s, f[0], n[0]);
    fine.add_step(s, f[0], n[0]);
    if (fine.sample_due(s)) {
      const ssdrag::dem::ParticleState p = sim.particles();
      fine.add_sample(s, p);
      if (coarse.sample_due(s)) coarse.add_sample(s, p);
    }
  }
  writer.flush_interval(sim.time_s());
  ssdrag::dem::io::RunMetadata meta;
  meta.case_text = c.text;
  meta.case_file = c.file;
  meta.time_step_s = c.time.step_s;
  meta.steps = b.steps;
  meta.force_every = c.output.force_every;
  meta.fixed_names = b.fixed_names;
  meta.fixed_ids = b.fixed_ids;
  ssdrag::dem::io::RunTotals totals;
  writer.finalize(meta, totals, [&](std::int64_t h5) { coarse.write(h5); });
  run->coarse = coarse.results();
  run->fine = fine.results();
  return *run;
}

void omega_is_finite_and_positive_with_steady_windows(const StreamRun& r) {
  const av::Results& a = r.coarse;
  std::size_t steady = 0;
  for (const auto s : a.steady) steady += s;
  EXPECT_GE(steady, 4u);
  for (std::size_t j = 0; j < a.cvs; ++j) {
    std::printf("CV %zu (edge %.2f (d_s+d_b)): steady omega = %.4f +- %.4f over %llu windows, <alpha_s> = %.4f\n", j,
                a.edge_rel[j], a.omega_mean[j], a.omega_sem[j],
                static_cast<unsigned long long>(a.steady_windows[j]), a.alpha_s_mean[j]);
    EXPECT_TRUE(std::isfinite(a.omega_mean[j]));
    EXPECT_GT(a.omega_mean[j], 0.0);
    EXPECT_TRUE(std::isfinite(a.omega_sem[j]));
    EXPECT_GT(a.omega_sem[j], 0.0);
    EXPECT_GT(a.alpha_s_mean[j], 0.02);
    for (std::size_t w = 0; w < a.windows; ++w) {
      if (a.steady[w] != 0) {
        EXPECT_GE(a.omega[w * a.cvs + j], 0.0) << w;  // a 0.5 ms window may see no collision
      }
    }
  }
}

void stored_window_values_agree_with_the_stored_per_step_force(const StreamRun& r) {
  const auto big = synthetic::h5_read(r.path, "/force/big");
  const auto fdem = synthetic::h5_read(r.path, "/averaging/F_dem");
  const auto fmean = synthetic::h5_read(r.path, "/averaging/force_mean");
  const auto edge = synthetic::h5_read(r.path, "/averaging/edge");
  const auto t_start = synthetic::h5_read(r.path, "/averaging/t_start");
  const auto time = synthetic::h5_read(r.path, "/force/time");
  const std::size_t m = edge.size(), w = t_start.size();
  ASSERT_EQ(big.size(), 3 * r.force.size());
  const std::size_t nt = r.coarse.window_steps;
  for (std::size_t k = 0; k < w; ++k) {
    double sum[3] = {0, 0, 0};
    for (std::size_t s = k * nt; s < (k + 1) * nt; ++s) {
      for (std::size_t a = 0; a < 3; ++a) sum[a] += big[3 * s + a];
    }
    EXPECT_NEAR(time[k * nt], t_start[k] + 2.5e-7, 1e-12);
    for (std::size_t a = 0; a < 3; ++a) {
      const double mean = sum[a] / static_cast<double>(nt);
      const double scale = std::abs(mean) + 1e-12;
      EXPECT_NEAR(fmean[3 * k + a], mean, 1e-12 * scale) << k;
      for (std::size_t j = 0; j < m; ++j) {
        const double V = edge[j] * edge[j] * edge[j];
        EXPECT_NEAR(fdem[3 * (k * m + j) + a] * V, mean, 1e-12 * scale) << k << " " << j;
      }
    }
  }
}

void sample_interval_changes_omega_by_much_less_than_its_error(const StreamRun& r) {
  for (std::size_t j = 0; j < r.coarse.cvs; ++j) {
    const double d = std::abs(r.coarse.omega_mean[j] - r.fine.omega_mean[j]);
    std::printf("CV %zu: omega(k=100) - omega(k=10) = %.2e, sem = %.2e\n", j, d, r.coarse.omega_sem[j]);
    EXPECT_LT(d, 0.25 * r.coarse.omega_sem[j]);
  }
}

void recomputation_reproduces_the_on_the_fly_result(const StreamRun& r) {
  const std::string copy = r.path + ".copy.h5";
  av::RecomputeOptions o;
  o.output = copy;
  const av::RecomputeReport rep = av::recompute_from_run_file(r.path, o);
  EXPECT_EQ(rep.source, "cv_samples");
  ASSERT_EQ(rep.results.omega.size(), r.coarse.omega.size());
  for (std::size_t k = 0; k < r.coarse.omega.size(); ++k) {
    if (!std::isfinite(r.coarse.omega[k])) continue;
    EXPECT_NEAR(rep.results.omega[k], r.coarse.omega[k], 1e-10 * std::abs(r.coarse.omega[k])) << k;
  }
  EXPECT_EQ(rep.results.steady, r.coarse.steady);
  fs::remove(copy);
}

}  // namespace

// One test: ctest runs each test in its own process, and the DEM run is done once.
TEST(Stream, SmallRealCase) {
  const StreamRun& r = stream_run();
  omega_is_finite_and_positive_with_steady_windows(r);
  stored_window_values_agree_with_the_stored_per_step_force(r);
  sample_interval_changes_omega_by_much_less_than_its_error(r);
  recomputation_reproduces_the_on_the_fly_result(r);
  // SSDRAG_KEEP_STREAM_RUN=PATH keeps the run file (for plots: tools/plot_run.py PATH -o DIR).
  if (const char* keep = std::getenv("SSDRAG_KEEP_STREAM_RUN")) fs::copy_file(r.path, keep, fs::copy_options::overwrite_existing);
  std::error_code ec;
  fs::remove_all(fs::path(r.path).parent_path(), ec);
}
