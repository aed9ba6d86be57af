/// \file test_resume.cpp
/// \brief With the engine: a run stopped as if killed at various steps and resumed gives the same datasets,
/// bit for bit, as an uninterrupted run; the run file holds what issue 3 asks for.
#include "dem/io/run_driver.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <numbers>

#include "../case/case_text.hpp"
#include "dem/case/case_file.hpp"
#include "dem/io/run_reader.hpp"
#include "dem/io/run_writer.hpp"

namespace ssdrag::dem::io {
namespace {

namespace fs = std::filesystem;

/// The example with a small stream: 4000 steps, ~70 particles, a second fixed particle.
std::string tiny_case(std::uint64_t force_every) {
  std::string t = test::example_case();
  t = test::replace(t, "force_every = 1 ", "force_every = " + std::to_string(force_every) + " ");
  t = test::replace(t, "snapshot_times = [0.0, 5.0e-4, 1.0e-3]", "snapshot_times = [0.0, 3.3e-4, 5.0e-4, 1.0e-3]\ncheckpoint_every = 500");
  t += "\n[[particles]]\nmaterial = \"glass\"\ndiameter = 1.0e-3\nposition = [1.0e-3, 0.0, 2.2e-3]\nfixed = true\n";
  return t;
}

RunOptions options(const std::string& case_path, const std::string& out, int threads) {
  RunOptions o;
  o.case_path = case_path;
  o.output_path = out;
  o.threads = threads;
  o.progress = ProgressMode::none;
  o.log = nullptr;
  return o;
}

void expect_same_datasets(const std::string& a_path, const std::string& b_path) {
  const RunReader a(a_path), b(b_path);
  const auto names = a.datasets();
  ASSERT_EQ(names, b.datasets());
  for (const std::string& ds : names) EXPECT_EQ(a.raw(ds), b.raw(ds)) << ds << " differs";
  EXPECT_EQ(a.string_attribute("/", "case_toml"), b.string_attribute("/", "case_toml"));
}

struct ResumeCase {
  std::uint64_t force_every;
  int threads;
};

class Resume : public ::testing::TestWithParam<ResumeCase> {};

TEST_P(Resume, StoppedAndResumedEqualsUninterrupted) {
  const test::ScratchDir dir;
  const auto [every, threads] = GetParam();
  const std::string case_path = dir.write("tiny.toml", tiny_case(every));
  const std::string ref = dir.file("ref.h5");
  const RunReport r0 = run_case(options(case_path, ref, threads));
  ASSERT_EQ(r0.result, RunResult::completed);
  ASSERT_EQ(r0.last_step, 4000U);
  // 1: before the first checkpoint; 500: right at one; 1370: between; 3999: just before the end.
  for (const std::uint64_t stop : {1ULL, 500ULL, 1370ULL, 3999ULL}) {
    const std::string out = dir.file("run_" + std::to_string(stop) + ".h5");
    RunOptions o = options(case_path, out, threads);
    o.stop_after_steps = stop;
    const RunReport r1 = run_case(o);
    ASSERT_EQ(r1.result, RunResult::stopped) << stop;
    EXPECT_FALSE(fs::exists(out)) << "a stopped run must leave no run file";
    EXPECT_TRUE(fs::exists(RunPaths::for_output(out).checkpoint));
    o.stop_after_steps = 0;
    o.resume = true;
    const RunReport r2 = run_case(o);
    ASSERT_EQ(r2.result, RunResult::completed) << stop;
    EXPECT_EQ(r2.first_step, stop / 500 * 500) << "resumes from the last checkpoint";
    EXPECT_FALSE(fs::exists(RunPaths::for_output(out).spool_dir));
    expect_same_datasets(ref, out);
  }
}

INSTANTIATE_TEST_SUITE_P(ForceEveryAndThreads, Resume,
                         ::testing::Values(ResumeCase{1, 1}, ResumeCase{7, 1}, ResumeCase{1, 2}),
                         [](const auto& param_info) {
                           return "every" + std::to_string(param_info.param.force_every) + "_threads" +
                                  std::to_string(param_info.param.threads);
                         });

TEST(RunCase, RunFileContents) {
  const test::ScratchDir dir;
  const std::string case_path = dir.write("tiny.toml", tiny_case(1));
  const std::string out = dir.file("tiny.h5");
  (void)run_case(options(case_path, out, 1));
  const RunReader r(out);
  EXPECT_EQ(r.string_attribute("/", "case_toml"), tiny_case(1));
  EXPECT_EQ(r.string_attribute("/", "software_version"), software_version());
  EXPECT_EQ(r.string_attribute("/", "created").size(), 20U);
  // The stored case text parses back to the same case.
  const CaseSpec c = parse_case(r.string_attribute("/", "case_toml"), "stored");
  EXPECT_EQ(c.stream->solid_fraction, 0.16);

  EXPECT_EQ(r.dims("/force/time"), (std::vector<std::size_t>{4000}));
  EXPECT_EQ(r.dims("/force/big"), (std::vector<std::size_t>{4000, 3}));
  EXPECT_EQ(r.dims("/force/fixed"), (std::vector<std::size_t>{4000, 2, 3}));
  EXPECT_EQ(r.dims("/force/contacts"), (std::vector<std::size_t>{4000}));
  const std::vector<double> t = r.doubles("/force/time");
  EXPECT_DOUBLE_EQ(t.front(), 2.5e-7);
  EXPECT_DOUBLE_EQ(t.back(), 1.0e-3);
  EXPECT_EQ(r.members("/snapshots"), (std::vector<std::string>{"0", "1", "2", "3"}));
  EXPECT_DOUBLE_EQ(r.double_attribute("/snapshots/1", "time"), 1320 * 2.5e-7);  // 3.3e-4 s rounded to a step
  const std::vector<std::uint64_t> ids = r.u64s("/snapshots/0/id");
  for (std::size_t i = 0; i < ids.size(); ++i) EXPECT_EQ(ids[i], i);
  EXPECT_GT(r.doubles("/particles/initial_solid_fraction")[0], 0.15);
  EXPECT_EQ(r.dims("/particles/removed_momentum"), (std::vector<std::size_t>{3}));

  // Momentum balance: impulse on the fixed particles = - momentum change of the free ones (removed included),
  // to the time-integration rule's rounding (the per-step force is the end-of-step force).
  const std::vector<double> fixed = r.doubles("/force/fixed");
  double impulse_z = 0.0;
  for (std::size_t i = 0; i < 4000; ++i) impulse_z += (fixed[6 * i + 2] + fixed[6 * i + 5]) * 2.5e-7;
  const auto momentum_z = [&r](const std::string& s) {
    const auto v = r.doubles(s + "/velocity"), d = r.doubles(s + "/diameter"), rho = r.doubles(s + "/density");
    double pz = 0.0;
    for (std::size_t i = 0; i < d.size(); ++i) pz += rho[i] * std::numbers::pi / 6.0 * d[i] * d[i] * d[i] * v[3 * i + 2];
    return pz;
  };
  const double dp = momentum_z("/snapshots/3") + r.doubles("/particles/removed_momentum")[2] - momentum_z("/snapshots/0");
  EXPECT_GT(std::abs(impulse_z), 0.0) << "the stream should hit the big particle";
  EXPECT_NEAR(impulse_z, -dp, 1e-3 * std::abs(impulse_z));
  EXPECT_TRUE(fs::exists(dir.file("tiny.xmf")));
}

TEST(RunCase, ResumeRefusesAChangedCase) {
  const test::ScratchDir dir;
  const std::string case_path = dir.write("tiny.toml", tiny_case(1));
  RunOptions o = options(case_path, dir.file("x.h5"), 1);
  o.stop_after_steps = 600;
  (void)run_case(o);
  (void)dir.write("tiny.toml", tiny_case(2));
  o.stop_after_steps = 0;
  o.resume = true;
  EXPECT_THROW((void)run_case(o), ssdrag::InvalidArgument);  // a usage error: exit 2 in ssdrag-dem
  EXPECT_FALSE(fs::exists(dir.file("x.h5")));
}

}  // namespace
}  // namespace ssdrag::dem::io
