/// \file test_cli_messages.cpp
/// \brief `ssdrag-dem`'s messages of a user walkthrough: [averaging] values refused with FILE:LINE, key, value
/// and allowed range; check's averaging line and notes; stdout flushed for a killed run's log; readable CLI
/// refusals and help texts; `average` naming the CV edges it has and was asked for.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <thread>

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include "../case/case_text.hpp"

namespace {

namespace fs = std::filesystem;
using ssdrag::dem::test::example_case;
using ssdrag::dem::test::read_text;
using ssdrag::dem::test::replace;
using ssdrag::dem::test::ScratchDir;

const std::string exe = SSDRAG_DEM_EXE;

struct Result {
  int code = -1;
  std::string out, err;
  [[nodiscard]] std::string both() const { return out + err; }
};

Result run(const ScratchDir& dir, const std::string& args) {
  const std::string out = dir.file("stdout.txt"), err = dir.file("stderr.txt");
  const std::string cmd = "'" + exe + "' " + args + " > '" + out + "' 2> '" + err + "'";
  const int status = std::system(cmd.c_str());
  Result r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = read_text(out);
  r.err = read_text(err);
  return r;
}

/// "FILE:LINE: " of the first line of `text` holding `what`.
std::string at(const std::string& file, const std::string& text, const std::string& what) {
  const auto pos = text.find(what);
  EXPECT_NE(pos, std::string::npos) << "test bug: '" << what << "' not in the case text";
  const auto line = 1 + std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(pos), '\n');
  return file + ":" + std::to_string(line) + ": ";
}

/// `check` and `run` both refuse `text` (exit 2, no run file) with `message` on stderr.
void expect_refused(const std::string& name, const std::string& text, const std::string& message) {
  const ScratchDir dir;
  const std::string file = dir.write(name, text);
  std::string expected = message;
  if (const auto p = expected.find("FILE"); p != std::string::npos) expected.replace(p, 4, file);
  const Result chk = run(dir, "check '" + file + "'");
  EXPECT_EQ(chk.code, 2) << chk.both();
  EXPECT_NE(chk.err.find(expected), std::string::npos) << "expected: " << expected << "\ngot: " << chk.err;
  const Result r = run(dir, "run '" + file + "' -o '" + dir.file("out.h5") + "' --threads 1 -q");
  EXPECT_EQ(r.code, 2) << r.both();
  EXPECT_NE(r.err.find(expected), std::string::npos) << "expected: " << expected << "\ngot: " << r.err;
  EXPECT_FALSE(fs::exists(dir.file("out.h5")));
}

const std::string window_line = "window = 2.5e-4";

TEST(CliMessages, WindowShorterThanOneStepIsRefusedAndCheckPrintsTheWindowInSteps) {
  const std::string text = replace(example_case(), window_line, "window = 1e-7");
  expect_refused("short.toml", text,
                 at("FILE", text, "window = 1e-7") + "averaging.window = 1e-07 s is shorter than one time step "
                 "(time.step = 2.5e-07 s): allowed range >= 2.5e-07 s (windows are whole time steps");
  const ScratchDir dir;
  const Result ok = run(dir, "check '" + dir.write("ok.toml", example_case()) + "'");
  EXPECT_EQ(ok.code, 0) << ok.both();
  EXPECT_NE(ok.out.find("4 windows of 0.00025 s = 1000 steps (rounded to whole time steps), CV samples every 100 steps"),
            std::string::npos)
      << ok.out;
}

TEST(CliMessages, SampleEveryLargerThanAWindowIsRefused) {
  // window 2.5e-5 s = 100 steps
  const std::string text = replace(example_case(), window_line, "window = 2.5e-5\nsample_every = 101");
  expect_refused("every.toml", text,
                 at("FILE", text, "sample_every = 101") + "averaging.sample_every = 101 steps is larger than one "
                 "window (averaging.window = 2.5e-05 s = 100 steps): windows would hold no CV sample (omega NaN); "
                 "allowed range [1, 100] steps");
  // The default (100) against a window of 80 steps: named as the default, at the window's line.
  const std::string text2 = replace(example_case(), window_line, "window = 2.0e-5");
  expect_refused("default_every.toml", text2,
                 at("FILE", text2, "window = 2.0e-5") + "averaging.sample_every (the default) = 100 steps is larger "
                 "than one window (averaging.window = 2e-05 s = 80 steps)");
  // As many steps as the window is allowed.
  const ScratchDir dir;
  const std::string same = dir.write("same.toml", replace(example_case(), window_line, "window = 2.5e-5\nsample_every = 100"));
  EXPECT_EQ(run(dir, "check '" + same + "'").code, 0);
}

TEST(CliMessages, AveragingKeyErrorsNameFileLineKeyValueAndRange) {
  const std::string ok = example_case();
  struct Bad {
    std::string name, text, line_of, message;
  };
  const Bad bad[] = {
      {"every0.toml", replace(ok, window_line, window_line + "\nsample_every = 0"), "sample_every = 0",
       "averaging.sample_every = 0 is outside the allowed range (an integer >= 1)"},
      {"norm.toml", replace(ok, window_line, window_line + "\nnormalization = \"mass\""), "normalization",
       "averaging.normalization = 'mass': allowed \"volume\" (the default) or \"contacts\""},
      {"tol.toml", replace(ok, window_line, window_line + "\nsteady_tolerance = -1"), "steady_tolerance",
       "averaging.steady_tolerance = -1 is outside the allowed range (0, inf)"},
      {"tol_type.toml", replace(ok, window_line, window_line + "\nsteady_tolerance = \"x\""), "steady_tolerance",
       "averaging.steady_tolerance = 'x': expected a number in (0, inf)"},
      {"edges.toml", replace(ok, "edges = [1.0, 1.25, 1.5, 2.0, 2.5, 3.0]", "edges = [0.5, 1.0]"), "edges = [0.5",
       "averaging.edges = [0.5, 1]: the smallest edge 0.5 (x (d_s + d_b) = 0.0015 m) is smaller than the big "
       "particle (d_b = 0.0025 m): allowed range for the smallest edge >= d_b / (d_s + d_b) = 0.8333333333 "
       "(x (d_s + d_b) = 0.0025 m = d_b;"},
  };
  for (const Bad& b : bad) {
    SCOPED_TRACE(b.name);
    expect_refused(b.name, b.text, at("FILE", b.text, b.line_of) + b.message);
  }
}

TEST(CliMessages, CheckPrintsTheSummaryToStdoutAndAnErrorAfterItToStderr) {
  // The averaging is checked after the summary is printed: stdout has it, stderr the error, the exit is 2.
  const ScratchDir dir;
  const std::string file = dir.write("long.toml", replace(example_case(), window_line, "window = 2.0e-3"));
  const Result r = run(dir, "check '" + file + "'");
  EXPECT_EQ(r.code, 2) << r.both();
  EXPECT_NE(r.out.find("case " + file), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("error"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("ok:"), std::string::npos) << r.out;
  EXPECT_NE(r.err.find("ssdrag-dem: error: " + file), std::string::npos) << r.err;
}

TEST(CliMessages, AKilledRunsLogHoldsItsSummary) {
  // stdout to a file is block-buffered: the summary must be flushed, or a SIGKILL loses it.
  const ScratchDir dir;
  const std::string file = dir.write("long.toml", replace(example_case(), "end = 1.0e-3", "end = 4.0e-2"));
  const std::string out = dir.file("killed.h5"), log = dir.file("log.txt");
  const std::string ck = out + ".spool/checkpoint.bin";
  const pid_t pid = fork();
  if (pid == 0) {
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ::dup2(fd, 1);
    execl(exe.c_str(), exe.c_str(), "run", file.c_str(), "-o", out.c_str(), "--threads", "1", "--progress", "none",
          static_cast<char*>(nullptr));
    _exit(127);
  }
  ASSERT_GE(pid, 0);
  // The first checkpoint is written after the summary was printed.
  const auto t0 = std::chrono::steady_clock::now();
  while (!fs::exists(ck) && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(20)) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  kill(pid, SIGKILL);
  int status = 0;
  waitpid(pid, &status, 0);
  EXPECT_TRUE(WIFSIGNALED(status)) << "the run ended before the kill: lengthen the case";
  const std::string text = read_text(log);
  EXPECT_NE(text.find("case " + file), std::string::npos) << "log: '" << text << "'";
  EXPECT_NE(text.find("memory estimate:"), std::string::npos) << "log: '" << text << "'";
}

TEST(CliMessages, ResumeNoteSaysOneThread) {
  const ScratchDir dir;
  const std::string file = dir.write("ok.toml", example_case());
  const std::string args = "run '" + file + "' -o '" + dir.file("b.h5") + "' --progress none --checkpoint-every 300";
  ASSERT_EQ(run(dir, args + " --threads 1 --stop-after-steps 1000").code, 75);
  const Result r = run(dir, args + " --threads 2 --resume");
  EXPECT_EQ(r.code, 0) << r.both();
  EXPECT_NE(r.out.find("the run was started with 1 thread and resumes with 2"), std::string::npos) << r.out;
}

TEST(CliMessages, ReadableOptionRefusalsAndHelpTexts) {
  const ScratchDir dir;
  const Result w = run(dir, "average x.h5 --window -1");
  EXPECT_EQ(w.code, 2);
  EXPECT_NE(w.err.find("--window: -1 s must be > 0"), std::string::npos) << w.err;
  EXPECT_EQ(w.err.find("1797693"), std::string::npos) << w.err;
  const Result t = run(dir, "average x.h5 --steady-tolerance 0");
  EXPECT_NE(t.err.find("--steady-tolerance: 0 must be > 0"), std::string::npos) << t.err;
  const Result e = run(dir, "average x.h5 --sample-every 0");
  EXPECT_NE(e.err.find("--sample-every: 0 steps must be an integer >= 1"), std::string::npos) << e.err;
  // unsigned options took -1 as 2^64 - 1 (--steady-trim -1 gave every CV NaN with exit 0); "5.0" is no integer
  for (const auto& [args, message] : {std::pair<std::string, std::string>{"--steady-trim -1", "--steady-trim: -1 windows must be an integer >= 0"},
                                      {"--block-min 1", "--block-min: 1 blocks must be an integer >= 2"},
                                      {"--sample-every 5.0", "--sample-every: 5.0 steps must be an integer >= 1"}}) {
    const Result bad = run(dir, "average x.h5 " + args);
    EXPECT_EQ(bad.code, 2) << args;
    EXPECT_NE(bad.err.find(message), std::string::npos) << bad.err;
  }

  const Result top = run(dir, "--help"), r = run(dir, "run --help"), c = run(dir, "check --help"),
               a = run(dir, "average --help");
  for (const Result* h : {&top, &r, &c}) {
    EXPECT_EQ(h->code, 0);
    EXPECT_NE(h->out.find("SI units"), std::string::npos) << h->out;
  }
  EXPECT_EQ(c.out.find("only recorded"), std::string::npos) << c.out;
  EXPECT_NE(a.out.find("relative steady-period tolerance"), std::string::npos) << a.out;
}

TEST(CliMessages, AverageNamesTheStoredAndTheAskedEdgesAndRefusesAllNaN) {
  const ScratchDir dir;
  const std::string file = dir.write("ok.toml", example_case());
  ASSERT_EQ(run(dir, "run '" + file + "' -o '" + dir.file("a.h5") + "' --threads 1 -q").code, 0);
  const Result s = run(dir, "average '" + dir.file("a.h5") + "' --edges 1,1.5 --source samples -o '" +
                                dir.file("s.h5") + "'");
  EXPECT_NE(s.code, 0) << s.both();
  EXPECT_NE(s.err.find("/cv_samples holds the CV edges 1, 1.25, 1.5, 2, 2.5, 3 (x (d_s + d_b)), not the 1, 1.5 "
                       "asked for: give --edges 1,1.25,1.5,2,2.5,3 for the CV samples, or --source snapshots"),
            std::string::npos)
      << s.err;
  // Automatic: the 3 snapshots of this run give no steady omega: an error, not a table of NaN with exit 0.
  const Result a = run(dir, "average '" + dir.file("a.h5") + "' --edges 1,1.5 -o '" + dir.file("n.h5") + "'");
  EXPECT_EQ(a.code, 2) << a.both();
  EXPECT_NE(a.err.find("averaging: the CV edges asked for (1, 1.5) are not those of /cv_samples (1, 1.25, 1.5, 2, "
                       "2.5, 3), and the 3 snapshots of " + dir.file("a.h5") + " give no CV a finite omega (steady "
                       "mean) either"),
            std::string::npos)
      << a.err;
  EXPECT_NE(a.err.find("give --edges 1,1.25,1.5,2,2.5,3 to use /cv_samples"), std::string::npos) << a.err;
  // Asked for explicitly, the snapshots give their table (of NaN), as before.
  const Result snap = run(dir, "average '" + dir.file("a.h5") + "' --edges 1,1.5 --source snapshots -o '" +
                                   dir.file("n2.h5") + "'");
  EXPECT_EQ(snap.code, 0) << snap.both();
  EXPECT_EQ(a.out.find("nan"), std::string::npos) << a.out;
  EXPECT_FALSE(fs::exists(dir.file("n.h5")));
  // A window shorter than one time step is refused here too.
  const Result w = run(dir, "average '" + dir.file("a.h5") + "' --window 1e-7 -o '" + dir.file("w.h5") + "'");
  EXPECT_EQ(w.code, 2) << w.both();
  EXPECT_NE(w.err.find("--window = 1e-07 s is shorter than one time step of the run in"), std::string::npos) << w.err;
  // And a sampling interval longer than the window.
  const Result e = run(dir, "average '" + dir.file("a.h5") + "' --window 2.5e-5 --sample-every 200 -o '" +
                                dir.file("e.h5") + "'");
  EXPECT_EQ(e.code, 2) << e.both();
  EXPECT_NE(e.err.find("--sample-every = 200 steps is larger than one window (--window = 2.5e-05 s = 100 steps)"),
            std::string::npos)
      << e.err;
}

// average's --edges are typed in units of d_s + d_b (its help, dem/README.md): refused in that unit and the
// case file's wording, the range in both units; --sample-every is refused with its range and that it must be a
// multiple of the stored interval (the stored samples can be thinned, not made).
TEST(CliMessages, AverageRefusesEdgesInTheirUnitAndSampleEveryWithItsInterval) {
  const ScratchDir dir;
  const std::string file = dir.write("ok.toml", example_case());
  ASSERT_EQ(run(dir, "run '" + file + "' -o '" + dir.file("a.h5") + "' --threads 1 -q").code, 0);
  const auto refusal = [&](const std::string& args) {
    const Result r = run(dir, "average '" + dir.file("a.h5") + "' " + args + " -o '" + dir.file("o.h5") + "'");
    EXPECT_EQ(r.code, 2) << args << ": " << r.both();
    EXPECT_FALSE(fs::exists(dir.file("o.h5"))) << args;
    return r.err;
  };
  // d_s + d_b = 3 mm, d_b = 2.5 mm
  EXPECT_EQ(refusal("--edges 0.5,1"),
            "ssdrag-dem: error: averaging: --edges = 0.5,1: the smallest edge 0.5 (x (d_s + d_b) = 0.0015 m) is "
            "smaller than the big particle (d_b = 0.0025 m): allowed range for the smallest edge >= d_b / (d_s + d_b) "
            "= 0.8333333333 (x (d_s + d_b) = 0.0025 m = d_b; the smallest CV must contain the big particle; the paper "
            "starts at 1)\n");
  EXPECT_EQ(refusal("--edges=-1,1"), "ssdrag-dem: error: averaging: --edges = -1,1: the edge -1 is outside the allowed "
                                     "range (0, inf) (units of d_s + d_b)\n");
  EXPECT_EQ(refusal("--edges 1,1"), "ssdrag-dem: error: averaging: --edges = 1,1: must be strictly increasing\n");
  // stored every 100 steps; windows of 1000 steps
  EXPECT_EQ(refusal("--sample-every 150"),
            "ssdrag-dem: error: averaging: --sample-every = 150 steps is not a multiple of the stored interval 100 "
            "steps of /cv_samples: allowed range [1, 1000] steps, a multiple of the stored interval 100\n");
  EXPECT_NE(refusal("--window 2.5e-5 --sample-every 200")
                .find("--sample-every = 200 steps is larger than one window (--window = 2.5e-05 s = 100 steps): "
                      "windows would hold no CV sample (omega NaN); allowed range [1, 100] steps, a multiple of the "
                      "stored interval 100\n"),
            std::string::npos);
  // a window shorter than the stored interval: no --sample-every would do
  EXPECT_NE(refusal("--window 1.25e-5")
                .find("the run's averaging.sample_every = 100 steps is larger than one window (--window = 1.25e-05 s "
                      "= 50 steps): windows would hold no CV sample (omega NaN); no multiple of the stored interval "
                      "100 steps fits in one window (50 steps): choose --window >= 100 steps (2.5e-05 s), or "
                      "--source snapshots\n"),
            std::string::npos);
  EXPECT_EQ(run(dir, "average '" + dir.file("a.h5") + "' --sample-every 200 -o '" + dir.file("o.h5") + "'").code, 0);
}

TEST(CliMessages, CheckNotesTheCvsWiderThanTheStream) {
  const ScratchDir dir;
  // d_s + d_b = 3 mm; the stream is 3 mm wide: every edge is above 0.9 x 3 mm, the limit of the shipped fit specs.
  const Result r = run(dir, "check '" + dir.write("ok.toml", example_case()) + "'");
  EXPECT_EQ(r.code, 0) << r.both();
  EXPECT_NE(r.out.find("note: CV edges 1 (3 mm), 1.25 (3.75 mm), 1.5 (4.5 mm), 2 (6 mm), 2.5 (7.5 mm), 3 (9 mm) "
                       "(x (d_s + d_b)) are wider than 0.9 x the stream (stream.width = 3 mm): the stream does not "
                       "fill those CVs"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("max_edge_over_stream_width = 0.9"), std::string::npos) << r.out;
  const Result wide = run(dir, "check '" + dir.write("wide.toml", replace(example_case(), "width = 3.0e-3", "width = 1.0e-2")) + "'");
  EXPECT_EQ(wide.code, 0) << wide.both();
  EXPECT_EQ(wide.out.find("wider than the stream"), std::string::npos) << wide.out;
}

}  // namespace
