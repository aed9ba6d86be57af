/// \file test_output.cpp
/// \brief calibrate/output.hpp: same_file, check_outputs and the model file writer's errors (the final path and
/// the system's reason, nothing left behind), and a report file that cannot be written.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "calibrate/calibration.hpp"
#include "calibrate/error.hpp"
#include "calibrate/output.hpp"
#include "calibrate/report.hpp"
#include "helpers.hpp"
#include "ssdrag/model_file.hpp"

namespace {

namespace fs = std::filesystem;
using namespace ssdrag::calibrate;

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

/// The message of the OutputError `f` throws ("" and a test failure when it throws none).
template <class F>
std::string output_error(F&& f) {
  try {
    f();
  } catch (const OutputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no OutputError";
  return "";
}

/// A small calibration (synthetic runs, the constant form only, no CV or bootstrap) to write out.
struct ConstantFit {
  Dataset data;
  FitSpec spec;
  Calibration cal;
};
ConstantFit constant_fit(std::uint64_t seed) {
  SyntheticSpec s = test::filtered_spec(seed);
  s.delta_star = {1.0, 2.0, 3.0};
  ConstantFit f;
  f.data = build_dataset(make_synthetic_runs(s), {});
  f.spec.forms = {"constant"};
  f.spec.bootstrap.replicates = 0;
  f.spec.cross_validation = false;
  f.cal = calibrate(f.data, f.spec);
  return f;
}

/// A small fitted model (constant form) to write.
ssdrag::CorrectionModel constant_model() {
  const ConstantFit f = constant_fit(43);
  return make_model(f.cal.best(), f.data, f.spec);
}

}  // namespace

TEST(OutputFiles, SameFileThroughOtherSpellingsAndLinks) {
  const fs::path dir = test::scratch("output_same");
  std::ofstream(dir / "a.h5") << "x";
  EXPECT_TRUE(same_file(dir / "a.h5", dir / "." / "a.h5"));
  EXPECT_TRUE(same_file(dir / "a.h5", dir / "sub" / ".." / "a.h5"));
  fs::create_symlink(dir / "a.h5", dir / "l.h5");
  EXPECT_TRUE(same_file(dir / "l.h5", dir / "a.h5"));
  EXPECT_FALSE(same_file(dir / "b.h5", dir / "a.h5"));  // b.h5 does not exist
  EXPECT_TRUE(same_file(dir / "new" / "m.toml", dir / "new" / "." / "m.toml"));  // neither exists
  EXPECT_FALSE(same_file(dir / "new" / "m.toml", dir / "new" / "n.toml"));
}

TEST(OutputFiles, CheckOutputsNamesBothPaths) {
  const fs::path dir = test::scratch("output_check");
  std::ofstream(dir / "r.h5") << "x";
  const std::string clobber = output_error([&] { check_outputs({{dir / "./r.h5", "-o"}}, {{dir / "r.h5", "run file"}}); });
  EXPECT_NE(clobber.find("-o '" + (dir / "./r.h5").string() + "' is the run file '" + (dir / "r.h5").string() + "'"),
            std::string::npos) << clobber;
  const std::string twice = output_error(
      [&] { check_outputs({{dir / "m.toml", "-o"}, {dir / "x/../m.toml", "--models-dir"}}, {}); });
  EXPECT_NE(twice.find("is also written as -o"), std::string::npos) << twice;
  // One option's own files are not compared with each other; a directory output that is a file is refused.
  EXPECT_NO_THROW(check_outputs({{dir / "rep", "--report", true}, {dir / "rep/a.csv", "--report"}}, {}));
  const std::string not_dir = output_error([&] { check_outputs({{dir / "r.h5", "--report", true}}, {}); });
  EXPECT_NE(not_dir.find("--report '" + (dir / "r.h5").string() + "': exists and is not a directory"),
            std::string::npos) << not_dir;
  EXPECT_NO_THROW(check_outputs({{dir / "a/b/c/m.toml", "-o"}}, {}));  // created when written
  EXPECT_FALSE(fs::exists(dir / "a"));                                  // but not by the check
}

// R7: the model file's writer creates missing directories, and its errors name the final path and the system's
// reason, leaving no temporary file behind.
TEST(OutputFiles, WriteModelFileCreatesDirectoriesAndSaysWhyItFails) {
  const fs::path dir = test::scratch("output_write");
  const ssdrag::CorrectionModel m = constant_model();
  write_model_file(m, dir / "new" / "sub" / "m.toml");
  EXPECT_EQ(slurp(dir / "new" / "sub" / "m.toml"), ssdrag::format_model(m));
  EXPECT_EQ(ssdrag::load_model(dir / "new" / "sub" / "m.toml").parameters()[0], m.parameters()[0]);

  std::ofstream(dir / "file") << "x";
  const fs::path under_file = dir / "file" / "m.toml";
  const std::string e1 = output_error([&] { write_model_file(m, under_file); });
  EXPECT_NE(e1.find("cannot write model file '" + under_file.string() + "'"), std::string::npos) << e1;
  EXPECT_NE(e1.find(std::strerror(ENOTDIR)), std::string::npos) << e1;  // "Not a directory"

  fs::create_directories(dir / "adir");
  const std::string e2 = output_error([&] { write_model_file(m, dir / "adir"); });
  EXPECT_NE(e2.find("cannot write model file '" + (dir / "adir").string() + "'"), std::string::npos) << e2;
  EXPECT_NE(e2.find("it is a directory, not a file"), std::string::npos) << e2;  // refused before writing
  EXPECT_TRUE(fs::is_directory(dir / "adir"));
  std::vector<std::string> entries;
  for (const auto& e : fs::directory_iterator(dir)) entries.push_back(e.path().filename().string());
  std::sort(entries.begin(), entries.end());
  EXPECT_EQ(entries, (std::vector<std::string>{"adir", "file", "new"})) << "no temporary file is left";
  EXPECT_TRUE(fs::is_empty(dir / "adir"));
}

// A report file that cannot be written: the file and the system's reason.
TEST(OutputFiles, ReportFileThatCannotBeWritten) {
  const fs::path dir = test::scratch("output_report");
  const auto [data, spec, cal] = constant_fit(42);
  fs::create_directories(dir / "rep" / "forms.csv");  // a directory where the table goes
  ReportOptions ro;
  ro.figures = false;
  const std::string e = output_error([&] { (void)write_report(dir / "rep", data, cal, spec, ro); });
  EXPECT_NE(e.find("cannot write report file " + (dir / "rep" / "forms.csv").string() + ": " + std::strerror(EISDIR)),
            std::string::npos) << e;
  // Every file it writes is in report_files (what the command line checks against its inputs).
  const fs::path ok = dir / "ok";
  const ReportStatus st = write_report(ok, data, cal, spec, ro);
  const auto listed = report_files(ok, false);
  for (const std::string& f : st.files) EXPECT_NE(std::find(listed.begin(), listed.end(), fs::path(f)), listed.end()) << f;
  EXPECT_EQ(report_files(ok, true).size(), listed.size() + 11);  // plot.log and 5 figures x (png, svg)
}
