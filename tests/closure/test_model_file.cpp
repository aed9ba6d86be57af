// Model files: round trip, the built-in default, and every malformed-file error naming file and key.
#include <gtest/gtest.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <vector>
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
  EXPECT_TRUE(m.provenance().materials.empty());  // also optional: model files older than that key lack it
}

// The runs' materials: optional (older files load without them), a list of strings, kept in order.
TEST(ModelFile, MaterialsAreAnOptionalListOfStrings) {
  const std::string base = replace(kValid, "residual = 1.5\n",
                                   "residual = 1.5\nmaterials = [\"big=sand{density=2650.0}\", \"big=glass\"]\n");
  const CorrectionModel m = parse_model(base, "materials.toml");
  EXPECT_EQ(m.provenance().materials, (std::vector<std::string>{"big=sand{density=2650.0}", "big=glass"}));
  expect_error(replace(base, "materials = [\"big=sand{density=2650.0}\", \"big=glass\"]", "materials = \"big=sand\""),
               "provenance.materials': must be an array of strings");
  expect_error(replace(base, "\"big=glass\"", "2650.0"), "provenance.materials': entry 2 of 2 is not a string");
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

// A model built in C++ with the default validity box (Delta* from 0, alpha_s up to 1) is refused when written,
// with the reason, rather than written into a file that load_model refuses (as it was) or that would pass a
// model never checked for omega > 0 below Delta* = 1; with a lower end above 0 it round-trips, alpha_s = 1 included.
TEST(ModelFile, ADefaultValidityBoxIsRefusedWhenWrittenWithTheReason) {
  ValidityBox box;
  const CorrectionModel open_ended(correction_form("constant"), std::vector<double>{0.8}, box);
  try {
    (void)format_model(open_ended);
    FAIL() << "a box from delta_star = 0 must not be written";
  } catch (const ModelFileError& e) {
    EXPECT_NE(std::string(e.what()).find("a model file needs delta_star > 0"), std::string::npos) << e.what();
  }
  box.delta_star[0] = 0.5;
  const CorrectionModel m(correction_form("constant"), std::vector<double>{0.8}, box);
  const CorrectionModel r = parse_model(format_model(m), "box.toml");
  EXPECT_EQ(r.validity().delta_star, box.delta_star);
  EXPECT_EQ(r.validity().ratio, box.ratio);
  EXPECT_EQ(r.validity().alpha_s, box.alpha_s);
  EXPECT_EQ(r.omega({2.0, 10.0, 0.1}), 0.8);
}

TEST(ModelFile, RoundTripsExactly) {
  Provenance p{"campaign \"quoted\"", "0.1.0", "2026-12-13T00:00:00Z", "a note\nwith a newline", 0.123456789012345678,
               {"run_r5.h5 sha256:abc", "run_r10.h5 sha256:def"},
               {"big=glass{density=2500.0};stream=glass{density=2500.0};contact={friction=0.15}", "say \"sand\""},
               {}, {}, {}, {}};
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
  EXPECT_EQ(r.provenance().materials, p.materials);
  EXPECT_EQ(r.provenance().points, p.points);
  EXPECT_EQ(r.provenance().reduced_chi2, p.reduced_chi2);
  EXPECT_EQ(r.provenance().cv_leave_one_run_out, p.cv_leave_one_run_out);
  EXPECT_FALSE(r.provenance().cv_leave_one_ratio_out.has_value());
  EXPECT_EQ(r.omega({2.0, 10.0, 0.1}), m.omega({2.0, 10.0, 0.1}));
}

// A model without materials (hand-written, or built in C++ without them) writes no key and reads back so.
TEST(ModelFile, RoundTripsWithoutMaterials) {
  Provenance p;
  p.campaign = "hand-made";
  p.software_version = "0.1.0";
  ValidityBox box;
  box.delta_star = {1.0, 3.0};
  box.ratio = {5.0, 15.0};
  box.alpha_s = {0.05, 0.2};
  const CorrectionModel m(correction_form("constant"), {1.0}, box, p);
  const std::string text = format_model(m);
  EXPECT_EQ(text.find("materials"), std::string::npos) << text;
  EXPECT_TRUE(parse_model(text, "no_materials.toml").provenance().materials.empty());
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
  // rows and entries counted from 1, as the file's reader counts them
  const std::string row = "[0.0, 0.0, 0.0, 0.0, 0.0]";
  expect_error(replace(kValid, "parameters = [1.2, 0.7, 0.8, 0.3, 0.2]",
                       "parameters = [1.2, 0.7, 0.8, 0.3, 0.2]\ncovariance = [" + row + ", [0.0, 0.0], " + row + ", " +
                           row + ", " + row + "]"),
               "key 'model.covariance': row 2 of 5 must have 5 numbers");
}

// A parameter outside its form's bounds would give omega = NaN (lambda = 0: 0/0 at D = 1) or K < 0 (omega_1,
// omega_inf < 0): refused at load, naming the file, the key, the parameter and its range.
TEST(ModelFile, ParametersOutsideTheFormsBoundsAreRefused) {
  const std::string params = "[1.2, 0.7, 0.8, 0.3, 0.2]";
  expect_error(replace(kValid, params, "[1.2, 0.7, 0.0, 0.3, 0.2]"),
               "key 'model.parameters': parameter 'lambda' (entry 3 of 5) of form 'exp_plateau' = 0 is out of range; "
               "allowed: [0.05, 20]");
  expect_error(replace(kValid, params, "[1.2, 0.7, -0.8, 0.3, 0.2]"), "parameter 'lambda' (entry 3 of 5)");
  expect_error(replace(kValid, params, "[-1.2, -0.7, 0.8, 0.3, 0.2]"),
               "parameter 'omega_1' (entry 1 of 5) of form 'exp_plateau' = -1.2 is out of range; allowed: [0.01, 10]");
  expect_error(replace(kValid, params, "[1.2, -0.7, 0.8, 0.3, 0.2]"), "parameter 'omega_inf' (entry 2 of 5)");
  expect_error(replace(kValid, params, "[1.2, 0.7, 0.8, 3.5, 0.2]"), "'a_ratio' (entry 4 of 5) of form 'exp_plateau' = 3.5");
  expect_error(replace(kValid, params, "[1.2, 0.7, nan, 0.3, 0.2]"), "'lambda' (entry 3 of 5) of form 'exp_plateau' = nan");
  expect_error(replace(kValid, params, "[1.2, 0.7, inf, 0.3, 0.2]"), "'lambda' (entry 3 of 5) of form 'exp_plateau' = inf");
  expect_error(replace(replace(kValid, "exp_plateau", "constant"), params, "[0.0]"),
               "parameter 'omega' (entry 1 of 1) of form 'constant' = 0 is out of range; allowed: [0.001, 1000]");
  // The bounds are included: a fit that ends on one (ssdrag-calibrate fits inside them) still loads.
  const CorrectionModel edge = parse_model(replace(kValid, params, "[0.01, 10, 0.05, -3, 3]"), "edge.toml");
  EXPECT_EQ(edge.parameters()[2], 0.05);
  EXPECT_GT(edge.omega({1.0, 10.0, 0.1}), 0.0);
  // A C++ model is checked the same way.
  EXPECT_THROW(CorrectionModel(correction_form("exp_plateau"), {1.2, 0.7, 0.0, 0.3, 0.2}, ValidityBox{}),
               InvalidArgument);
}

// Within its bounds a form keeps omega positive for delta_star >= 1 only: a box reaching below is checked on a
// grid of its points (exp_plateau's plateau term exceeds 1 there and can take omega below 0).
TEST(ModelFile, ABoxWhereOmegaIsNotPositiveIsRefused) {
  const std::string params = "[1.2, 0.7, 0.8, 0.3, 0.2]";
  const std::string negative = replace(replace(kValid, params, "[0.5, 1.0, 0.05, 0.0, 0.0]"),
                                       "delta_star = [1.0, 3.0]", "delta_star = [0.85, 3.0]");
  expect_error(negative, "inside the validity box (form 'exp_plateau')");
  expect_error(negative, "at delta_star = 0.85");
  // The same parameters on a box from delta_star = 1 load: omega >= omega_inf there.
  const CorrectionModel ok = parse_model(replace(kValid, params, "[0.5, 1.0, 0.05, 0.0, 0.0]"), "ok.toml");
  EXPECT_GT(ok.omega({1.0, 10.0, 0.1}), 0.0);
}

// Every registered form's bounds hold the values a fit may reach: its initial guess and both corners load.
TEST(ModelFile, EveryFormLoadsOnItsBoundsAndNotJustOutside) {
  for (const CorrectionForm* f : correction_forms()) {
    const auto lo = f->lower_bounds(), hi = f->upper_bounds();
    for (const auto& corner : {std::vector<double>(lo.begin(), lo.end()), std::vector<double>(hi.begin(), hi.end()),
                               std::vector<double>(f->initial_guess().begin(), f->initial_guess().end())}) {
      const CorrectionModel m(*f, corner, ValidityBox{});
      EXPECT_TRUE(std::isfinite(m.omega({1.5, 10.0, 0.1}))) << f->name();
    }
    for (std::size_t k = 0; k < f->parameter_count(); ++k) {
      std::vector<double> below(lo.begin(), lo.end());
      below[k] = std::nextafter(lo[k], -INFINITY);
      EXPECT_THROW(CorrectionModel(*f, below, ValidityBox{}), InvalidArgument) << f->name() << " " << k;
      std::vector<double> above(hi.begin(), hi.end());
      above[k] = std::nextafter(hi[k], INFINITY);
      EXPECT_THROW(CorrectionModel(*f, above, ValidityBox{}), InvalidArgument) << f->name() << " " << k;
    }
  }
}

// The validity box lies in the physical ranges of its coordinates; lo = hi is a fit on one ratio (the narrow
// campaign) or one cell size, and loads.
TEST(ModelFile, ValidityBoxOutsidePhysicalRangesIsRefused) {
  expect_error(replace(kValid, "alpha_s = [0.05, 0.2]", "alpha_s = [0.05, 1.5]"),
               "key 'validity.alpha_s': hi = 1.5 is out of range; allowed: [0, 1]");
  expect_error(replace(kValid, "alpha_s = [0.05, 0.2]", "alpha_s = [-0.1, 0.2]"),
               "key 'validity.alpha_s': lo = -0.1 is out of range; allowed: [0, 1]");
  expect_error(replace(kValid, "delta_star = [1.0, 3.0]", "delta_star = [0.0, 3.0]"),
               "key 'validity.delta_star': lo = 0 is out of range; allowed: finite, > 0");
  expect_error(replace(kValid, "delta_star = [1.0, 3.0]", "delta_star = [1.0, inf]"),
               "key 'validity.delta_star': hi = inf is out of range");
  expect_error(replace(kValid, "ratio = [5, 15]", "ratio = [0.5, 15]"),
               "key 'validity.ratio': lo = 0.5 is out of range; allowed: finite, >= 1");
  expect_error(replace(kValid, "ratio = [5, 15]", "ratio = [5, nan]"), "key 'validity.ratio': hi = nan");
  expect_error(replace(kValid, "ratio = [5, 15]", "ratio = [15, 5]"), "key 'validity.ratio': must be [lo, hi] with lo <= hi");
  const CorrectionModel one_ratio =
      parse_model(replace(replace(kValid, "ratio = [5, 15]", "ratio = [15, 15]"), "alpha_s = [0.05, 0.2]",
                          "alpha_s = [0.0, 0.2]"),
                  "narrow.toml");
  EXPECT_EQ(one_ratio.validity().ratio[0], one_ratio.validity().ratio[1]);
  EXPECT_EQ(one_ratio.validity().alpha_s[0], 0.0);
}

// The shipped default lies inside its form's bounds, so the checks above do not refuse it.
TEST(ModelFile, BuiltInDefaultStillLoads) {
  EXPECT_NO_THROW((void)parse_model(default_model_text(), "<built-in default model>"));
  const CorrectionModel& m = default_model();
  for (std::size_t k = 0; k < m.parameters().size(); ++k) {
    EXPECT_GE(m.parameters()[k], m.form().lower_bounds()[k]) << k;
    EXPECT_LE(m.parameters()[k], m.form().upper_bounds()[k]) << k;
  }
}

// A model file that cannot be read: the message names the path and the system's reason; a directory is
// said to be one (an ifstream opens it and reads nothing, which read as a file without [model]).
TEST(ModelFile, MissingFileNamesThePathAndTheReason) {
  const auto message = [](const std::filesystem::path& path) {
    try {
      (void)load_model(path);
    } catch (const ModelFileError& e) {
      return std::string(e.what());
    }
    return std::string("(no ModelFileError)");
  };
  EXPECT_EQ(message("/nonexistent/dir/model.toml"),
            "/nonexistent/dir/model.toml: cannot open model file: " + std::string(std::strerror(ENOENT)));
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "ssdrag_load_dir.toml";
  std::filesystem::create_directories(dir);
  EXPECT_EQ(message(dir), dir.string() + ": cannot open model file: is a directory");
  std::filesystem::remove_all(dir);
}

// A model file that cannot be written: the message names the file and the system's reason (tests may run as
// root, for whom a read-only directory is writable, so the parents here are a regular file and a missing one).
TEST(ModelFile, SaveThatFailsNamesTheFileAndTheSystemsReason) {
  const CorrectionModel m = parse_model(kValid, "test");
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "ssdrag_save_model_fails";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "file") << "x";
  const auto message = [&](const std::filesystem::path& path) {
    try {
      save_model(m, path);
    } catch (const ModelFileError& e) {
      return std::string(e.what());
    }
    return std::string("(no ModelFileError)");
  };
  const std::string under_file = message(dir / "file" / "m.toml");
  EXPECT_NE(under_file.find((dir / "file" / "m.toml").string()), std::string::npos) << under_file;
  EXPECT_NE(under_file.find(std::strerror(ENOTDIR)), std::string::npos) << under_file;
  const std::string missing_dir = message(dir / "missing" / "m.toml");
  EXPECT_NE(missing_dir.find((dir / "missing" / "m.toml").string()), std::string::npos) << missing_dir;
  EXPECT_NE(missing_dir.find(std::strerror(ENOENT)), std::string::npos) << missing_dir;
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace ssdrag
