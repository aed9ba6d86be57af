/// \file test_cli.cpp
/// \brief The `ssdrag-calibrate` program: exit codes of the command line (0 for --help and --version, 2 for bad
/// usage, never CLI11's own), outputs that would overwrite an input refused before any work, output directories
/// created or refused early, and a figures failure decoded.
#include <gtest/gtest.h>

#include <sys/stat.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "calibrate/calibration.hpp"
#include "helpers.hpp"
#include "ssdrag/model_file.hpp"

namespace {

namespace fs = std::filesystem;
using namespace ssdrag::calibrate;

const std::string exe = SSDRAG_CALIBRATE_EXE;

struct Result {
  int code = -1;       // exit code; -1 when killed by a signal
  std::string output;  // stdout and stderr
};

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

/// Runs ssdrag-calibrate with `args` in `dir` (relative paths are relative to it), `env` prefixed (VAR=value).
Result run(const fs::path& dir, const std::string& args, const std::string& env = "") {
  const fs::path log = dir / "cli.log";
  const std::string cmd =
      "cd '" + dir.string() + "' && " + env + " '" + exe + "' " + args + " > '" + log.string() + "' 2>&1";
  const int status = std::system(cmd.c_str());
  Result r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.output = slurp(log);
  return r;
}

/// Three small run files (one per ratio, five CV edges) in dir/runs.
void write_runs(const fs::path& dir) {
  SyntheticSpec s = test::filtered_spec(41);
  s.replicates = 1;
  s.delta_star = {1.0, 1.5, 2.0, 3.0, 4.0};
  write_synthetic_runs(s, (dir / "runs").string());
}

const std::string runs = "runs/synthetic_r5_0.h5 runs/synthetic_r10_0.h5 runs/synthetic_r15_0.h5";
const std::string quick = " --form constant --no-cv --bootstrap 0 --no-figures -q";

/// The work has not started: the data were not even read.
void expect_no_work(const Result& r) { EXPECT_EQ(r.output.find("points from"), std::string::npos) << r.output; }

/// run()'s env prefix that runs ssdrag-calibrate as nobody (root may write anything), and when it cannot.
const std::string kAsNobody = "setpriv --reuid=65534 --regid=65534 --clear-groups";
bool cannot_run_as_nobody() { return ::geteuid() != 0 || std::system("command -v setpriv > /dev/null") != 0; }

}  // namespace

// D7: command-line errors exit with 2 (README: bad usage), with CLI11's message or (an unknown command) ours;
// --help and --version with 0.
TEST(CommandLine, ExitCodesOfTheCommandLine) {
  const fs::path dir = test::scratch("cli_codes");
  Result r = run(dir, "");
  EXPECT_EQ(r.code, 2) << r.output;  // CLI11's RequiredError is 106
  EXPECT_NE(r.output.find("a command (fit, report, synthetic, forms) is required"), std::string::npos) << r.output;
  r = run(dir, "fit");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("runs is required"), std::string::npos) << r.output;
  r = run(dir, "fit nope.h5 -o x.toml");
  EXPECT_EQ(r.code, 2) << r.output;  // CLI11's ValidationError is 105
  EXPECT_NE(r.output.find("File does not exist: nope.h5"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir / "x.toml"));
  r = run(dir, "fit nope.h5 -o x.toml --rank-by best");
  EXPECT_EQ(r.code, 2) << r.output;
  r = run(dir, "fitt");
  EXPECT_EQ(r.code, 2) << r.output;
  // The word and the commands named, worded as ssdrag-dem and ssdrag-closure word it.
  EXPECT_NE(r.output.find("ssdrag-calibrate: error: unknown command 'fitt' (commands: fit, report, synthetic, forms; "
                          "see ssdrag-calibrate --help)"),
            std::string::npos)
      << r.output;
  write_runs(dir);
  r = run(dir, "fit " + runs + " -o x.toml --rank-by best");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("--rank-by: best not in {aic,aicc,bic,cv_run,cv_ratio}"), std::string::npos) << r.output;
  r = run(dir, "--help");
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("fit"), std::string::npos) << r.output;
  r = run(dir, "fit --help");
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("--rank-by"), std::string::npos) << r.output;
  // R11: --version prints the project version, as ssdrag-dem does.
  r = run(dir, "--version");
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_EQ(r.output, "ssdrag " + software_version() + "\n");
  EXPECT_NE(software_version(), "unknown");
}

// D6: an output that is an input (same path spelled otherwise, a symbolic link, the spec) is refused with exit
// code 2 before any work, naming both; the input is left as it was.
TEST(CommandLine, OutputThatIsAnInputIsRefused) {
  const fs::path dir = test::scratch("cli_clobber");
  write_runs(dir);
  const std::string before = slurp(dir / "runs/synthetic_r5_0.h5");
  ASSERT_GT(before.size(), 1000u);
  const auto expect_refused = [&](const Result& r, const std::string& output, const std::string& input) {
    EXPECT_EQ(r.code, 2) << r.output;
    EXPECT_NE(r.output.find(output), std::string::npos) << r.output;
    EXPECT_NE(r.output.find(input), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("refusing to overwrite an input"), std::string::npos) << r.output;
    expect_no_work(r);
    EXPECT_EQ(slurp(dir / "runs/synthetic_r5_0.h5"), before) << "the run file was changed";
  };
  expect_refused(run(dir, "fit " + runs + quick + " -o runs/synthetic_r5_0.h5"),
                 "-o 'runs/synthetic_r5_0.h5' is the run file 'runs/synthetic_r5_0.h5'", "");
  expect_refused(run(dir, "fit " + runs + quick + " -o runs/../runs/./synthetic_r5_0.h5"),
                 "-o 'runs/../runs/./synthetic_r5_0.h5'", "run file 'runs/synthetic_r5_0.h5'");
  expect_refused(run(dir, "fit " + runs + quick + " -o " + (dir / "runs/synthetic_r5_0.h5").string()),
                 "-o '" + (dir / "runs/synthetic_r5_0.h5").string() + "'", "run file 'runs/synthetic_r5_0.h5'");
  fs::create_symlink("runs/synthetic_r5_0.h5", dir / "link.h5");
  expect_refused(run(dir, "fit " + runs + quick + " -o link.h5"), "-o 'link.h5'", "run file 'runs/synthetic_r5_0.h5'");
  fs::create_hard_link(dir / "runs/synthetic_r5_0.h5", dir / "hard.h5");
  expect_refused(run(dir, "fit " + runs + quick + " -o hard.h5"), "-o 'hard.h5'", "run file 'runs/synthetic_r5_0.h5'");
  // The spec is an input too.
  std::ofstream(dir / "fit.toml") << "[fit]\nseed = 2\n";
  expect_refused(run(dir, "fit " + runs + quick + " --spec fit.toml -o fit.toml"), "-o 'fit.toml'",
                 "--spec file 'fit.toml'");
  EXPECT_EQ(slurp(dir / "fit.toml"), "[fit]\nseed = 2\n");
  // The report's directory, and a file in it, may not be inputs either.
  expect_refused(run(dir, "fit " + runs + quick + " -o m.toml --report runs/synthetic_r10_0.h5"),
                 "--report 'runs/synthetic_r10_0.h5'", "run file 'runs/synthetic_r10_0.h5'");
  fs::copy_file(dir / "runs/synthetic_r5_0.h5", dir / "points.csv");
  expect_refused(run(dir, "fit points.csv runs/synthetic_r10_0.h5" + quick + " -o m.toml --report ."),
                 "--report './points.csv'", "run file 'points.csv'");
  EXPECT_EQ(slurp(dir / "points.csv"), before);
  // ... and for `report`: its model file and runs.
  ASSERT_EQ(run(dir, "fit " + runs + quick + " -o m.toml").code, 0);
  const std::string model = slurp(dir / "m.toml");
  expect_refused(run(dir, "report m.toml " + runs + " --no-figures --out runs/synthetic_r5_0.h5"),
                 "--out 'runs/synthetic_r5_0.h5'", "run file 'runs/synthetic_r5_0.h5'");
  fs::create_directories(dir / "rep");
  fs::copy_file(dir / "m.toml", dir / "rep/summary.md");
  expect_refused(run(dir, "report rep/summary.md " + runs + " --no-figures --out rep"), "--out 'rep/summary.md'",
                 "model file 'rep/summary.md'");
  EXPECT_EQ(slurp(dir / "rep/summary.md"), model);
  // Two outputs that are one file: the later would replace the earlier.
  const Result both = run(dir, "fit " + runs + quick + " -o models/constant.toml --models-dir models");
  EXPECT_EQ(both.code, 2) << both.output;
  EXPECT_NE(both.output.find("--models-dir 'models/constant.toml' is also written as -o 'models/constant.toml'"),
            std::string::npos) << both.output;
  expect_no_work(both);
  EXPECT_FALSE(fs::exists(dir / "models"));
  // One directory for the report and the models is fine: no file of one is a file of the other.
  const Result shared = run(dir, "fit " + runs + quick + " -o m2.toml --report out --models-dir out --no-figures");
  EXPECT_EQ(shared.code, 0) << shared.output;
  EXPECT_TRUE(fs::exists(dir / "out/summary.md"));
  EXPECT_TRUE(fs::exists(dir / "out/constant.toml"));
}

// --models-dir holds this fit's forms only: a form's file from an earlier fit that this one did not write
// (too few points for it now) is removed, and said so; a file of that name ssdrag did not write stays.
TEST(CommandLine, ModelsDirKeepsNoEarlierFitsForm) {
  const fs::path dir = test::scratch("cli_models_dir");
  write_runs(dir);
  const std::string every = " --no-cv --bootstrap 0 --no-figures -q";
  Result r = run(dir, "fit " + runs + every + " -o m.toml --models-dir models");  // 15 points: all six forms
  ASSERT_EQ(r.code, 0) << r.output;
  ASSERT_TRUE(fs::exists(dir / "models/exp_blend_coupled.toml")) << r.output;
  const std::string two = "runs/synthetic_r5_0.h5 runs/synthetic_r10_0.h5";  // 10 points: not the 10-parameter form
  r = run(dir, "fit " + two + every + " -o m.toml --models-dir models");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_FALSE(fs::exists(dir / "models/exp_blend_coupled.toml")) << r.output;
  EXPECT_NE(r.output.find("removed models/exp_blend_coupled.toml (an earlier fit's; this one did not write "
                          "exp_blend_coupled)"),
            std::string::npos) << r.output;
  EXPECT_EQ(ssdrag::load_model(dir / "models/exp_blend.toml").provenance().points, 10u);
  // a shipped model's header is not a fit's: kept, as is a file of the user's
  for (const std::string text : {"# my notes on the coupled form\n",
                                 "# ssdrag correction model 'dense', shipped beside the default\n[model]\n"}) {
    std::ofstream(dir / "models/exp_blend_coupled.toml") << text;
    r = run(dir, "fit " + two + every + " -o m.toml --models-dir models");
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_EQ(slurp(dir / "models/exp_blend_coupled.toml"), text);
    EXPECT_EQ(r.output.find("removed"), std::string::npos) << r.output;
  }
}

// R7: -o's missing directories are created, as --report's and --models-dir's are; an output that cannot be
// written is refused before the fit, naming the option, the path and why.
TEST(CommandLine, OutputDirectoriesAreCreatedOrRefusedEarly) {
  const fs::path dir = test::scratch("cli_outdir");
  write_runs(dir);
  Result r = run(dir, "fit " + runs + quick + " -o nodir/sub/m.toml --report nodir2/rep --models-dir nodir3/models");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_EQ(ssdrag::load_model(dir / "nodir/sub/m.toml").form().name(), "constant");
  EXPECT_TRUE(fs::exists(dir / "nodir2/rep/summary.md"));
  EXPECT_EQ(ssdrag::load_model(dir / "nodir3/models/constant.toml").form().name(), "constant");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir / "nodir/sub"), fs::directory_iterator{}), 1)
      << "only the model file, no temporary";

  // Through a regular file: no directory can be made there.
  r = run(dir, "fit " + runs + quick + " -o runs/synthetic_r5_0.h5/m.toml");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("-o 'runs/synthetic_r5_0.h5/m.toml': cannot create the directory 'runs/synthetic_r5_0.h5'"),
            std::string::npos) << r.output;
  EXPECT_NE(r.output.find("synthetic_r5_0.h5' is not a directory"), std::string::npos) << r.output;
  expect_no_work(r);
  r = run(dir, "fit " + runs + quick + " -o m.toml --report runs/synthetic_r5_0.h5/rep");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("--report 'runs/synthetic_r5_0.h5/rep': cannot create the directory"), std::string::npos)
      << r.output;
  expect_no_work(r);
  EXPECT_FALSE(fs::exists(dir / "m.toml"));
  ASSERT_EQ(::mkfifo((dir / "fifo").c_str(), 0600), 0);  // a FIFO (or /dev/null): a rename would replace it
  r = run(dir, "fit " + runs + quick + " -o fifo");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("-o 'fifo': is a FIFO, not a file"), std::string::npos) << r.output;
  expect_no_work(r);
  EXPECT_TRUE(fs::is_fifo(dir / "fifo"));
  // -o a link into directories not made yet: made where the link points, the link kept
  fs::create_symlink("later/sub/m.toml", dir / "linked.toml");
  r = run(dir, "fit " + runs + quick + " -o linked.toml");
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(fs::is_symlink(dir / "linked.toml"));
  EXPECT_EQ(ssdrag::load_model(dir / "later/sub/m.toml").form().name(), "constant");
  r = run(dir, "fit " + runs + quick + " -o nodir");  // an existing directory
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("-o 'nodir': is a directory, not a file"), std::string::npos) << r.output;
  expect_no_work(r);
  r = run(dir, "synthetic -o runs/synthetic_r5_0.h5/more");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("-o 'runs/synthetic_r5_0.h5/more': cannot create the directory"), std::string::npos)
      << r.output;
}

// An output its user may not write is refused before the fit (the final rename in a writable directory replaced
// it): -o, a form's file in --models-dir and a file of --report alike. Run as nobody (root may write anything):
// skipped unless the test runs as root with setpriv.
TEST(CommandLine, OutputsItsUserMayNotWriteAreRefusedBeforeTheFit) {
  if (cannot_run_as_nobody()) GTEST_SKIP() << "needs root and setpriv to run ssdrag-calibrate as an unprivileged user";
  const fs::path dir = test::scratch("cli_read_only");
  write_runs(dir);
  fs::create_directories(dir / "models");
  fs::create_directories(dir / "rep");
  for (const fs::path& d : {dir, dir / "models", dir / "rep"}) fs::permissions(d, fs::perms::all);  // for nobody
  const auto read_only = [&](const fs::path& p) {
    std::ofstream(dir / p) << "the user's " << p.string();
    fs::permissions(dir / p, fs::perms::owner_read | fs::perms::group_read | fs::perms::others_read);
  };
  for (const char* p : {"ro.toml", "models/constant.toml", "rep/summary.md"}) read_only(p);
  const std::string why = ": is not writable: Permission denied: it would be replaced; make it writable or choose "
                          "another output";
  for (const auto& [args, message] :
       {std::pair<std::string, std::string>{" -o ro.toml", "-o 'ro.toml'" + why},
        {" -o m.toml --models-dir models", "--models-dir 'models/constant.toml'" + why},
        {" -o m.toml --report rep", "--report 'rep/summary.md'" + why}}) {
    const Result r = run(dir, "fit " + runs + quick + args, kAsNobody);
    EXPECT_EQ(r.code, 2) << args << ": " << r.output;
    EXPECT_NE(r.output.find(message), std::string::npos) << args << ": " << r.output;
    expect_no_work(r);
  }
  for (const char* p : {"ro.toml", "models/constant.toml", "rep/summary.md"}) {
    EXPECT_EQ(slurp(dir / p), std::string("the user's ") + p);
  }
  EXPECT_FALSE(fs::exists(dir / "m.toml"));
  // The same outputs made writable are replaced (nobody may write them now).
  for (const char* p : {"ro.toml", "models/constant.toml", "rep/summary.md"}) fs::permissions(dir / p, fs::perms::all);
  const Result ok = run(dir, "fit " + runs + quick + " -o ro.toml --models-dir models --report rep", kAsNobody);
  EXPECT_EQ(ok.code, 0) << ok.output;
  EXPECT_EQ(ssdrag::load_model(dir / "models/constant.toml").form().name(), "constant");
}

// synthetic -o DIR checks the run files it will write in DIR, not only DIR: a directory or FIFO where one goes is
// refused before any is written (the first, synthetic_r5_0.h5, is not there afterwards).
TEST(CommandLine, SyntheticRefusesARunFileThatIsNoFileBeforeWritingAny) {
  const fs::path dir = test::scratch("cli_synthetic_targets");
  fs::create_directories(dir / "d/synthetic_r10_0.h5");
  Result r = run(dir, "synthetic -o d");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("-o 'd/synthetic_r10_0.h5': is a directory, not a file"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir / "d/synthetic_r5_0.h5"));
  fs::create_directories(dir / "f");
  ASSERT_EQ(::mkfifo((dir / "f/synthetic_r15_0.h5").c_str(), 0644), 0);
  r = run(dir, "synthetic -o f");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("-o 'f/synthetic_r15_0.h5': is a FIFO, not a file: give the path of a file to write\n"),
            std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(dir / "f/synthetic_r5_0.h5"));
  EXPECT_FALSE(fs::exists(dir / "f/synthetic_r10_0.h5"));
}

// The same ratio twice (or two that name the same files) would write one run file twice: refused before any
// is written, naming both entries.
TEST(CommandLine, SyntheticRefusesARatioGivenTwice) {
  const fs::path dir = test::scratch("cli_synthetic_ratio_twice");
  const Result r = run(dir, "synthetic -o out --ratios 5 10 5");
  EXPECT_NE(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("synthetic: ratios 5 and 5 (entries 1 and 3 of 3) give the same run files "
                          "(synthetic_r5_0.h5, ...): give each ratio once"),
            std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(dir / "out/synthetic_r5_0.h5"));
  EXPECT_FALSE(fs::exists(dir / "out/synthetic_r10_0.h5"));
  EXPECT_EQ(run(dir, "synthetic -o out --ratios 5 10").code, 0);
}

// A run file of synthetic -o its user may not write is refused before any is written, as the other outputs
// are. Run as nobody (root may write anything): skipped unless the test runs as root with setpriv.
TEST(CommandLine, SyntheticRefusesARunFileItsUserMayNotWriteBeforeWritingAny) {
  if (cannot_run_as_nobody()) GTEST_SKIP() << "needs root and setpriv to run ssdrag-calibrate as an unprivileged user";
  const fs::path dir = test::scratch("cli_synthetic_read_only");
  fs::create_directories(dir / "out");
  for (const fs::path& d : {dir, dir / "out"}) fs::permissions(d, fs::perms::all);  // for nobody
  std::ofstream(dir / "out/synthetic_r10_0.h5") << "the user's file";
  fs::permissions(dir / "out/synthetic_r10_0.h5",
                  fs::perms::owner_read | fs::perms::group_read | fs::perms::others_read);
  const Result r = run(dir, "synthetic -o out", kAsNobody);
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("-o 'out/synthetic_r10_0.h5': is not writable: Permission denied: it would be replaced; "
                          "make it writable or choose another output"),
            std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(dir / "out/synthetic_r5_0.h5"));
  EXPECT_EQ(slurp(dir / "out/synthetic_r10_0.h5"), "the user's file");
  // Made writable, it is replaced by the run file (nobody may write it now).
  fs::permissions(dir / "out/synthetic_r10_0.h5", fs::perms::all);
  const Result ok = run(dir, "synthetic -o out", kAsNobody);
  EXPECT_EQ(ok.code, 0) << ok.output;
  EXPECT_NE(slurp(dir / "out/synthetic_r10_0.h5"), "the user's file");
  EXPECT_TRUE(fs::exists(dir / "out/synthetic_r15_0.h5"));
}

// R11: a plotting interpreter that cannot be run is reported as exit 127 and said so (std::system's raw status
// is 32512), with exit code 3; the model and tables are written.
TEST(CommandLine, FiguresFailureIsDecoded) {
  const fs::path dir = test::scratch("cli_figfail");
  write_runs(dir);
  const Result r = run(dir, "fit " + runs + " --form constant --no-cv --bootstrap 0 -q -o m.toml --report figfail",
                       "SSDRAG_PYTHON=/nonexistent/python");
  EXPECT_EQ(r.code, 3) << r.output;
  EXPECT_NE(r.output.find("failed (exit 127: the interpreter '/nonexistent/python' could not be run (not found))"),
            std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("32512"), std::string::npos) << r.output;
  EXPECT_NE(slurp(dir / "figfail/summary.md").find("exit 127: the interpreter"), std::string::npos);
  EXPECT_TRUE(fs::exists(dir / "m.toml"));
  EXPECT_TRUE(fs::exists(dir / "figfail/points.csv"));
}

// `report` says how many points the model covers, and what it does at the others only when there are others.
TEST(CommandLine, ReportNamesTheUncoveredPointsOnlyWhenThereAreSome) {
  const fs::path dir = test::scratch("cli_covers");
  write_runs(dir);
  ASSERT_EQ(run(dir, "fit " + runs + quick + " -o all.toml").code, 0);
  ASSERT_EQ(run(dir, "fit " + runs + quick + " --delta-max 2.0 -o small.toml").code, 0);  // Delta* <= 2 only
  const auto covers_line = [](const std::string& output) {
    const std::size_t at = output.find("the model covers ");
    return at == std::string::npos ? std::string() : output.substr(at, output.find('\n', at) - at);
  };
  const Result all = run(dir, "report all.toml " + runs + " --no-figures --out rep_all");
  ASSERT_EQ(all.code, 0) << all.output;
  EXPECT_EQ(covers_line(all.output), "the model covers 15 of the 15 points") << all.output;
  const Result small = run(dir, "report small.toml " + runs + " --no-figures --out rep_small");
  ASSERT_EQ(small.code, 0) << small.output;
  EXPECT_EQ(covers_line(small.output),
            "the model covers 9 of the 15 points; at the others its omega is an extrapolation or clamped to its box")
      << small.output;
}

// `report` of a model on runs of another material says so, naming both (the built-in glass model on a user's
// sand runs); on runs of its own material it says nothing of it.
TEST(CommandLine, ReportSaysWhenTheRunsAreOfAnotherMaterial) {
  const fs::path dir = test::scratch("cli_materials");
  write_runs(dir);
  SyntheticSpec sand = test::filtered_spec(41);
  sand.replicates = 1;
  sand.delta_star = {1.0, 1.5, 2.0, 3.0, 4.0};
  sand.material = "sand";
  write_synthetic_runs(sand, (dir / "sand").string());
  ASSERT_EQ(run(dir, "fit " + runs + quick + " -o glass.toml").code, 0);
  const Result own = run(dir, "report glass.toml " + runs + " --no-figures --out rep_own");
  ASSERT_EQ(own.code, 0) << own.output;
  EXPECT_EQ(own.output.find("fitted to other materials"), std::string::npos) << own.output;
  const Result other = run(dir, "report glass.toml sand/synthetic_r5_0.h5 sand/synthetic_r10_0.h5 --no-figures --out rep");
  ASSERT_EQ(other.code, 0) << other.output;
  EXPECT_NE(other.output.find("the model was fitted to other materials than these runs':\n  fitted to: big=glass{"),
            std::string::npos) << other.output;
  EXPECT_NE(other.output.find("\n  these runs: big=sand{"), std::string::npos) << other.output;
}
