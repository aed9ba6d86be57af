#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <limits>
#include <sstream>

#include "calibrate/calibration.hpp"
#include "calibrate/error.hpp"
#include "calibrate/fit_spec.hpp"
#include "calibrate/report.hpp"
#include "helpers.hpp"
#include "ssdrag/correction_registry.hpp"
#include "ssdrag/model_file.hpp"

using namespace ssdrag::calibrate;
namespace fs = std::filesystem;

namespace {

FitSpec quick_spec() {
  FitSpec s;
  s.bootstrap.replicates = 40;
  return s;
}

/// Expects parse_fit_spec(text, origin) to throw SpecError whose message contains every fragment.
void expect_spec_error(const std::string& text, const std::string& origin, std::initializer_list<const char*> parts) {
  FitSpec s;
  try {
    parse_fit_spec(text, origin, s);
    ADD_FAILURE() << "expected SpecError for " << text;
  } catch (const SpecError& e) {
    for (const char* p : parts) EXPECT_NE(std::string(e.what()).find(p), std::string::npos) << e.what();
  }
}

/// The rows of a report's curves.csv as numbers: ratio, delta_star, alpha_s, omega, lo, hi (the form's name and
/// the band's kind dropped).
std::vector<std::vector<double>> curve_rows(const fs::path& file) {
  std::ifstream curves(file);
  std::string line;
  std::getline(curves, line);  // header: form,ratio,delta_star,alpha_s,omega,lo,hi,band
  std::vector<std::vector<double>> rows;
  while (std::getline(curves, line)) {
    std::stringstream ss(line);
    std::string form, cell;
    std::getline(ss, form, ',');
    std::vector<double> v;
    while (std::getline(ss, cell, ',')) {
      if (cell == "bootstrap" || cell == "delta-method") break;
      v.push_back(std::stod(cell));
    }
    rows.push_back(std::move(v));
  }
  return rows;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

}  // namespace

// The model file written from a fit loads in the closure and gives the fit's omega at every data point.
TEST(Calibration, ModelFileRoundTripsThroughTheClosure) {
  const auto dir = test::scratch("model_roundtrip");
  const auto paths = write_synthetic_runs(test::filtered_spec(31), dir.string());
  const Dataset data = load_dataset(paths, {});
  FitSpec spec = quick_spec();
  const Calibration cal = calibrate(data, spec);
  ASSERT_EQ(cal.ranked.size(), ssdrag::correction_forms().size());  // every registered form
  EXPECT_EQ(cal.best().fit.name(), "filtered");
  for (std::size_t i = 1; i < cal.ranked.size(); ++i) EXPECT_LE(cal.ranked[i - 1].score, cal.ranked[i].score);
  for (const FormOutcome& o : cal.ranked) {
    const ssdrag::CorrectionModel model = make_model(o, data, spec);
    const fs::path file = dir / (o.fit.name() + ".toml");
    ssdrag::save_model(model, file);
    const ssdrag::CorrectionModel back = ssdrag::load_model(file);
    EXPECT_EQ(back.form().name(), o.fit.name());
    ASSERT_EQ(back.covariance().size(), o.fit.p * o.fit.p);
    for (const DataPoint& p : data.points) {
      bool clamped = true;
      const double w = back.omega(p.x, &clamped);
      EXPECT_FALSE(clamped) << data.describe(p);
      EXPECT_NEAR(w, o.fit.omega(p.x), 1e-13 * std::abs(w)) << o.fit.name() << " at " << data.describe(p);
    }
    EXPECT_EQ(back.provenance().runs.size(), data.runs.size());
    EXPECT_NE(back.provenance().runs.front().find("sha256:"), std::string::npos);
    EXPECT_NEAR(back.provenance().residual, o.fit.weighted_rms, 1e-12);
    EXPECT_NE(back.provenance().note.find("leave-one-ratio-out"), std::string::npos);
    EXPECT_DOUBLE_EQ(back.validity().delta_star[0], 1.0);
    EXPECT_DOUBLE_EQ(back.validity().delta_star[1], 5.0);
    EXPECT_DOUBLE_EQ(back.validity().ratio[0], 5.0);
    EXPECT_DOUBLE_EQ(back.validity().ratio[1], 15.0);
    // Where in that box the fit had data: the coverage of its points, each of them covered.
    ASSERT_TRUE(back.coverage().has_value());
    std::vector<ssdrag::CorrectionPoint> xs;
    for (const DataPoint& p : data.points) xs.push_back(p.x);
    const ssdrag::Coverage expect = ssdrag::Coverage::of_points(xs);
    EXPECT_EQ(back.coverage()->delta_star, expect.delta_star);
    EXPECT_EQ(back.coverage()->alpha_s_min, expect.alpha_s_min);
    EXPECT_EQ(back.coverage()->alpha_s_max, expect.alpha_s_max);
    EXPECT_EQ(back.coverage()->ratio_min, expect.ratio_min);
    EXPECT_EQ(back.coverage()->ratio_max, expect.ratio_max);
    EXPECT_GE(back.coverage()->delta_star.size(), 2u);
    for (const DataPoint& p : data.points) EXPECT_TRUE(back.covers(p.x)) << data.describe(p);
  }
}

// The model file says which materials it is for: the runs' description (here from their case text, as of a
// DEM run), and every distinct one of a fit that allowed mixed materials.
TEST(Calibration, ModelFileRecordsTheRunsMaterials) {
  const auto dir = test::scratch("model_materials");
  SyntheticSpec sand_spec = test::filtered_spec(37);
  sand_spec.material = "sand";
  RunWriteOptions case_text_only;  // diameters and materials from the case text only, as in a DEM run file
  case_text_only.diameter_attributes = false;
  std::vector<std::string> paths;
  for (const RunData& run : make_synthetic_runs(sand_spec)) {
    paths.push_back((dir / run.path).string());
    write_run_file(run, paths.back(), case_text_only);
  }
  FitSpec spec = quick_spec();
  spec.forms = {"filtered"};
  spec.bootstrap.replicates = 0;
  spec.cross_validation = false;
  const Dataset sand = load_dataset(paths, {});
  ASSERT_EQ(sand.runs.front().metadata_source, "case TOML ([big].diameter, [stream].diameter)");
  const ssdrag::CorrectionModel model = make_model(calibrate(sand, spec).best(), sand, spec);
  ssdrag::save_model(model, dir / "sand.toml");
  const std::vector<std::string> materials = ssdrag::load_model(dir / "sand.toml").provenance().materials;
  ASSERT_EQ(materials.size(), 1u);
  EXPECT_EQ(materials.front(), sand.runs.front().materials);
  EXPECT_EQ(materials.front().find("big=sand{\"density\":2500,"), 0u) << materials.front();
  EXPECT_NE(materials.front().find(";contact={"), std::string::npos) << materials.front();
  // Numbers in their shortest round-trip form, readable (not 0.20000000000000001).
  EXPECT_EQ(materials.front(),
            "big=sand{\"density\":2500,\"poisson_ratio\":0.2,\"youngs_modulus\":1e+09};"
            "stream=sand{\"density\":2500,\"poisson_ratio\":0.2,\"youngs_modulus\":1e+09};"
            "contact={\"friction\":0.15,\"restitution\":0.95}");

  // Glass runs and sand runs fitted together (require_same_materials = false): both descriptions, in the runs'
  // order, once each.
  std::vector<RunData> mixed = make_synthetic_runs(test::filtered_spec(37));
  for (RunData run : make_synthetic_runs(sand_spec)) {
    run.path = "sand_" + run.path;
    mixed.push_back(std::move(run));
  }
  ExclusionRules allow;
  allow.require_same_materials = false;
  const Dataset both = build_dataset(mixed, allow);
  const ssdrag::CorrectionModel m2 = make_model(calibrate(both, spec).best(), both, spec);
  const ssdrag::CorrectionModel back = ssdrag::parse_model(ssdrag::format_model(m2), "mixed.toml");
  EXPECT_EQ(back.provenance().materials, (std::vector<std::string>{"synthetic glass", "synthetic sand"}));
  // The report's Data section: one line per description, with its runs.
  ReportOptions ro;
  ro.figures = false;
  (void)write_report(dir / "report", both, calibrate(both, spec), spec, ro);
  const std::string md = slurp(dir / "report" / "summary.md");
  EXPECT_NE(md.find("Materials: 2 different descriptions (runs of different materials were allowed):\n\n"
                    "- `synthetic glass` (6 runs)\n- `synthetic sand` (6 runs)\n"),
            std::string::npos) << md;
}

TEST(Calibration, CrossValidationFoldsAndRanking) {
  const Dataset data = build_dataset(make_synthetic_runs(test::filtered_spec(32)), {});
  FitSpec spec = quick_spec();
  spec.forms = {"constant", "filtered"};
  spec.rank_by = RankBy::cv_ratio;
  const Calibration cal = calibrate(data, spec);
  ASSERT_EQ(cal.ranked.size(), 2u);
  EXPECT_EQ(cal.rank_by, RankBy::cv_ratio);
  EXPECT_EQ(cal.best().fit.name(), "filtered");
  const FormOutcome& f = cal.best();
  EXPECT_EQ(f.cv_run.folds.size(), 6u);
  EXPECT_EQ(f.cv_ratio.folds.size(), 3u);
  EXPECT_TRUE(f.cv_ratio.available);
  EXPECT_EQ(f.cv_ratio.n_predicted, data.points.size());
  EXPECT_LT(f.cv_run.weighted_rms, cal.ranked[1].cv_run.weighted_rms);

  // One ratio only: leave-one-ratio-out is unavailable and the ranking falls back to AIC.
  ExclusionRules only10;
  only10.ratios = {5.0, 15.0};
  const Dataset d10 = build_dataset(make_synthetic_runs(test::filtered_spec(32)), only10);
  spec.forms = {"constant"};
  const Calibration c10 = calibrate(d10, spec);
  EXPECT_FALSE(c10.best().cv_ratio.available);
  EXPECT_EQ(c10.rank_by, RankBy::aic);
  EXPECT_FALSE(c10.rank_note.empty());
}

/// Nine points (3 ratios x Delta* = 1, 2, 3) drawn from the filtered form: exp_blend has 8 parameters, so
/// n = p + 1 and its AICc is undefined, while it fits the nine points almost exactly.
Dataset nine_points() {
  SyntheticSpec s = test::filtered_spec(37);
  s.delta_star = {1.0, 2.0, 3.0};
  s.replicates = 1;
  return build_dataset(make_synthetic_runs(s), {});
}

// A fit the closure would refuse as a model (omega <= 0 at a point of the data's box, which reaches below
// Delta* = 1 here: exp_plateau's plateau term P exceeds 1 there) ranks last, with a note, before anything is
// written; with only such forms there is nothing to write (ssdrag-calibrate then stops with a FitError).
TEST(Calibration, AFitTheClosureWouldRefuseRanksLastAndIsMarked) {
  SyntheticSpec s = test::filtered_spec(41);
  s.ratios = {5.0, 8.0};
  s.delta_star = {0.9, 1.0, 1.5, 2.0, 3.0};  // the smallest CV edge may be below d_s + d_b (above d_b: r <= 9)
  s.replicates = 1;
  const Dataset data = build_dataset(make_synthetic_runs(s), {});
  ASSERT_LT(data.range().delta_star[0], 1.0);
  FitSpec spec = quick_spec();
  spec.forms = {"exp_plateau", "constant"};
  spec.bootstrap.replicates = 0;
  spec.cross_validation = false;
  // Held where omega_inf - (omega_inf - omega_1) exp(0.1 / lambda) < 0 at Delta* = 0.9.
  spec.form_bounds["exp_plateau"] = {{"omega_1", {0.1, 0.11}}, {"omega_inf", {2.0, 2.1}}, {"lambda", {0.05, 0.06}}};
  const Calibration cal = calibrate(data, spec);
  ASSERT_EQ(cal.ranked.size(), 2u);
  EXPECT_EQ(cal.best().fit.name(), "constant");
  EXPECT_TRUE(cal.best().unusable.empty()) << cal.best().unusable;
  const FormOutcome& plateau = cal.ranked.back();
  ASSERT_EQ(plateau.fit.name(), "exp_plateau");
  EXPECT_NE(plateau.unusable.find("inside the validity box"), std::string::npos) << plateau.unusable;
  EXPECT_NE(cal.rank_note.find("not usable as closure models, ranked last and not written: exp_plateau"),
            std::string::npos) << cal.rank_note;
  EXPECT_NO_THROW((void)make_model(cal.best(), data, spec, ranking_summary(cal)));
  EXPECT_NE(ranking_summary(cal).find("exp_plateau (not usable as a closure model)"), std::string::npos)
      << ranking_summary(cal);
  spec.forms = {"exp_plateau"};
  const Calibration only = calibrate(data, spec);
  EXPECT_FALSE(only.best().unusable.empty());
}

// Every registered form asked for (no forms named): a form with as many parameters as points or more
// (exp_blend_coupled, 10, on nine points) is left out and named, the others fitted and ranked; named, it stops
// the fit with the FitError that says why.
TEST(Calibration, EveryFormLeavesOutAFormWithMoreParametersThanPoints) {
  const Dataset data = nine_points();
  ASSERT_EQ(data.points.size(), 9u);
  FitSpec spec = quick_spec();
  spec.bootstrap.replicates = 0;
  spec.cross_validation = false;
  const Calibration cal = calibrate(data, spec);  // spec.forms empty: every registered form
  std::vector<std::string> fitted;
  for (const FormOutcome& o : cal.ranked) fitted.push_back(o.fit.name());
  std::sort(fitted.begin(), fitted.end());
  EXPECT_EQ(fitted, (std::vector<std::string>{"constant", "exp_blend", "exp_plateau", "filtered", "power_plateau"}));
  EXPECT_NE(cal.rank_note.find("not fitted, too few points (9) for their parameters: exp_blend_coupled (10 "
                               "parameters, needs 11 points)"),
            std::string::npos) << cal.rank_note;
  EXPECT_EQ(cal.not_fitted, std::vector<std::string>{"exp_blend_coupled"});
  // The model file's ranking says so too.
  EXPECT_NE(ranking_summary(cal).find("; not fitted (too few points): exp_blend_coupled"), std::string::npos)
      << ranking_summary(cal);
  spec.forms = {"exp_blend_coupled"};
  try {
    (void)calibrate(data, spec);
    FAIL() << "a named form with too few points must stop the fit";
  } catch (const FitError& e) {
    EXPECT_NE(std::string(e.what()).find("'exp_blend_coupled' has 10 parameters but only 9 data points"),
              std::string::npos) << e.what();
  }
}

// D4: under aicc a form with n <= p + 1 ranks last (its AICc is infinite), it does not win with the plain AIC.
TEST(Calibration, AiccRanksAFormWithTooFewPointsLast) {
  const Dataset data = nine_points();
  ASSERT_EQ(data.points.size(), 9u);
  FitSpec spec = quick_spec();
  spec.forms = {"constant", "filtered", "exp_blend"};
  spec.bootstrap.replicates = 0;
  spec.cross_validation = false;
  spec.rank_by = RankBy::aicc;
  const Calibration cal = calibrate(data, spec);
  std::printf("%s", ranking_table(cal).c_str());
  ASSERT_EQ(cal.ranked.size(), 3u);
  EXPECT_EQ(cal.rank_by, RankBy::aicc);
  const FormOutcome& blend = cal.ranked.back();
  ASSERT_EQ(blend.fit.name(), "exp_blend");
  EXPECT_LT(blend.fit.aic, cal.ranked[0].fit.aicc);  // with AICc = AIC it would have been first
  EXPECT_EQ(blend.fit.aicc, std::numeric_limits<double>::infinity());
  EXPECT_EQ(blend.score, std::numeric_limits<double>::infinity());
  EXPECT_EQ(cal.best().fit.name(), "filtered");
  EXPECT_DOUBLE_EQ(cal.best().fit.aicc, cal.best().fit.aic + 40.0 / 4.0);  // 2 p (p + 1) / (n - p - 1), p = 4
  EXPECT_EQ(cal.ranked[1].fit.name(), "constant");
  EXPECT_NE(cal.rank_note.find("exp_blend (AICc undefined: n = 9 <= p + 1 = 9)"), std::string::npos) << cal.rank_note;
  // Shown as such in the table (printed and in summary.md) and in the model file's ranking.
  const std::string table = ranking_table(cal);
  EXPECT_NE(table.find("| 3 | exp_blend | 8 |"), std::string::npos) << table;
  EXPECT_NE(table.find("| inf (n <= p + 1) |"), std::string::npos) << table;
  EXPECT_NE(table.find("exp_blend (n = 9, p = 8); ranked last by AICc"), std::string::npos) << table;
  EXPECT_EQ(ranking_summary(cal),
            "ranked by aicc: filtered constant exp_blend (AICc undefined: n = 9 <= p + 1 = 9)");
  const ssdrag::CorrectionModel m = make_model(cal.best(), data, spec, ranking_summary(cal));
  EXPECT_NE(m.provenance().note.find("ranked by aicc: filtered constant exp_blend (AICc undefined"), std::string::npos);

  // The default criterion, AIC, is defined for every form: the order is that of the AIC values.
  spec.rank_by = RankBy::aic;
  const Calibration by_aic = calibrate(data, spec);
  EXPECT_EQ(by_aic.rank_by, RankBy::aic);
  EXPECT_TRUE(by_aic.rank_note.empty()) << by_aic.rank_note;
  for (std::size_t i = 1; i < by_aic.ranked.size(); ++i) {
    EXPECT_LT(by_aic.ranked[i - 1].fit.aic, by_aic.ranked[i].fit.aic);
    EXPECT_EQ(by_aic.ranked[i].score, by_aic.ranked[i].fit.aic);
  }
  EXPECT_EQ(ranking_summary(by_aic).find("undefined"), std::string::npos);
}

// The same for cross-validation: a form whose folds are all skipped (too few training points for its
// parameters) ranks last under cv_run; the others keep their CV ranking instead of everybody falling back to AIC.
TEST(Calibration, CrossValidationRanksAFormWithSkippedFoldsLast) {
  const Dataset data = nine_points();
  FitSpec spec = quick_spec();
  spec.forms = {"exp_blend", "constant", "filtered"};
  spec.bootstrap.replicates = 0;
  spec.rank_by = RankBy::cv_run;
  const Calibration cal = calibrate(data, spec);
  ASSERT_EQ(cal.ranked.size(), 3u);
  EXPECT_EQ(cal.rank_by, RankBy::cv_run);
  EXPECT_EQ(cal.ranked.back().fit.name(), "exp_blend");
  EXPECT_FALSE(cal.ranked.back().cv_run.available);  // 6 training points for 8 parameters in every fold
  EXPECT_EQ(cal.ranked.back().cv_run.folds.size(), 3u);
  for (const CvFold& f : cal.ranked.back().cv_run.folds) EXPECT_TRUE(f.skipped) << f.held_out;
  EXPECT_LT(cal.ranked[0].cv_run.weighted_rms, cal.ranked[1].cv_run.weighted_rms);
  EXPECT_EQ(cal.ranked[0].score, cal.ranked[0].cv_run.weighted_rms);
  EXPECT_EQ(cal.ranked[0].cv_run.n_predicted, 9u);
  EXPECT_NE(cal.rank_note.find("ranked last (no cv_run score): exp_blend (leave-one-run-out CV predicted 0 of the 9"),
            std::string::npos) << cal.rank_note;
  EXPECT_NE(ranking_summary(cal).find("exp_blend (CV incomplete: 0 of the 9 held-out points others predicted)"),
            std::string::npos)
      << ranking_summary(cal);
}

TEST(Calibration, UnknownFormListsTheValidOnes) {
  const Dataset data = build_dataset(make_synthetic_runs(test::filtered_spec(33)), {});
  FitSpec spec = quick_spec();
  spec.forms = {"filtred"};
  try {
    (void)calibrate(data, spec);
    FAIL();
  } catch (const SpecError& e) {
    EXPECT_NE(std::string(e.what()).find("filtered"), std::string::npos);
  }
}

TEST(FitSpecFile, ParsesAndRejectsUnknownKeys) {
  FitSpec s;
  parse_fit_spec(R"(
[fit]
forms = ["filtered", "constant"]
seed = 5
starts = 3
global = "GN_MLSL_LDS"
local = "LD_LBFGS"
rank_by = "bic"
scale_covariance = false
[fit.bounds.filtered]
lambda = [0.1, 5.0]
[bootstrap]
replicates = 10
level = 0.9
[exclude]
ratios = [15.0]
delta_star_min = 1.1
max_edge_over_stream_width = 0.9
require_same_materials = false
[provenance]
campaign = "test"
)",
                 "spec.toml", s);
  EXPECT_EQ(s.forms, (std::vector<std::string>{"filtered", "constant"}));
  EXPECT_EQ(s.fit.seed, 5u);
  EXPECT_EQ(s.bootstrap.seed, 5u);
  EXPECT_EQ(s.fit.global_algorithm, "GN_MLSL_LDS");
  EXPECT_EQ(s.rank_by, RankBy::bic);
  EXPECT_FALSE(s.fit.scale_covariance);
  EXPECT_EQ(s.options_for("filtered").bounds.size(), 1u);
  EXPECT_TRUE(s.options_for("constant").bounds.empty());
  EXPECT_EQ(s.bootstrap.replicates, 10u);
  EXPECT_DOUBLE_EQ(*s.exclude.delta_star_min, 1.1);
  EXPECT_DOUBLE_EQ(*s.exclude.max_edge_over_stream_width, 0.9);
  EXPECT_FALSE(s.exclude.require_same_materials);
  EXPECT_EQ(s.campaign, "test");
  expect_spec_error("[exclude]\nmax_edge_over_stream_width = 0.0\n", "zero.toml",
                    {"zero.toml", "exclude.max_edge_over_stream_width", "> 0"});
  expect_spec_error("[exclude]\ndelta_min = 1.0\n", "bad.toml", {"bad.toml", "exclude.delta_min"});
  EXPECT_THROW(parse_fit_spec("[fit]\nseed = \"x\"\n", "bad.toml", s), SpecError);
  EXPECT_THROW(parse_fit_spec("[fit]\nrank_by = \"best\"\n", "bad.toml", s), SpecError);
  EXPECT_THROW(parse_fit_spec("[fit\n", "bad.toml", s), SpecError);
}

TEST(Report, TablesAndSummaryWithoutFigures) {
  const auto dir = test::scratch("report");
  const Dataset data = build_dataset(make_synthetic_runs(test::filtered_spec(34)), {});
  FitSpec spec = quick_spec();
  spec.forms = {"filtered", "power_plateau"};
  const Calibration cal = calibrate(data, spec);
  ReportOptions ro;
  ro.figures = false;
  const ReportStatus st = write_report(dir, data, cal, spec, ro);
  for (const char* f : {"points.csv", "curves.csv", "forms.csv", "coverage.csv", "summary.md"})
    EXPECT_TRUE(fs::exists(dir / f)) << f;
  // A fit's figures call each form's omega by the form's name.
  EXPECT_NE(slurp(dir / "forms.csv").find(",\"filtered\"\n"), std::string::npos) << slurp(dir / "forms.csv");
  const std::string md = slurp(dir / "summary.md");
  EXPECT_NE(md.find("## Ranking"), std::string::npos);
  EXPECT_NE(md.find("leave-one-ratio-out cross-validation"), std::string::npos);
  EXPECT_NE(md.find("GN_DIRECT_L"), std::string::npos);
  EXPECT_NE(md.find("| 1 | filtered |"), std::string::npos);
  EXPECT_NE(md.find("Range (validity box): Delta* [1, 5], r [5, 15]"), std::string::npos) << md;  // a fit's: the data's
  EXPECT_NE(md.find("Materials (the same in every run):\n\n- `synthetic glass` (6 runs)\n"), std::string::npos) << md;
  // Where the points are: the coverage a fit of them writes, one column per Delta* of the data.
  ASSERT_NE(md.find("### Coverage"), std::string::npos);
  EXPECT_EQ(md.find("not the evaluated model's coverage"), std::string::npos);  // a fit's report: it is the model's
  {
    std::vector<ssdrag::CorrectionPoint> xs;
    for (const DataPoint& p : data.points) xs.push_back(p.x);
    std::ostringstream header;
    header << std::setprecision(4) << "| Delta* |";
    for (double d : ssdrag::Coverage::of_points(xs).delta_star) header << " " << d << " |";
    header << "\n";
    EXPECT_NE(md.find(header.str()), std::string::npos) << header.str();
  }
  // The band of the curves brackets the curve.
  std::size_t rows = 0;
  for (const std::vector<double>& v : curve_rows(dir / "curves.csv")) {
    ASSERT_EQ(v.size(), 6u);
    EXPECT_LE(v[4], v[3] + 1e-12);
    EXPECT_GE(v[5], v[3] - 1e-12);
    ++rows;
  }
  EXPECT_EQ(rows, 2u * 3u * 60u);
}

// A sem floor that raises every sem: the summary says so, with the chi2 of the measured sems (larger), and
// tells a floor standing in for a misfit (constant fitted to filtered data) from one larger than the misfit
// (the form the data were drawn from).
TEST(Report, SemFloorSummaryGivesTheMeasuredChi2) {
  ExclusionRules rules;
  rules.sem_floor_relative = 0.2;  // far above the synthetic runs' 5 % window noise
  const Dataset data = build_dataset(make_synthetic_runs(test::filtered_spec(36)), rules);
  FitSpec spec = quick_spec();
  spec.forms = {"filtered"};
  spec.bootstrap.replicates = 0;
  spec.cross_validation = false;
  const Calibration cal = calibrate(data, spec);
  double chi2 = 0.0;
  for (const DataPoint& p : data.points) chi2 += std::pow((cal.best().fit.omega(p.x) - p.omega) / p.sem_measured, 2);
  const double dof = static_cast<double>(data.points.size() - 4);
  const std::string s = sem_floor_summary(data, cal);
  EXPECT_NE(s.find("raised " + std::to_string(data.points.size()) + " of " + std::to_string(data.points.size())),
            std::string::npos) << s;
  std::ostringstream expect;
  expect << std::setprecision(4) << chi2 / dof;
  EXPECT_NE(s.find("chi2/dof = " + expect.str()), std::string::npos) << s << " (expected " << expect.str() << ")";
  EXPECT_GT(chi2 / dof, cal.best().fit.reduced_chi2);
  EXPECT_LT(chi2 / dof, 1.0 + 3.0 * std::sqrt(2.0 / dof));  // the true form: within the measured errors
  EXPECT_NE(s.find("the floor is larger than the misfit"), std::string::npos) << s;
  EXPECT_EQ(s.find("model-discrepancy"), std::string::npos) << s;
  EXPECT_NE(s.find(" as fitted): the fit is within"), std::string::npos) << s;
  // The same model evaluated from its file (the report command) was not fitted there: the chi2 is on these
  // runs, against the raised sems' chi2/dof; per point (chi2/n) on runs it was not fitted to.
  const ssdrag::CorrectionModel model = make_model(cal.best(), data, spec);
  const std::string own = sem_floor_summary(data, evaluate_model(model, data));
  EXPECT_NE(own.find(", chi2/dof = " + expect.str() + " on these runs (against "), std::string::npos) << own;
  EXPECT_NE(own.find(" with the raised sems): the model is within the measured errors"), std::string::npos) << own;
  EXPECT_EQ(own.find("fitted"), std::string::npos) << own;
  ExclusionRules others_rules = rules;
  others_rules.runs = {data.runs.front().path};
  const Dataset others = build_dataset(make_synthetic_runs(test::filtered_spec(36)), others_rules);
  const std::string other = sem_floor_summary(others, evaluate_model(model, others));
  EXPECT_NE(other.find(", chi2/n = "), std::string::npos) << other;
  EXPECT_EQ(other.find("fitted"), std::string::npos) << other;
  FitSpec wrong = spec;
  wrong.forms = {"constant"};
  const std::string misfit = sem_floor_summary(data, calibrate(data, wrong));
  EXPECT_NE(misfit.find("model-discrepancy"), std::string::npos) << misfit;
  // No floor: nothing to say.
  const Dataset plain = build_dataset(make_synthetic_runs(test::filtered_spec(36)), {});
  EXPECT_EQ(sem_floor_summary(plain, calibrate(plain, spec)), "");
}

// `report` on a model file: the model evaluated on the data has the fit's chi2, and delta-method bands.
TEST(Report, EvaluateModelFromItsFile) {
  const auto dir = test::scratch("evaluate_model");
  const Dataset data = build_dataset(make_synthetic_runs(test::filtered_spec(35)), {});
  FitSpec spec = quick_spec();
  spec.forms = {"filtered"};
  spec.bootstrap.replicates = 0;
  const Calibration cal = calibrate(data, spec);
  ssdrag::save_model(make_model(cal.best(), data, spec), dir / "m.toml");
  const Calibration ev = evaluate_model(ssdrag::load_model(dir / "m.toml"), data);
  ASSERT_EQ(ev.ranked.size(), 1u);
  EXPECT_NEAR(ev.best().fit.chi2, cal.best().fit.chi2, 1e-9 * cal.best().fit.chi2);
  // Its own runs: n - p degrees of freedom, as the fit; other runs (a subset here): n.
  EXPECT_NEAR(ev.best().fit.reduced_chi2, cal.best().fit.reduced_chi2, 1e-9 * cal.best().fit.reduced_chi2);
  ExclusionRules drop_one;
  drop_one.runs = {data.runs.front().path};
  const Dataset others = build_dataset(make_synthetic_runs(test::filtered_spec(35)), drop_one);
  const Calibration ev2 = evaluate_model(ssdrag::load_model(dir / "m.toml"), others);
  EXPECT_DOUBLE_EQ(ev2.best().fit.reduced_chi2, ev2.best().fit.chi2 / static_cast<double>(ev2.best().fit.n));
  EXPECT_NE(ev2.rank_note.find("not fitted to"), std::string::npos) << ev2.rank_note;
  // Its own runs named by other paths (moved, or relative where the fit had absolute ones): still its own.
  std::vector<RunData> moved = make_synthetic_runs(test::filtered_spec(35));
  for (RunData& run : moved) run.path = "elsewhere/" + run.path;
  const Calibration ev_moved = evaluate_model(ssdrag::load_model(dir / "m.toml"), build_dataset(moved, {}));
  EXPECT_NEAR(ev_moved.best().fit.reduced_chi2, cal.best().fit.reduced_chi2, 1e-9 * cal.best().fit.reduced_chi2);
  EXPECT_EQ(ev_moved.rank_note.find("not fitted to"), std::string::npos) << ev_moved.rank_note;
  for (std::size_t k = 0; k < 4; ++k) EXPECT_NEAR(ev.best().fit.sigma[k], cal.best().fit.sigma[k], 1e-12);
  ReportOptions ro;
  ro.figures = false;
  ro.model_file = (dir / "m.toml").string();
  (void)write_report(dir / "rep", data, ev, spec, ro);
  EXPECT_NE(slurp(dir / "rep" / "curves.csv").find("delta-method"), std::string::npos);
  // The figures call its omega the model file's, not a fit's (forms.csv's label column).
  EXPECT_NE(slurp(dir / "rep" / "forms.csv").find(",\"m.toml: filtered\"\n"), std::string::npos)
      << slurp(dir / "rep" / "forms.csv");
  // The Data section tells the data's range from the model's box (here the same: its own runs).
  const std::string md = slurp(dir / "rep" / "summary.md");
  EXPECT_NE(md.find("Range of the data: Delta* [1, 5], r [5, 15], <alpha_s> ["), std::string::npos) << md;
  EXPECT_NE(md.find("; the model's validity box: Delta* [1, 5], r [5, 15], alpha_s ["), std::string::npos) << md;
  EXPECT_EQ(md.find("Range (validity box)"), std::string::npos) << md;
  // One model is scored, not ranked.
  EXPECT_NE(md.find("\n## Score\n\nOne model evaluated from its file"), std::string::npos) << md;
  EXPECT_EQ(md.find("Ranked by"), std::string::npos) << md;

  // A model evaluated where its box does not reach: omega as the closure gives it, clamped into the box
  // (the synthetic points reach Delta* = 5; this model's box stops at 2).
  const ssdrag::CorrectionModel fitted = ssdrag::load_model(dir / "m.toml");
  ssdrag::ValidityBox small = fitted.validity();
  small.delta_star = {1.0, 2.0};
  const ssdrag::CorrectionModel boxed(fitted.form(), {fitted.parameters().begin(), fitted.parameters().end()}, small,
                                      fitted.provenance(), {fitted.covariance().begin(), fitted.covariance().end()});
  const Calibration ev3 = evaluate_model(boxed, data);
  double chi2 = 0.0;
  std::size_t outside = 0;
  for (const DataPoint& p : data.points) {
    bool clamped = false;
    const double w = boxed.omega(p.x, &clamped);
    EXPECT_EQ(ev3.best().fit.omega(p.x), w) << data.describe(p);
    if (clamped) {
      ++outside;
      EXPECT_NE(w, boxed.form().value(boxed.parameters(), p.x)) << "the clamp changes omega at " << data.describe(p);
    }
    chi2 += std::pow((w - p.omega) / p.sem, 2);
  }
  EXPECT_GT(outside, 3u);
  EXPECT_NEAR(ev3.best().fit.chi2, chi2, 1e-12 * chi2);
  EXPECT_GT(ev3.best().fit.chi2, ev.best().fit.chi2);  // the clamp costs on those points
  // The report's curves and their bands are the clamped model's: omega inside its own band everywhere.
  (void)write_report(dir / "rep3", data, ev3, spec, ro);
  EXPECT_NE(slurp(dir / "rep3" / "summary.md").find("not the evaluated model's coverage"), std::string::npos);
  EXPECT_NE(slurp(dir / "rep3" / "summary.md").find("Range of the data: Delta* [1, 5]"), std::string::npos);
  EXPECT_NE(slurp(dir / "rep3" / "summary.md").find("the model's validity box: Delta* [1, 2], r [5, 15]"),
            std::string::npos);
  std::size_t rows = 0, beyond_box = 0, wide = 0, past_one = 0;
  for (const std::vector<double>& v : curve_rows(dir / "rep3" / "curves.csv")) {
    ASSERT_GE(v.size(), 6u);
    ++rows;
    beyond_box += v[1] > 2.0 ? 1 : 0;
    EXPECT_LE(v[4], v[3] + 1e-12) << "Delta* " << v[1];  // lo <= omega <= hi
    EXPECT_GE(v[5], v[3] - 1e-12) << "Delta* " << v[1];
    if (v[1] > 1.0) {  // filtered is 1 at Delta* = 1 whatever its parameters: no band there
      ++past_one;
      wide += v[5] > v[4] ? 1 : 0;
    }
  }
  EXPECT_EQ(wide, past_one) << "every band beyond Delta* = 1 has a width (the model's covariance)";
  EXPECT_GT(beyond_box, 10u) << "the curves reach beyond the box (Delta* > 2) out of " << rows;
}

// The command line end to end: synthetic runs, fit, model file, report with figures (when Debian's Python
// with matplotlib is there), and a bad input's exit code and message.
TEST(CommandLine, SyntheticFitReportAndBadInput) {
  const auto dir = test::scratch("cli");
  const std::string exe = SSDRAG_CALIBRATE_EXE;
  const std::string runs = (dir / "runs").string();
  ASSERT_EQ(std::system((exe + " synthetic -o " + runs + " --form filtered --param -0.5 1.5 0.8 0.5 --seed 3 > " +
                         (dir / "syn.log").string())
                            .c_str()),
            0);
  const bool figures = fs::exists("/usr/bin/python3") &&
                       std::system("/usr/bin/python3 -c 'import matplotlib' > /dev/null 2>&1") == 0;
  const std::string model = (dir / "model.toml").string();
  const std::string cmd = exe + " fit " + runs + "/synthetic_r5_0.h5 " + runs + "/synthetic_r10_0.h5 " + runs +
                          "/synthetic_r15_0.h5 --form filtered --form constant --bootstrap 30 -o " + model + " --models-dir " +
                          (dir / "models").string() +
                          " --report " + (dir / "report").string() + (figures ? "" : " --no-figures") + " > " +
                          (dir / "fit.log").string() + " 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << slurp(dir / "fit.log");
  const ssdrag::CorrectionModel m = ssdrag::load_model(model);
  EXPECT_EQ(m.form().name(), "filtered");
  EXPECT_EQ(ssdrag::load_model(dir / "models" / "constant.toml").form().name(), "constant");
  EXPECT_TRUE(fs::exists(dir / "report" / "parameters.csv"));
  EXPECT_NE(slurp(dir / "fit.log").find("GN_DIRECT_L"), std::string::npos);
  if (figures) {
    for (const char* f : {"omega_vs_delta.png", "omega_vs_delta.svg", "omega_vs_alpha.png", "residuals.svg",
                          "parity.png", "coverage.png", "coverage.svg"}) {
      EXPECT_TRUE(fs::exists(dir / "report" / f)) << f;
    }
  }
  // A fit spec through the command line: its exclusions are applied and printed.
  const fs::path spec = dir / "fit.toml";
  std::ofstream(spec) << "[fit]\nforms = [\"constant\"]\ncross_validation = false\n[bootstrap]\nreplicates = 0\n"
                         "[exclude]\nratios = [15.0]\n";
  const std::string with_spec = exe + " fit " + runs + "/synthetic_r5_0.h5 " + runs + "/synthetic_r15_0.h5 --spec " +
                                spec.string() + " -o " + (dir / "spec_model.toml").string() + " > " +
                                (dir / "spec.log").string() + " 2>&1";
  ASSERT_EQ(std::system(with_spec.c_str()), 0) << slurp(dir / "spec.log");
  EXPECT_NE(slurp(dir / "spec.log").find("run excluded by size ratio r = 15"), std::string::npos) << slurp(dir / "spec.log");
  EXPECT_EQ(ssdrag::load_model(dir / "spec_model.toml").form().name(), "constant");
  // ... and its [exclude] rules in `report`, with --campaign naming the fit's campaign.
  const std::string rep = exe + " report " + (dir / "spec_model.toml").string() + " " + runs + "/synthetic_r5_0.h5 " +
                          runs + "/synthetic_r15_0.h5 --spec " + spec.string() + " --no-figures --out " +
                          (dir / "rep").string() + " > " + (dir / "rep.log").string() + " 2>&1";
  ASSERT_EQ(std::system(rep.c_str()), 0) << slurp(dir / "rep.log");
  EXPECT_NE(slurp(dir / "rep.log").find("run excluded by size ratio r = 15"), std::string::npos) << slurp(dir / "rep.log");
  const std::string named = exe + " fit " + runs + "/synthetic_r5_0.h5 --spec " + spec.string() +
                            " --campaign my-campaign -o " + (dir / "named.toml").string() + " > /dev/null 2>&1";
  ASSERT_EQ(std::system(named.c_str()), 0);
  EXPECT_EQ(ssdrag::load_model(dir / "named.toml").provenance().campaign, "my-campaign");

  // Too few points for the form: exit code 2 and a message naming the form.
  const std::string bad = exe + " fit " + runs + "/synthetic_r5_0.h5 --delta-max 1.3 --form filtered -o " +
                          (dir / "bad.toml").string() + " > " + (dir / "bad.log").string() + " 2>&1";
  const int rc = std::system(bad.c_str());
  EXPECT_TRUE(WIFEXITED(rc) && WEXITSTATUS(rc) == 2);
  EXPECT_NE(slurp(dir / "bad.log").find("form 'filtered' has 4 parameters"), std::string::npos) << slurp(dir / "bad.log");
  EXPECT_FALSE(fs::exists(dir / "bad.toml"));
}
