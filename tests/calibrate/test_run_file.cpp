#include <gtest/gtest.h>
#include <hdf5.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <sstream>
#include <fstream>

#include "calibrate/error.hpp"
#include "calibrate/run_file.hpp"
#include "helpers.hpp"

using namespace ssdrag::calibrate;

namespace {

RunData one_run() {
  SyntheticSpec s = test::filtered_spec(3);
  s.ratios = {10.0};
  s.replicates = 1;
  return make_synthetic_runs(s).front();
}

void add_case_group(const std::string& path, double ds, double db) {
  const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  const hid_t g = H5Gcreate2(f, "/case", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  const hid_t sp = H5Screate(H5S_SCALAR);
  for (auto [name, v] : {std::pair{"d_s", ds}, std::pair{"d_b", db}}) {
    const hid_t a = H5Acreate2(g, name, H5T_IEEE_F64LE, sp, H5P_DEFAULT, H5P_DEFAULT);
    H5Awrite(a, H5T_NATIVE_DOUBLE, &v);
    H5Aclose(a);
  }
  H5Sclose(sp);
  H5Gclose(g);
  H5Fclose(f);
}

void delete_link(const std::string& path, const char* name) {
  const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  H5Ldelete(f, name, H5P_DEFAULT);
  H5Fclose(f);
}

void set_edge_units(const std::string& path, const char* units) {
  const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  const hid_t d = H5Dopen2(f, "/averaging/edge", H5P_DEFAULT);
  H5Adelete(d, "units");
  const hid_t t = H5Tcopy(H5T_C_S1);
  H5Tset_size(t, std::strlen(units) + 1);
  const hid_t sp = H5Screate(H5S_SCALAR);
  const hid_t a = H5Acreate2(d, "units", t, sp, H5P_DEFAULT, H5P_DEFAULT);  // fixed-length string this time
  H5Awrite(a, t, units);
  H5Aclose(a);
  H5Sclose(sp);
  H5Tclose(t);
  H5Dclose(d);
  H5Fclose(f);
}

}  // namespace

TEST(RunFile, EdgeUnits) {
  const auto dir = test::scratch("edge_units");
  RunData run = one_run();
  const std::vector<double> dstar{1.0, 1.25, 1.5, 2.0, 2.5, 3.0, 4.0, 5.0};
  run.edge_m = dstar;  // stored as Delta*, as a writer in units of d_s + d_b would
  const std::string path = (dir / "run.h5").string();
  write_run_file(run, path);
  try {
    (void)read_run_file(path);  // units say "m": Delta* = 1 m / 5.5 mm is implausible
    FAIL() << "expected DataError";
  } catch (const DataError& e) {
    EXPECT_NE(std::string(e.what()).find("implausible"), std::string::npos) << e.what();
  }
  set_edge_units(path, "d_s+d_b");
  const RunData back = read_run_file(path);
  for (std::size_t e = 0; e < dstar.size(); ++e) EXPECT_NEAR(back.delta_star(e), dstar[e], 1e-12);
  set_edge_units(path, "mm");
  EXPECT_THROW((void)read_run_file(path), DataError);
}

TEST(RunFile, RoundTripThroughCaseText) {
  const auto dir = test::scratch("roundtrip");
  const RunData run = one_run();
  const std::string path = (dir / "run.h5").string();
  RunWriteOptions opt;
  opt.diameter_attributes = false;
  write_run_file(run, path, opt);
  const RunData back = read_run_file(path);
  EXPECT_NE(back.metadata_source.find("case TOML"), std::string::npos);
  EXPECT_DOUBLE_EQ(back.d_small_m, run.d_small_m);
  EXPECT_DOUBLE_EQ(back.d_big_m, run.d_big_m);
  EXPECT_DOUBLE_EQ(back.ratio(), 10.0);
  EXPECT_EQ(back.edge_m, run.edge_m);
  EXPECT_EQ(back.steady, run.steady);
  EXPECT_EQ(back.omega, run.omega);
  EXPECT_EQ(back.alpha_s, run.alpha_s);
  EXPECT_EQ(back.omega_mean, run.omega_mean);
  EXPECT_EQ(back.omega_sem, run.omega_sem);
  EXPECT_EQ(back.alpha_s_mean, run.alpha_s_mean);
  EXPECT_EQ(back.case_text, run.case_text);
  EXPECT_EQ(back.case_hash, run.case_hash);
  EXPECT_NE(back.materials.find("glass"), std::string::npos);
  EXPECT_NE(back.materials.find("density"), std::string::npos);
  ASSERT_TRUE(back.stream_width_m.has_value());
  EXPECT_DOUBLE_EQ(*back.stream_width_m, 0.02);  // [stream].width of the synthetic case text
}

TEST(RunFile, StreamWidthFromTheCaseTextWhereverTheDiametersCameFrom) {
  const auto dir = test::scratch("width_attr");
  const RunData run = one_run();  // with case text
  const std::string path = (dir / "run.h5").string();
  write_run_file(run, path);  // root attributes d_s, d_b and materials as well
  const RunData back = read_run_file(path);
  EXPECT_NE(back.metadata_source.find("root attributes"), std::string::npos);
  EXPECT_FALSE(back.materials.empty());
  ASSERT_TRUE(back.stream_width_m.has_value());
  EXPECT_DOUBLE_EQ(*back.stream_width_m, 0.02);
}

TEST(RunFile, DiametersFromRootAttributes) {
  const auto dir = test::scratch("rootattr");
  RunData run = one_run();
  run.case_text.clear();
  const std::string path = (dir / "run.h5").string();
  write_run_file(run, path);
  const RunData back = read_run_file(path);
  EXPECT_NE(back.metadata_source.find("root attributes"), std::string::npos);
  EXPECT_DOUBLE_EQ(back.ratio(), 10.0);
  EXPECT_FALSE(back.stream_width_m.has_value());  // no case text: the rule on CV edges does not apply
  // No case text: the hash is the file's.
  EXPECT_EQ(back.case_hash.rfind("sha256:", 0), 0u);
  EXPECT_EQ(back.case_hash.size(), 7u + 64u);
}

TEST(RunFile, DiametersFromCaseGroup) {
  const auto dir = test::scratch("casegroup");
  RunData run = one_run();
  run.case_text.clear();
  const std::string path = (dir / "run.h5").string();
  RunWriteOptions opt;
  opt.diameter_attributes = false;
  write_run_file(run, path, opt);
  add_case_group(path, 1.0e-3, 5.0e-3);
  const RunData back = read_run_file(path);
  EXPECT_NE(back.metadata_source.find("/case"), std::string::npos);
  EXPECT_DOUBLE_EQ(back.ratio(), 5.0);
  EXPECT_DOUBLE_EQ(back.delta_star(0), back.edge_m[0] / 6.0e-3);
}

TEST(RunFile, ErrorsNameTheFileAndWhatIsMissing) {
  const auto dir = test::scratch("errors");
  RunData run = one_run();
  run.case_text.clear();
  const std::string nodiam = (dir / "nodiam.h5").string();
  RunWriteOptions opt;
  opt.diameter_attributes = false;
  write_run_file(run, nodiam, opt);
  try {
    (void)read_run_file(nodiam);
    FAIL() << "expected DataError";
  } catch (const DataError& e) {
    EXPECT_NE(std::string(e.what()).find("nodiam.h5"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("diameters"), std::string::npos);
  }
  const std::string nosummary = (dir / "nosummary.h5").string();
  write_run_file(one_run(), nosummary);
  delete_link(nosummary, "/summary/omega_sem");
  try {
    (void)read_run_file(nosummary);
    FAIL() << "expected DataError";
  } catch (const DataError& e) {
    EXPECT_NE(std::string(e.what()).find("nosummary.h5"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("/summary/omega_sem"), std::string::npos);
  }
  const std::string text = (dir / "text.h5").string();
  std::ofstream(text) << "not hdf5";
  EXPECT_THROW((void)read_run_file(text), DataError);
  EXPECT_THROW((void)read_run_file(dir / "missing.h5"), DataError);
}

// The paper's case files from data/cases (issue 3's format) give r and the materials; runs of the three
// ratios have the same materials, so they can be fitted together.
TEST(RunFile, MetadataFromThePaperCaseFiles) {
  const char* src = std::getenv("SSDRAG_SOURCE_DIR");
  if (src == nullptr || !std::filesystem::exists(std::filesystem::path(src) / "data/cases/paper_db10.toml")) {
    GTEST_SKIP() << "data/cases not found";
  }
  const auto dir = test::scratch("paper_cases");
  std::string materials;
  for (auto [name, ratio] : {std::pair{"paper_db5", 5.0}, std::pair{"paper_db10", 10.0}, std::pair{"paper_db15", 15.0}}) {
    std::ifstream in(std::filesystem::path(src) / "data/cases" / (std::string(name) + ".toml"));
    std::ostringstream text;
    text << in.rdbuf();
    RunData run = one_run();
    run.case_text = text.str();
    const std::string path = (dir / (std::string(name) + ".h5")).string();
    RunWriteOptions opt;
    opt.diameter_attributes = false;
    write_run_file(run, path, opt);
    const RunData back = read_run_file(path);
    EXPECT_NEAR(back.ratio(), ratio, 1e-9) << name;
    ASSERT_TRUE(back.stream_width_m.has_value()) << name;
    EXPECT_DOUBLE_EQ(*back.stream_width_m, 0.02) << name;
    EXPECT_NE(back.materials.find("glass"), std::string::npos);
    if (materials.empty()) materials = back.materials;
    EXPECT_EQ(back.materials, materials) << name;
  }
}

// The material text compares values, not spellings: 1.0e9 and 1000000000, 2500.0 and 2500, -0.0 and 0 are the
// same material; 0.2 reads 0.2; a changed value is another material; names with separators or quotes stay unambiguous.
TEST(RunFile, MaterialTextComparesValuesNotSpellings) {
  const auto dir = test::scratch("material_text");
  const auto materials_of = [&](const std::string& name, const std::string& mat) {
    RunData run = one_run();
    run.case_text = "[materials.\"" + name + "\"]\n" + mat +
                    "\n[contact]\nrestitution = 0.95\nfriction = 0.15\n"
                    "[big]\nmaterial = \"" + name + "\"\ndiameter = 0.005\n"
                    "[stream]\nmaterial = \"" + name + "\"\ndiameter = 0.0005\nwidth = 0.02\n";
    const std::string path = (dir / (std::to_string(std::hash<std::string>{}(mat + name)) + ".h5")).string();
    RunWriteOptions opt;
    opt.diameter_attributes = false;
    write_run_file(run, path, opt);
    return read_run_file(path).materials;
  };
  const std::string a = materials_of("g", "density = 2500.0\nyoungs_modulus = 1.0e9\npoisson_ratio = 0.2\nx = -0.0");
  const std::string b = materials_of("g", "density = 2500\nyoungs_modulus = 1000000000\npoisson_ratio = 0.2\nx = 0");
  EXPECT_EQ(a, b);
  EXPECT_NE(a.find("\"density\":2500,\"poisson_ratio\":0.2,\"x\":0,\"youngs_modulus\":1e+09"), std::string::npos) << a;
  EXPECT_NE(a, materials_of("g", "density = 2500.0\nyoungs_modulus = 1.0e9\npoisson_ratio = 0.25\nx = 0"));
  // A name is written bare when it is a plain TOML key, quoted (JSON escapes) otherwise: one holding the
  // text's own separators or quotes cannot be read as part of the text around it.
  EXPECT_NE(materials_of("sand-2_b", "density = 2500.0").find("big=sand-2_b{\"density\":2500};stream=sand-2_b{"),
            std::string::npos);
  const std::string odd = materials_of("my;sand{x}=", "density = 2500.0");
  EXPECT_NE(odd.find("big=\"my;sand{x}=\"{\"density\":2500};stream=\"my;sand{x}=\"{"), std::string::npos) << odd;
  const std::string quoted = materials_of("a\\\"b", "density = 2500.0");  // TOML a\"b: the name a"b
  EXPECT_NE(quoted.find("big=\"a\\\"b\"{\"density\":2500}"), std::string::npos) << quoted;
}

// A run file is written as PATH.tmp.PID and renamed over PATH: an existing file is replaced whole, a link is
// written through, a refused write (a directory, a device where the file goes) leaves no temporary, and the
// device is not written (before, /dev/null was opened and truncated as the run file).
TEST(RunFile, WrittenAtomicallyThroughLinksAndNeverHalf) {
  namespace fs = std::filesystem;
  const auto dir = test::scratch("atomic_run_file");
  const RunData run = one_run();
  const fs::path path = dir / "run.h5";
  { std::ofstream(path) << "not an HDF5 file"; }
  write_run_file(run, path);
  EXPECT_EQ(read_run_file(path.string()).omega, run.omega);
  const fs::path link = dir / "link.h5";
  fs::create_symlink("run.h5", link);
  RunData other = run;
  other.omega[0] *= 2.0;
  write_run_file(other, link);
  EXPECT_TRUE(fs::is_symlink(link));
  EXPECT_EQ(read_run_file(path.string()).omega[0], other.omega[0]);  // through the link, into its target
  // a directory where the file goes: refused, naming the file; the directory as it was, no temporary left
  const fs::path blocked = dir / "blocked.h5";
  fs::create_directories(blocked / "inside");
  try {
    write_run_file(run, blocked);
    FAIL() << "wrote over a directory";
  } catch (const DataError& e) {
    EXPECT_NE(std::string(e.what()).find("blocked.h5"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(fs::is_directory(blocked / "inside"));
  for (const auto& entry : fs::directory_iterator(dir)) {
    EXPECT_EQ(entry.path().string().find(".tmp."), std::string::npos) << entry.path() << " left behind";
  }
  try {
    write_run_file(run, "/dev/null");
    FAIL() << "replaced /dev/null";
  } catch (const DataError& e) {
    EXPECT_NE(std::string(e.what()).find("/dev/null is a character device"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(fs::is_character_file("/dev/null"));
}
