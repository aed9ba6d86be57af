// The built-in default model is what its provenance says: its case hashes are those of the campaign's case
// files in data/, and fitting its form to its points again gives its parameters (the points are the DEM's,
// data/models/default_points.csv; rerunning the DEM itself is the main job, too long for a test).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "calibrate/fit.hpp"
#include "calibrate/hash.hpp"
#include "calibrate/run_file.hpp"
#include "calibrate/synthetic.hpp"
#include "default_points.hpp"
#include "helpers.hpp"
#include "ssdrag/model_file.hpp"

namespace ssdrag::calibrate {
namespace {

std::filesystem::path source_dir() {
  const char* src = std::getenv("SSDRAG_SOURCE_DIR");
  if (src == nullptr) throw std::runtime_error("SSDRAG_SOURCE_DIR is not set (CTest sets it)");
  return src;
}

TEST(DefaultModelProvenance, CaseHashesAreThoseOfTheCampaignsCaseFiles) {
  SSDRAG_SKIP_UNLESS_SHIPPED_DEFAULT();
  const Provenance& prov = default_model().provenance();
  const std::filesystem::path campaign = source_dir() / "data/campaigns" / prov.campaign;
  ASSERT_TRUE(std::filesystem::is_directory(campaign)) << campaign;
  ASSERT_FALSE(prov.runs.empty());
  std::size_t case_files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(campaign)) {
    case_files += entry.path().extension() == ".toml" && entry.path().filename() != "fit.toml";  // fit.toml: the fit spec
  }
  EXPECT_EQ(prov.runs.size(), case_files);  // every case of the campaign was fitted
  for (const std::string& run : prov.runs) {
    // "out/<campaign>/<case>.h5 sha256:<hex>"
    const auto space = run.find(" sha256:");
    ASSERT_NE(space, std::string::npos) << run;
    const std::filesystem::path case_file = campaign / std::filesystem::path(run.substr(0, space)).stem();
    const std::filesystem::path toml = case_file.string() + ".toml";
    ASSERT_TRUE(std::filesystem::exists(toml)) << run;
    EXPECT_EQ(run.substr(space + 8), sha256_file_hex(toml))
        << toml << " changed since the default model was fitted: rerun the campaign and tools/default_model.py install";
  }
}

// The model says which material it is for: the paper's glass (Table 1), one description for all its runs, as
// the campaign's case files give it now (a changed material without a refit fails, like a changed case hash).
TEST(DefaultModelProvenance, NamesThePapersGlassAsItsMaterial) {
  SSDRAG_SKIP_UNLESS_SHIPPED_DEFAULT();
  const std::vector<std::string>& materials = default_model().provenance().materials;
  ASSERT_EQ(materials.size(), 1u);
  const std::string glass = "glass{\"density\":2500,\"poisson_ratio\":0.2,\"youngs_modulus\":1e+09}";
  EXPECT_EQ(materials.front(),
            "big=" + glass + ";stream=" + glass + ";contact={\"friction\":0.15,\"restitution\":0.95}");
  // Every case of the campaign, read as a run file of it would be (materials from its case text).
  const auto dir = test::scratch("default_model_materials");
  const std::filesystem::path campaign = source_dir() / "data/campaigns" / default_model().provenance().campaign;
  std::size_t cases = 0;
  for (const auto& entry : std::filesystem::directory_iterator(campaign)) {
    if (entry.path().extension() != ".toml" || entry.path().filename() == "fit.toml") continue;
    RunData run = make_synthetic_runs(test::filtered_spec(1)).front();
    std::ifstream in(entry.path());
    std::ostringstream text;
    text << in.rdbuf();
    run.case_text = text.str();
    RunWriteOptions from_case_text;
    from_case_text.diameter_attributes = false;
    const std::string path = (dir / (entry.path().stem().string() + ".h5")).string();
    write_run_file(run, path, from_case_text);
    EXPECT_EQ(read_run_file(path).materials, materials.front()) << entry.path();
    ++cases;
  }
  EXPECT_EQ(cases, default_model().provenance().runs.size());
}

/// Fits `m`'s form to the points in `points_csv` as the main job does (default algorithms and starts, seed 1)
/// and expects `m`'s parameters within 1e-6 and its residual; returns the fit.
FitResult expect_refit_gives(const CorrectionModel& m, const std::string& points_csv) {
  std::vector<Observation> data;
  for (const auto& p : ssdrag::test::read_reference_points(points_csv)) data.push_back({p.x, p.omega, p.sem});
  FitOptions options;
  options.seed = 1;
  const FitResult fit = fit_form(m.form(), data, options);
  EXPECT_EQ(fit.theta.size(), m.parameters().size());
  for (std::size_t k = 0; k < std::min(fit.theta.size(), m.parameters().size()); ++k) {
    EXPECT_NEAR(fit.theta[k], m.parameters()[k], 1e-6 * std::abs(m.parameters()[k])) << m.form().parameter_names()[k];
  }
  EXPECT_NEAR(fit.weighted_rms, m.provenance().residual, 1e-9);
  return fit;
}

TEST(DefaultModelProvenance, RefitOfItsPointsGivesItsParameters) {
  SSDRAG_SKIP_UNLESS_SHIPPED_DEFAULT();
  EXPECT_LT(expect_refit_gives(default_model(), SSDRAG_DEFAULT_POINTS_PATH).reduced_chi2, 1.5);
}

// The shipped dense model (data/models/dense.toml) likewise: a fit of every case of the campaigns its
// provenance names ("reference+dense"), their case files unchanged since, and its points give its parameters.
TEST(DenseModelProvenance, CaseHashesAreThoseOfItsCampaignsCaseFiles) {
  const CorrectionModel m = load_model(source_dir() / "data/models/dense.toml");
  const Provenance& prov = m.provenance();
  ASSERT_EQ(prov.campaign, "reference+dense");
  std::size_t case_files = 0;
  for (const char* campaign : {"reference", "dense"}) {
    for (const auto& entry : std::filesystem::directory_iterator(source_dir() / "data/campaigns" / campaign)) {
      case_files += entry.path().extension() == ".toml" && entry.path().filename() != "fit.toml";
    }
  }
  EXPECT_EQ(prov.runs.size(), case_files);
  for (const std::string& run : prov.runs) {
    // "out/<campaign>/<case>.h5 sha256:<hex>"
    const auto space = run.find(" sha256:");
    ASSERT_NE(space, std::string::npos) << run;
    const std::filesystem::path h5(run.substr(0, space));
    const std::filesystem::path toml =
        source_dir() / "data/campaigns" / h5.parent_path().filename() / (h5.stem().string() + ".toml");
    ASSERT_TRUE(std::filesystem::exists(toml)) << run;
    EXPECT_EQ(run.substr(space + 8), sha256_file_hex(toml))
        << toml << " changed since the dense model was fitted: rerun tools/combined_fit.sh and install it";
  }
}

TEST(DenseModelProvenance, RefitOfItsPointsGivesItsParameters) {
  // tools/combined_fit.sh's fit: the reference campaign's fit spec (default algorithms and starts, seed 1)
  (void)expect_refit_gives(load_model(source_dir() / "data/models/dense.toml"),
                           (source_dir() / "data/models/dense_points.csv").string());
}

}  // namespace
}  // namespace ssdrag::calibrate
