// Model files: round trip, the built-in default, and every malformed-file error naming file and key.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>

#include "ssdrag/correction_registry.hpp"
#include "ssdrag/error.hpp"
#include "ssdrag/model_file.hpp"

namespace ssdrag {
namespace {

const char* kValid = R"(
[model]
form = "exp_plateau"
parameters = [1.2, 0.7, 0.8, 0.3, 0.2]

[validity]
delta_star = [1.0, 3.0]
ratio = [5, 15]
alpha_s = [0.05, 0.2]

[provenance]
campaign = "test"
software_version = "0.1.0"
residual = 1.5
)";

std::string replace(std::string s, const std::string& from, const std::string& to) {
  const auto pos = s.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  return s.replace(pos, from.size(), to);
}

void expect_error(const std::string& text, const std::string& needle) {
  try {
    (void)parse_model(text, "bad.toml");
    ADD_FAILURE() << "no error; expected one mentioning " << needle;
  } catch (const ModelFileError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("bad.toml"), std::string::npos) << msg;
    EXPECT_NE(msg.find(needle), std::string::npos) << msg;
  }
}

TEST(ModelFile, ParsesAValidFile) {
  const CorrectionModel m = parse_model(kValid, "valid.toml");
  EXPECT_EQ(m.form().name(), "exp_plateau");
  ASSERT_EQ(m.parameters().size(), 5u);
  EXPECT_EQ(m.parameters()[2], 0.8);
  EXPECT_EQ(m.validity().ratio[1], 15.0);  // integers accepted as numbers
  EXPECT_EQ(m.provenance().campaign, "test");
  EXPECT_EQ(m.provenance().residual, 1.5);
  EXPECT_FALSE(m.provenance().points.has_value());  // the fit-quality keys are optional
  EXPECT_FALSE(m.provenance().reduced_chi2.has_value());
}

TEST(ModelFile, FitQualityKeysAreCheckedByName) {
  const std::string base = replace(kValid, "residual = 1.5\n", "residual = 1.5\npoints = 51\nreduced_chi2 = 1.11\n");
  const CorrectionModel m = parse_model(base, "quality.toml");
  EXPECT_EQ(m.provenance().points, 51u);
  EXPECT_EQ(m.provenance().reduced_chi2, 1.11);
  expect_error(replace(base, "points = 51", "points = -1"), "provenance.points");
  expect_error(replace(base, "points = 51", "points = 5.5"), "provenance.points");
  expect_error(replace(base, "reduced_chi2 = 1.11", "reduced_chi2 = \"low\""), "provenance.reduced_chi2");
  expect_error(replace(base, "reduced_chi2 = 1.11", "cv_leave_one_run_out = -0.5"), "provenance.cv_leave_one_run_out");
}

TEST(ModelFile, RoundTripsExactly) {
  Provenance p{"campaign \"quoted\"", "0.1.0", "2026-12-13T00:00:00Z", "a note\nwith a newline", 0.123456789012345678,
               {"run_r5.h5 sha256:abc", "run_r10.h5 sha256:def"}, {}, {}, {}, {}};
  ValidityBox box;
  box.delta_star = {1.0, 3.0000000000000004};
  box.ratio = {5.0, 15.0};
  box.alpha_s = {0.0612345678901234, 0.16};
  p.points = 42;
  p.reduced_chi2 = 1.0 / 3.0;
  p.cv_leave_one_run_out = 1.3107;  // cv_leave_one_ratio_out stays unknown
  const std::vector<double> theta{-0.1234567890123456789, 1.0 / 3.0, 2.5e-7, 4.0};
  std::vector<double> cov(16);
  for (std::size_t i = 0; i < 16; ++i) cov[i] = 1e-3 / static_cast<double>(i + 1);
  const CorrectionModel m(correction_form("filtered"), theta, box, p, cov);
  const std::filesystem::path path = std::filesystem::temp_directory_path() / "ssdrag_roundtrip_model.toml";
  save_model(m, path);
  const CorrectionModel r = load_model(path);
  std::filesystem::remove(path);
  EXPECT_EQ(r.form().name(), "filtered");
  EXPECT_EQ(std::vector<double>(r.parameters().begin(), r.parameters().end()), theta);
  EXPECT_EQ(std::vector<double>(r.covariance().begin(), r.covariance().end()), cov);
  EXPECT_EQ(r.validity().delta_star, box.delta_star);
  EXPECT_EQ(r.validity().alpha_s, box.alpha_s);
  EXPECT_EQ(r.provenance().campaign, p.campaign);
  EXPECT_EQ(r.provenance().note, p.note);
  EXPECT_EQ(r.provenance().created, p.created);
  EXPECT_EQ(r.provenance().residual, p.residual);
  EXPECT_EQ(r.provenance().runs, p.runs);
  EXPECT_EQ(r.provenance().points, p.points);
  EXPECT_EQ(r.provenance().reduced_chi2, p.reduced_chi2);
  EXPECT_EQ(r.provenance().cv_leave_one_run_out, p.cv_leave_one_run_out);
  EXPECT_FALSE(r.provenance().cv_leave_one_ratio_out.has_value());
  EXPECT_EQ(r.omega({2.0, 10.0, 0.1}), m.omega({2.0, 10.0, 0.1}));
}

TEST(ModelFile, DefaultModelIsTheFileUnderData) {
  const CorrectionModel& m = default_model();
  const CorrectionModel from_file = load_model(SSDRAG_DEFAULT_MODEL_PATH);
  EXPECT_EQ(m.form().name(), from_file.form().name());
  EXPECT_TRUE(std::ranges::equal(m.parameters(), from_file.parameters()));
  EXPECT_EQ(m.provenance().runs, from_file.provenance().runs);
  // the built-in text is the file under data/
  std::ifstream in(SSDRAG_DEFAULT_MODEL_PATH);
  const std::string file((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(file, std::string(default_model_text()));
}

TEST(ModelFile, MissingKeys) {
  expect_error(replace(kValid, "form = \"exp_plateau\"\n", ""), "model.form");
  expect_error(replace(kValid, "parameters = [1.2, 0.7, 0.8, 0.3, 0.2]\n", ""), "model.parameters");
  expect_error(replace(kValid, "ratio = [5, 15]\n", ""), "validity.ratio");
  expect_error(replace(kValid, "residual = 1.5\n", ""), "provenance.residual");
  expect_error(replace(kValid, "[provenance]", "[provenance_x]"), "provenance");
}

TEST(ModelFile, UnknownFormListsTheValidOnes) {
  expect_error(replace(kValid, "exp_plateau", "exp_plato"), "model.form");
  expect_error(replace(kValid, "exp_plateau", "exp_plato"), "valid forms are: constant");
}

TEST(ModelFile, WrongParameterCount) {
  expect_error(replace(kValid, "[1.2, 0.7, 0.8, 0.3, 0.2]", "[1.2, 0.7, 0.8]"), "takes 5 parameters, got 3");
}

TEST(ModelFile, NonNumericValues) {
  expect_error(replace(kValid, "[1.2, 0.7, 0.8, 0.3, 0.2]", "[1.2, \"x\", 0.8, 0.3, 0.2]"), "model.parameters");
  expect_error(replace(kValid, "residual = 1.5", "residual = \"small\""), "provenance.residual");
  expect_error(replace(kValid, "delta_star = [1.0, 3.0]", "delta_star = [1.0, true]"), "validity.delta_star");
  expect_error(replace(kValid, "campaign = \"test\"", "campaign = 3"), "provenance.campaign");
}

TEST(ModelFile, UnknownKeysAndBadStructure) {
  expect_error(replace(kValid, "residual = 1.5", "residual = 1.5\nresidule = 2"), "provenance.residule");
  expect_error(replace(kValid, "delta_star = [1.0, 3.0]", "delta_star = [3.0, 1.0]"), "validity.delta_star");
  expect_error(replace(kValid, "delta_star = [1.0, 3.0]", "delta_star = [1.0, 2.0, 3.0]"), "validity.delta_star");
  expect_error(replace(kValid, "[model]", "[model"), "not valid TOML");
  expect_error(std::string(kValid) + "\n[extra]\nx = 1\n", "extra");
}

TEST(ModelFile, MissingFileNamesThePath) {
  try {
    (void)load_model("/nonexistent/dir/model.toml");
    FAIL();
  } catch (const ModelFileError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/dir/model.toml"), std::string::npos);
  }
}

}  // namespace
}  // namespace ssdrag
