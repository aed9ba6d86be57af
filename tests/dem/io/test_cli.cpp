/// \file test_cli.cpp
/// \brief The `ssdrag-dem` program: every case-file error path exits non-zero naming the key and the file and
/// leaves no run file behind; check; run; --stop-after-steps + --resume; a real SIGKILL mid-run and resume.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <thread>

#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "../case/case_text.hpp"
#include "dem/io/run_reader.hpp"

namespace {

namespace fs = std::filesystem;
using ssdrag::dem::test::example_case;
using ssdrag::dem::test::read_text;
using ssdrag::dem::test::replace;
using ssdrag::dem::test::ScratchDir;

const std::string exe = SSDRAG_DEM_EXE;

struct Result {
  int code = -1;
  std::string output;  // stdout and stderr
};

Result run(const ScratchDir& dir, const std::string& args) {
  const std::string log = dir.file("log.txt");
  const std::string cmd = "'" + exe + "' " + args + " > '" + log + "' 2>&1";
  const int status = std::system(cmd.c_str());
  Result r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.output = read_text(log);
  return r;
}

/// No root or no setpriv: the tests of files their user may not write are skipped (root may write anything).
bool cannot_run_as_nobody() { return ::geteuid() != 0 || std::system("command -v setpriv > /dev/null") != 0; }

/// `run` as the unprivileged user nobody (setpriv; the log is written by the shell, as root).
Result run_as_nobody(const ScratchDir& dir, const std::string& args) {
  const std::string log = dir.file("nobody.txt");
  const std::string cmd =
      "setpriv --reuid=65534 --regid=65534 --clear-groups '" + exe + "' " + args + " > '" + log + "' 2>&1";
  const int status = std::system(cmd.c_str());
  return Result{WIFEXITED(status) ? WEXITSTATUS(status) : -1, read_text(log)};
}

/// The source tree (data/cases): SSDRAG_SOURCE_DIR if set, else the one this test was built from.
std::string source_dir() {
  const char* env = std::getenv("SSDRAG_SOURCE_DIR");
  return env != nullptr ? env : SSDRAG_TEST_SOURCE_DIR;
}

/// Two run files hold the same datasets, byte for byte.
void expect_same_datasets(const std::string& a, const std::string& b) {
  const ssdrag::dem::io::RunReader ra(a), rb(b);
  ASSERT_EQ(ra.datasets(), rb.datasets());
  for (const std::string& ds : ra.datasets()) EXPECT_EQ(ra.raw(ds), rb.raw(ds)) << ds;
}

void expect_no_run_files(const ScratchDir& dir, const std::string& out) {
  EXPECT_FALSE(fs::exists(dir.file(out)));
  EXPECT_FALSE(fs::exists(dir.file(out + ".partial")));
  EXPECT_FALSE(fs::exists(dir.file(out + ".spool")));
  EXPECT_FALSE(fs::exists(dir.file(fs::path(out).replace_extension(".xmf").string())));
}

struct BadCase {
  const char* name;
  std::string text;
  const char* key;  // what the message must name
};

TEST(Cli, EveryCaseErrorPathExitsNonZeroNamingKeyAndFileAndLeavesNoRunFile) {
  const std::string ok = example_case();
  const BadCase cases[] = {
      {"missing_section", replace(ok, "[time]\nstep = 2.5e-7\nend = 1.0e-3\n", ""), "[time]"},
      {"wrong_type", replace(ok, "gap = 2.5e-4", "gap = \"small\""), "stream.gap"},
      {"unknown_key", replace(ok, "friction = 0.15", "frictoin = 0.15"), "contact.frictoin"},
      {"negative_diameter", replace(ok, "diameter = 5.0e-4", "diameter = -5.0e-4"), "stream.diameter"},
      {"unreachable_fraction", replace(ok, "solid_fraction = 0.16", "solid_fraction = 0.6"), "stream.solid_fraction"},
      {"dt_too_large", replace(ok, "step = 2.5e-7", "step = 2.0e-6"), "time.step"},
      {"window_longer_than_run", replace(ok, "window = 2.5e-4", "window = 2.0e-3"), "averaging.window"},
  };
  for (const BadCase& c : cases) {
    const ScratchDir dir;
    const std::string file = dir.write(std::string(c.name) + ".toml", c.text);
    const Result r = run(dir, "run '" + file + "' -o '" + dir.file("out.h5") + "' --threads 1");
    EXPECT_EQ(r.code, 2) << c.name << ": " << r.output;
    EXPECT_NE(r.output.find(c.key), std::string::npos) << c.name << ": " << r.output;
    EXPECT_NE(r.output.find(std::string(c.name) + ".toml"), std::string::npos) << c.name << ": " << r.output;
    EXPECT_NE(r.output.find("ssdrag-dem: error:"), std::string::npos) << r.output;
    expect_no_run_files(dir, "out.h5");
    const Result chk = run(dir, "check '" + file + "'");
    EXPECT_EQ(chk.code, 2) << c.name << ": " << chk.output;
    EXPECT_NE(chk.output.find(c.key), std::string::npos) << c.name << ": " << chk.output;
  }
}

TEST(Cli, MissingCaseFileAndBadUsage) {
  const ScratchDir dir;
  const Result r = run(dir, "run /nonexistent.toml -o '" + dir.file("out.h5") + "'");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("/nonexistent.toml"), std::string::npos) << r.output;
  expect_no_run_files(dir, "out.h5");
  EXPECT_EQ(run(dir, "run").code, 2);
  const Result unknown = run(dir, "runn x.toml");
  EXPECT_EQ(unknown.code, 2);
  // Worded as ssdrag-closure and ssdrag-calibrate word it (closure/apps/unknown_command.hpp).
  EXPECT_NE(unknown.output.find("ssdrag-dem: error: unknown command 'runn' (commands: run, check, average, info; "
                                "see ssdrag-dem --help)"),
            std::string::npos)
      << unknown.output;
  // No command at all: named like the other two programs do (a command (...) is required).
  const Result none = run(dir, "");
  EXPECT_EQ(none.code, 2);
  EXPECT_NE(none.output.find("a command (run, check, average, info) is required"), std::string::npos) << none.output;
  EXPECT_EQ(run(dir, "--help").code, 0);
}

TEST(Cli, AnOutputThatIsADirectoryOrTheCaseFileIsRefusedBeforeTheRun) {
  const ScratchDir dir;
  const std::string file = dir.write("ok.toml", example_case());
  const std::string case_text = read_text(file);
  fs::create_directory(dir.file("adir"));
  const Result to_dir = run(dir, "run '" + file + "' -o '" + dir.file("adir") + "' --threads 1 -q");
  EXPECT_EQ(to_dir.code, 2) << to_dir.output;
  EXPECT_NE(to_dir.output.find("is a directory"), std::string::npos) << to_dir.output;
  EXPECT_FALSE(fs::exists(dir.file("adir.spool"))) << "refused before the run: no spool";
  EXPECT_TRUE(fs::is_empty(dir.file("adir")));

  const Result onto_case = run(dir, "run '" + file + "' -o '" + file + "' --threads 1 -q");
  EXPECT_EQ(onto_case.code, 2) << onto_case.output;
  EXPECT_NE(onto_case.output.find("is the case file"), std::string::npos) << onto_case.output;
  EXPECT_EQ(read_text(file), case_text) << "the case file must be left as it was";
  EXPECT_FALSE(fs::exists(file + ".spool"));
}

// -o naming a device or FIFO is refused before any work (a rename put a regular file in /dev/null's place); a
// link is written through, so it keeps pointing at the new file; a directory given to `average -o` is refused
// before the averaging (it was found at the final rename).
TEST(Cli, OutputsThatAreNotFilesAreRefusedAndLinksWrittenThrough) {
  const ScratchDir dir;
  const std::string file = dir.write("ok.toml", example_case());
  ASSERT_EQ(::mkfifo(dir.file("fifo").c_str(), 0600), 0);
  const Result to_fifo = run(dir, "run '" + file + "' -o '" + dir.file("fifo") + "' --threads 1 -q");
  EXPECT_EQ(to_fifo.code, 2) << to_fifo.output;
  EXPECT_NE(to_fifo.output.find("-o/--output: " + dir.file("fifo") + " is a FIFO, not a file"), std::string::npos)
      << to_fifo.output;
  EXPECT_TRUE(fs::is_fifo(dir.file("fifo")));
  EXPECT_FALSE(fs::exists(dir.file("fifo.spool")));

  ASSERT_EQ(run(dir, "run '" + file + "' -o '" + dir.file("real.h5") + "' --threads 1 -q").code, 0);
  fs::create_symlink("real.h5", dir.file("link.h5"));
  const Result in_place = run(dir, "average '" + dir.file("link.h5") + "' --window 5e-4");
  EXPECT_EQ(in_place.code, 0) << in_place.output;
  EXPECT_TRUE(fs::is_symlink(dir.file("link.h5"))) << "the link was replaced by a file";
  EXPECT_EQ(fs::read_symlink(dir.file("link.h5")), fs::path("real.h5"));
  EXPECT_NE(in_place.output.find("2 windows of 2000 steps"), std::string::npos) << in_place.output;
  EXPECT_EQ(ssdrag::dem::io::RunReader(dir.file("real.h5")).raw("/averaging/omega"),
            ssdrag::dem::io::RunReader(dir.file("link.h5")).raw("/averaging/omega"));
  EXPECT_FALSE(fs::exists(dir.file("link.h5.averaging-tmp")));

  const Result to_fifo_avg = run(dir, "average '" + dir.file("real.h5") + "' -o '" + dir.file("fifo") + "'");
  EXPECT_EQ(to_fifo_avg.code, 2) << to_fifo_avg.output;
  EXPECT_TRUE(fs::is_fifo(dir.file("fifo")));
  // -o a link to /dev/null is named as given, and where it leads
  fs::create_symlink("/dev/null", dir.file("null.h5"));
  const Result to_null = run(dir, "run '" + file + "' -o '" + dir.file("null.h5") + "' --threads 1 -q");
  EXPECT_EQ(to_null.code, 2) << to_null.output;
  EXPECT_NE(to_null.output.find("-o/--output: " + dir.file("null.h5") + " leads to '/dev/null', a character device"),
            std::string::npos) << to_null.output;
  fs::create_directory(dir.file("adir"));
  const Result to_dir = run(dir, "average '" + dir.file("real.h5") + "' -o '" + dir.file("adir") + "'");
  EXPECT_EQ(to_dir.code, 2) << to_dir.output;
  EXPECT_NE(to_dir.output.find("-o/--output: " + dir.file("adir") + " is a directory, not a file"), std::string::npos)
      << to_dir.output;
  EXPECT_EQ(to_dir.output.find("windows of"), std::string::npos) << "refused before the averaging: " << to_dir.output;
  EXPECT_TRUE(fs::is_empty(dir.file("adir")));
}

const std::string not_writable = " is not writable: Permission denied: it would be replaced; make it writable or "
                                 "choose another output";

// A run file its user may not write is not replaced by averaging in place (the rename in a writable directory
// could): the general refusal (output_target) with average's hint; averaging it into -o works (the copy took
// its read-only permissions), and -o naming another read-only file is refused without the hint. Run as an
// unprivileged user (root may write anything): skipped unless the test runs as root with setpriv.
TEST(Cli, AReadOnlyRunFileIsNotReplacedInPlaceAndAveragesIntoAnOutput) {
  if (cannot_run_as_nobody()) GTEST_SKIP() << "needs root and setpriv to run ssdrag-dem as an unprivileged user";
  const ScratchDir dir;
  const std::string file = dir.write("ok.toml", example_case());
  ASSERT_EQ(run(dir, "run '" + file + "' -o '" + dir.file("ro.h5") + "' --threads 1 -q").code, 0);
  fs::permissions(dir.file("ro.h5"), fs::perms::owner_read | fs::perms::group_read | fs::perms::others_read);
  fs::permissions(dir.path(), fs::perms::all);  // the directory writable for nobody
  const std::string before = read_text(dir.file("ro.h5"));
  const std::string window = "--window 5e-4";
  const Result in_place = run_as_nobody(dir, "average '" + dir.file("ro.h5") + "' " + window);
  EXPECT_EQ(in_place.code, 2) << in_place.output;
  EXPECT_NE(in_place.output.find("ssdrag-dem: error: " + dir.file("ro.h5") + not_writable +
                                 " (averaging in place: give -o OUT.h5)"),
            std::string::npos) << in_place.output;
  EXPECT_EQ(read_text(dir.file("ro.h5")), before);
  // -o naming the run file itself is in place too (it replaced the file)
  const Result onto_itself =
      run_as_nobody(dir, "average '" + dir.file("ro.h5") + "' " + window + " -o '" + dir.file("ro.h5") + "'");
  EXPECT_EQ(onto_itself.code, 2) << onto_itself.output;
  EXPECT_NE(onto_itself.output.find("-o/--output: " + dir.file("ro.h5") + not_writable +
                                    " (averaging in place: give -o OUT.h5)"),
            std::string::npos) << onto_itself.output;
  EXPECT_EQ(read_text(dir.file("ro.h5")), before);
  const Result into = run_as_nobody(dir, "average '" + dir.file("ro.h5") + "' " + window + " -o '" + dir.file("w.h5") + "'");
  EXPECT_EQ(into.code, 0) << into.output;
  EXPECT_NE(into.output.find("2 windows of 2000 steps"), std::string::npos) << into.output;
  // Another read-only file as -o: refused before the averaging, without the in-place hint.
  fs::copy_file(dir.file("ro.h5"), dir.file("ro2.h5"));
  const std::string other = read_text(dir.file("ro2.h5"));
  const Result onto_other =
      run_as_nobody(dir, "average '" + dir.file("w.h5") + "' " + window + " -o '" + dir.file("ro2.h5") + "'");
  EXPECT_EQ(onto_other.code, 2) << onto_other.output;
  EXPECT_NE(onto_other.output.find("ssdrag-dem: error: -o/--output: " + dir.file("ro2.h5") + not_writable + "\n"),
            std::string::npos) << onto_other.output;
  EXPECT_EQ(onto_other.output.find("windows of"), std::string::npos) << onto_other.output;
  EXPECT_TRUE(read_text(dir.file("ro2.h5")) == other) << "it was replaced";
}

// `run -o` naming a file its user may not write is refused before the run (the final rename in a writable
// directory replaced it), and so is a read-only file the run writes beside it (the XDMF file). As nobody, as
// above.
TEST(Cli, RunRefusesAnOutputItsUserMayNotWriteBeforeTheRun) {
  if (cannot_run_as_nobody()) GTEST_SKIP() << "needs root and setpriv to run ssdrag-dem as an unprivileged user";
  const ScratchDir dir;
  const std::string file = dir.write("ok.toml", example_case());
  fs::permissions(dir.path(), fs::perms::all);  // the directory writable for nobody
  const auto read_only = [&](const std::string& name) {
    (void)dir.write(name, "the user's " + name);
    fs::permissions(dir.file(name), fs::perms::owner_read | fs::perms::group_read | fs::perms::others_read);
  };
  read_only("ro.h5");
  const Result r = run_as_nobody(dir, "run '" + file + "' -o '" + dir.file("ro.h5") + "' --threads 1 -q");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("ssdrag-dem: error: -o/--output: " + dir.file("ro.h5") + not_writable), std::string::npos)
      << r.output;
  EXPECT_TRUE(read_text(dir.file("ro.h5")) == "the user's ro.h5") << "it was replaced";
  EXPECT_FALSE(fs::exists(dir.file("ro.h5.spool"))) << "refused before the run: no spool";
  read_only("b.xmf");
  const Result beside = run_as_nobody(dir, "run '" + file + "' -o '" + dir.file("b.h5") + "' --threads 1 -q");
  EXPECT_EQ(beside.code, 2) << beside.output;
  EXPECT_NE(beside.output.find("-o/--output: " + dir.file("b.xmf") + not_writable + " (a file the run writes beside " +
                               dir.file("b.h5") + ")"),
            std::string::npos) << beside.output;
  EXPECT_TRUE(read_text(dir.file("b.xmf")) == "the user's b.xmf") << "it was replaced";
  EXPECT_FALSE(fs::exists(dir.file("b.h5")));
  EXPECT_FALSE(fs::exists(dir.file("b.h5.spool")));
  // A new run file there is written as before.
  const Result ok = run_as_nobody(dir, "run '" + file + "' -o '" + dir.file("c.h5") + "' --threads 1 -q");
  EXPECT_EQ(ok.code, 0) << ok.output;
}

TEST(Cli, ResumingAfterTheCaseChangedIsAUsageError) {
  const ScratchDir dir;
  const std::string file = dir.write("ok.toml", example_case());
  const std::string args = "run '" + file + "' -o '" + dir.file("b.h5") + "' --threads 1 -q --checkpoint-every 300";
  ASSERT_EQ(run(dir, args + " --stop-after-steps 1000").code, 75);
  (void)dir.write("ok.toml", replace(example_case(), "friction = 0.15", "friction = 0.2"));
  const Result r = run(dir, args + " --resume");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("different case text"), std::string::npos) << r.output;
  EXPECT_TRUE(fs::exists(dir.file("b.h5.spool/checkpoint.bin"))) << "the checkpoint is kept for the old case";
}

TEST(Cli, AverageRefusesAWindowLongerThanTheRunAndMakesTheOutputsDirectory) {
  const ScratchDir dir;
  const std::string file = dir.write("ok.toml", example_case());
  ASSERT_EQ(run(dir, "run '" + file + "' -o '" + dir.file("a.h5") + "' --threads 1 -q").code, 0);
  const Result too_long = run(dir, "average '" + dir.file("a.h5") + "' --window 1 -o '" + dir.file("w.h5") + "'");
  EXPECT_EQ(too_long.code, 2) << too_long.output;
  // Worded as the case file's refusal (WindowLongerThanTheRunIsRefusedAlikeByCheckAndByAverage).
  EXPECT_NE(too_long.output.find("averaging: --window = 1 s (4000000 steps) is longer than the run in " +
                                 dir.file("a.h5") + " (4000 steps = 0.001 s): no window would be complete; "
                                 "choose --window in (0, 0.001] s"),
            std::string::npos)
      << too_long.output;
  EXPECT_FALSE(fs::exists(dir.file("w.h5")));
  EXPECT_FALSE(fs::exists(dir.file("w.h5.averaging-tmp")));
  const Result nested = run(dir, "average '" + dir.file("a.h5") + "' -o '" + dir.file("new/sub/e.h5") + "'");
  EXPECT_EQ(nested.code, 0) << nested.output;
  EXPECT_TRUE(ssdrag::dem::io::RunReader(dir.file("new/sub/e.h5")).has("/averaging/omega"));
  // A run of a case whose own window is too long (run without the averaging) is averaged with a shorter one.
  const std::string long_window = dir.write("long_window.toml", replace(example_case(), "window = 2.5e-4", "window = 2.0e-3"));
  ASSERT_EQ(run(dir, "run '" + long_window + "' -o '" + dir.file("lw.h5") + "' --threads 1 -q --no-averaging").code, 0);
  const Result rescued = run(dir, "average '" + dir.file("lw.h5") + "' --window 2.5e-4 -o '" + dir.file("lw2.h5") + "'");
  EXPECT_EQ(rescued.code, 0) << rescued.output;
  EXPECT_NE(rescued.output.find("4 windows of 1000 steps"), std::string::npos) << rescued.output;
}

// The two refusals of a window longer than the run - a case file's averaging.window (check, run) and a run
// file's window in `average` - name the value, the run's length in seconds and what to change, in one wording.
TEST(Cli, WindowLongerThanTheRunIsRefusedAlikeByCheckAndByAverage) {
  const ScratchDir dir;
  const std::string text = replace(example_case(), "window = 2.5e-4", "window = 2.0e-3");
  const std::string file = dir.write("long_window.toml", text);
  const auto window_at = text.begin() + static_cast<std::ptrdiff_t>(text.find("window = 2.0e-3"));
  const auto line = 1 + std::count(text.begin(), window_at, '\n');
  const std::string run_part = " (8000 steps) is longer than the run";
  const std::string length_part = " (4000 steps = 0.001 s): no window would be complete; choose ";
  const Result chk = run(dir, "check '" + file + "'");
  EXPECT_EQ(chk.code, 2) << chk.output;
  EXPECT_NE(chk.output.find(file + ":" + std::to_string(line) + ": averaging.window = 0.002 s" + run_part +
                            length_part + "averaging.window in (0, 0.001] s"),
            std::string::npos)
      << chk.output;
  // The run file of that case (run without the averaging) keeps the window: `average` without --window
  // refuses it.
  ASSERT_EQ(run(dir, "run '" + file + "' -o '" + dir.file("lw.h5") + "' --threads 1 -q --no-averaging").code, 0);
  const Result avg = run(dir, "average '" + dir.file("lw.h5") + "' -o '" + dir.file("lw2.h5") + "'");
  EXPECT_EQ(avg.code, 2) << avg.output;
  EXPECT_NE(avg.output.find("averaging: the run's averaging.window = 0.002 s" + run_part + " in " + dir.file("lw.h5") +
                            length_part + "--window in (0, 0.001] s"),
            std::string::npos)
      << avg.output;
}

TEST(Cli, CheckPrintsCountsContactTimeAndMemory) {
  const ScratchDir dir;
  const std::string file = dir.write("ok.toml", example_case());
  const Result r = run(dir, "check '" + file + "'");
  EXPECT_EQ(r.code, 0) << r.output;
  for (const char* s : {"particles:", "achieved", "contact time:", "time step:", "memory estimate:", "ok"}) {
    EXPECT_NE(r.output.find(s), std::string::npos) << s << "\n" << r.output;
  }
  // a small run file in KiB, not "~0 MiB"
  EXPECT_EQ(r.output.find("~0 MiB"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(" KiB before compression"), std::string::npos) << r.output;
  // A dense stream: checked (placed without its Monte Carlo sweeps), the sweeps the run will do reported.
  const std::string dense = dir.write("dense.toml", replace(example_case(), "solid_fraction = 0.16",
                                                            "solid_fraction = 0.45\nplacement = \"relaxed\""));
  const Result d = run(dir, "check '" + dense + "'");
  EXPECT_EQ(d.code, 0) << d.output;
  EXPECT_NE(d.output.find("achieved 0.45"), std::string::npos) << d.output;
  EXPECT_NE(d.output.find("relaxed, 200 Monte Carlo sweeps"), std::string::npos) << d.output;
}

TEST(Cli, RunStopResumeAndInfo) {
  const ScratchDir dir;
  const std::string file = dir.write("ok.toml", example_case());
  const Result a = run(dir, "run '" + file + "' -o '" + dir.file("a.h5") + "' --threads 1 --progress plain");
  ASSERT_EQ(a.code, 0) << a.output;
  EXPECT_NE(a.output.find("100.0 %"), std::string::npos) << a.output;
  EXPECT_TRUE(fs::exists(dir.file("a.xmf")));

  const std::string b = "run '" + file + "' -o '" + dir.file("b.h5") + "' --threads 1 -q --checkpoint-every 300";
  const Result stopped = run(dir, b + " --stop-after-steps 1000");
  EXPECT_EQ(stopped.code, 75) << stopped.output;
  EXPECT_FALSE(fs::exists(dir.file("b.h5")));
  const Result resumed = run(dir, b + " --resume");
  ASSERT_EQ(resumed.code, 0) << resumed.output;

  expect_same_datasets(dir.file("a.h5"), dir.file("b.h5"));

  // The averaging ran on the fly (the case has [averaging]) and can be recomputed with another window.
  EXPECT_TRUE(ssdrag::dem::io::RunReader(dir.file("a.h5")).has("/averaging/omega"));
  const Result avg = run(dir, "average '" + dir.file("a.h5") + "' --window 5e-4 -o '" + dir.file("avg.h5") + "'");
  EXPECT_EQ(avg.code, 0) << avg.output;
  EXPECT_NE(avg.output.find("windows of 2000 steps"), std::string::npos) << avg.output;
  EXPECT_EQ(ssdrag::dem::io::RunReader(dir.file("avg.h5")).dims("/averaging/omega")[0], 2U);

  const Result info = run(dir, "info '" + dir.file("a.h5") + "'");
  EXPECT_EQ(info.code, 0) << info.output;
  EXPECT_NE(info.output.find("/force/big"), std::string::npos) << info.output;
}

/// Starts a 160,000-step run on `threads` threads, sends `sig` right after its first checkpoint appeared,
/// resumes it and compares with an uninterrupted one-thread run. Returns how the first process ended.
int interrupt_and_resume(int sig, const char* threads = "1") {
  const ScratchDir dir;
  // 160,000 steps (~0.25 s with the fast engine): long enough to be signalled mid-run.
  std::string text = replace(example_case(), "end = 1.0e-3", "end = 4.0e-2");
  text = replace(text, "snapshot_times = [0.0, 5.0e-4, 1.0e-3]", "snapshot_times = [0.0, 1.0e-3, 2.5e-2, 4.0e-2]");
  const std::string file = dir.write("long.toml", text);
  const std::string ref_args = "run '" + file + "' -o '" + dir.file("ref.h5") + "' --threads 1 -q";
  EXPECT_EQ(run(dir, ref_args).code, 0);

  const std::string out = dir.file("killed.h5");
  const std::string ck = out + ".spool/checkpoint.bin";
  const pid_t pid = fork();
  if (pid == 0) {
    execl(exe.c_str(), exe.c_str(), "run", file.c_str(), "-o", out.c_str(), "--threads", threads, "-q",
          "--checkpoint-every", "7000", static_cast<char*>(nullptr));
    _exit(127);
  }
  EXPECT_GE(pid, 0);
  // Freeze it as soon as its first checkpoint appeared (the rest of the run takes ~0.2 s), then signal it:
  // the signal lands mid-run however late this process gets to run after the freeze.
  const auto t0 = std::chrono::steady_clock::now();
  while (!fs::exists(ck) && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(20)) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  kill(pid, SIGSTOP);
  kill(pid, sig);
  kill(pid, SIGCONT);
  int status = 0;
  waitpid(pid, &status, 0);
  const bool finished = WIFEXITED(status) && WEXITSTATUS(status) == 0;
  std::printf("  the run was %s\n", finished ? "finished before the signal" : "stopped mid-run");
  EXPECT_FALSE(finished) << "the run ended before the signal: lengthen the case, or this test tests nothing";
  if (!finished) {
    EXPECT_FALSE(fs::exists(out)) << "an interrupted run must leave no run file";
  }
  const Result resumed = run(dir, "run '" + file + "' -o '" + out + "' --threads " + threads +
                                      " --checkpoint-every 7000 --resume");
  EXPECT_EQ(resumed.code, 0) << resumed.output;
  if (!finished) {
    EXPECT_NE(resumed.output.find("resuming from step"), std::string::npos) << resumed.output;
  }
  expect_same_datasets(dir.file("ref.h5"), out);
  return status;
}

TEST(Cli, KilledMidRunAndResumedGivesTheSameDatasets) {
  const int status = interrupt_and_resume(SIGKILL);
  if (!WIFEXITED(status)) {
    EXPECT_EQ(WTERMSIG(status), SIGKILL);
  }
}

TEST(Cli, SigtermWritesACheckpointAndExits130) {
  const int status = interrupt_and_resume(SIGTERM);
  if (!(WIFEXITED(status) && WEXITSTATUS(status) == 0)) {
    EXPECT_TRUE(WIFEXITED(status));
    EXPECT_EQ(WEXITSTATUS(status), 130);
  }
}

TEST(Cli, SigtermOnTwoThreadsCheckpointsTheAveragingWorkersState) {
  // Two threads average on a worker thread: the checkpoint must hold everything handed to it (drained).
  const int status = interrupt_and_resume(SIGTERM, "2");
  if (!(WIFEXITED(status) && WEXITSTATUS(status) == 0)) {
    EXPECT_TRUE(WIFEXITED(status));
    EXPECT_EQ(WEXITSTATUS(status), 130);
  }
}

TEST(Cli, TwoThreadsWriteTheSameDatasetsAsOne) {
  // --threads 2 averages the samples on a worker thread while the DEM goes on; the run file must not change.
  const ScratchDir dir;
  const std::string src = source_dir();
  const std::string case_file = src + "/data/cases/small_db5.toml";
  for (const char* t : {"1", "2"}) {
    const Result r = run(dir, "run '" + case_file + "' -o '" + dir.file(std::string("t") + t + ".h5") +
                                  "' -q --threads " + t);
    ASSERT_EQ(r.code, 0) << t << ": " << r.output;
  }
  const ssdrag::dem::io::RunReader one(dir.file("t1.h5"));
  EXPECT_TRUE(one.has("/averaging/omega"));
  EXPECT_GT(one.dims("/cv_samples/step")[0], 10u);  // the worker had samples to average
  expect_same_datasets(dir.file("t1.h5"), dir.file("t2.h5"));
}

TEST(Cli, SmallDataCasesRunInSeconds) {
  const ScratchDir dir;
  const std::string src = source_dir();
  for (const char* c : {"small_db5", "small_db15_narrow", "impact_two_spheres"}) {
    const auto t0 = std::chrono::steady_clock::now();
    const Result r = run(dir, std::string("run '") + src + "/data/cases/" + c + ".toml' -o '" + dir.file(std::string(c) + ".h5") +
                                  "' --threads 1 -q");
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    EXPECT_EQ(r.code, 0) << c << ": " << r.output;
    EXPECT_TRUE(fs::exists(dir.file(std::string(c) + ".h5"))) << c;
    EXPECT_LT(s, 30.0) << c;
    std::printf("  %s: %.2f s\n", c, s);
  }
}

TEST(Cli, FastAndReferenceEnginesWriteTheSameDatasets) {
  // ssdrag-dem run --engine fast|reference: the fast path of issue 6 must reproduce the reference path bit for
  // bit through the whole program (force series, snapshots, removal totals and the on-the-fly averaging).
  const ScratchDir dir;
  const std::string src = source_dir();
  const std::string case_file = src + "/data/cases/small_db5.toml";
  for (const char* engine : {"fast", "reference"}) {
    const Result r = run(dir, "run '" + case_file + "' -o '" + dir.file(std::string(engine) + ".h5") +
                                  "' --threads 1 -q --engine " + engine);
    ASSERT_EQ(r.code, 0) << engine << ": " << r.output;
  }
  EXPECT_GT(ssdrag::dem::io::RunReader(dir.file("fast.h5")).datasets().size(), 10u);
  expect_same_datasets(dir.file("fast.h5"), dir.file("reference.h5"));
  const Result bad = run(dir, "run '" + case_file + "' -o '" + dir.file("x.h5") + "' --engine quick");
  EXPECT_EQ(bad.code, 2) << bad.output;
  EXPECT_NE(bad.output.find("quick"), std::string::npos) << bad.output;
}

}  // namespace
