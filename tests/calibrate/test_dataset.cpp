#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "calibrate/dataset.hpp"
#include "calibrate/error.hpp"
#include "calibrate/fit.hpp"
#include "helpers.hpp"
#include "ssdrag/correction_registry.hpp"

using namespace ssdrag::calibrate;

namespace {

std::vector<RunData> runs() { return make_synthetic_runs(test::filtered_spec(5)); }

/// Expects build_dataset to throw DataError whose message contains every fragment.
void expect_data_error(std::vector<RunData> r, const ExclusionRules& rules, std::initializer_list<const char*> parts) {
  try {
    (void)build_dataset(std::move(r), rules);
    ADD_FAILURE() << "expected DataError";
  } catch (const DataError& e) {
    for (const char* p : parts) EXPECT_NE(std::string(e.what()).find(p), std::string::npos) << e.what();
  }
}

}  // namespace

TEST(Dataset, OnePointPerRunAndEdge) {
  const Dataset d = build_dataset(runs(), {});
  EXPECT_EQ(d.runs.size(), 6u);
  EXPECT_EQ(d.points.size(), 6u * 8u);
  EXPECT_TRUE(d.exclusions.empty());
  EXPECT_EQ(d.ratios(), (std::vector<double>{5.0, 10.0, 15.0}));
  const auto& p = d.points[3];
  EXPECT_EQ(p.window_omega.size(), 34u);  // 40 windows, 6 transient
  EXPECT_DOUBLE_EQ(p.x.delta_star, 2.0);
  const auto box = d.range();
  EXPECT_DOUBLE_EQ(box.delta_star[0], 1.0);
  EXPECT_DOUBLE_EQ(box.delta_star[1], 5.0);
  EXPECT_DOUBLE_EQ(box.ratio[1], 15.0);
}

TEST(Dataset, EveryExclusionIsReported) {
  ExclusionRules rules;
  rules.ratios = {15.0};
  rules.runs = {"r10_1"};
  rules.delta_star_max = 4.5;
  const Dataset d = build_dataset(runs(), rules);
  // 6 runs - 2 (r = 15) - 1 (r10_1) = 3 runs; each loses the Delta* = 5 edge.
  EXPECT_EQ(d.runs.size(), 3u);
  EXPECT_EQ(d.points.size(), 3u * 7u);
  EXPECT_EQ(d.exclusions.size(), 3u + 3u);
  std::size_t whole = 0;
  for (const auto& e : d.exclusions) {
    EXPECT_FALSE(e.reason.empty());
    if (!e.edge) ++whole;
    else EXPECT_DOUBLE_EQ(e.delta_star, 5.0);
  }
  EXPECT_EQ(whole, 3u);
}

TEST(Dataset, CvEdgesWiderThanTheStreamAreExcludedByRule) {
  std::vector<RunData> r = runs();
  // Run 0's stream is 2.7 (d_s + d_b) wide: its edges Delta* > 2.7 are not filled by the stream; run 1 gives no
  // width (its rule does not apply); the others are wider than every CV.
  r[0].stream_width_m = 2.7 * (r[0].d_small_m + r[0].d_big_m);
  for (std::size_t i = 2; i < r.size(); ++i) r[i].stream_width_m = 1.0;
  ExclusionRules rules;
  EXPECT_TRUE(build_dataset(r, rules).exclusions.empty());  // off unless asked for
  rules.max_edge_over_stream_width = 1.0;
  const Dataset d = build_dataset(r, rules);
  std::size_t expected = 0;
  for (std::size_t e = 0; e < r[0].edges(); ++e) expected += r[0].delta_star(e) > 2.7 ? 1 : 0;
  ASSERT_GT(expected, 0u);
  ASSERT_EQ(d.exclusions.size(), expected);
  for (const auto& x : d.exclusions) {
    EXPECT_EQ(x.run, r[0].path);
    EXPECT_GT(x.delta_star, 2.7);
    EXPECT_NE(x.reason.find("stream width"), std::string::npos) << x.reason;
  }
  EXPECT_EQ(d.points.size(), 6u * 8u - expected);
  // Run 1 has no width: the rule is not applied to it, and the data set says so.
  ASSERT_EQ(d.notes.size(), 1u);
  EXPECT_NE(d.notes[0].find(r[1].path), std::string::npos) << d.notes[0];
  EXPECT_NE(d.notes[0].find("not applied"), std::string::npos) << d.notes[0];
}

TEST(Dataset, NoSteadyWindowsIsAnError) {
  auto r = runs();
  std::fill(r[2].steady.begin(), r[2].steady.end(), 0);
  expect_data_error(r, {}, {"synthetic_r10_0.h5", "steady windows"});
}

TEST(Dataset, NanOrNonPositiveOmegaIsAnErrorNamingThePoint) {
  auto r = runs();
  r[1].omega_mean[2] = std::nan("");
  expect_data_error(r, {}, {"synthetic_r5_1.h5", "edge 2", "Delta* = 1.5", "omega_mean"});
  r = runs();
  r[0].omega_mean[4] = -0.1;
  expect_data_error(r, {}, {"synthetic_r5_0.h5", "edge 4", "omega_mean"});
  r = runs();
  r[0].omega_sem[0] = 0.0;
  expect_data_error(r, {}, {"synthetic_r5_0.h5", "edge 0", "omega_sem"});
  r = runs();
  r[3].omega[10 * r[3].edges() + 1] = std::nan("");  // a steady window
  expect_data_error(r, {}, {"synthetic_r10_1.h5", "edge 1", "steady window 10"});
  // An excluded bad point is not an error.
  r = runs();
  r[0].omega_mean[7] = std::nan("");
  ExclusionRules rules;
  rules.delta_star_max = 4.5;
  EXPECT_NO_THROW((void)build_dataset(r, rules));
  // skip_invalid_points turns the error into a reported exclusion.
  r = runs();
  r[1].omega_mean[2] = std::nan("");
  ExclusionRules skip;
  skip.skip_invalid_points = true;
  const Dataset d = build_dataset(r, skip);
  EXPECT_EQ(d.points.size(), 6u * 8u - 1u);
  ASSERT_EQ(d.exclusions.size(), 1u);
  EXPECT_NE(d.exclusions[0].reason.find("omega_mean"), std::string::npos);
  EXPECT_EQ(*d.exclusions[0].edge, 2u);
}

TEST(Dataset, SemFloorRaisesAndReports) {
  auto r = runs();
  r[0].omega_sem[3] = 1e-6;
  ExclusionRules rules;
  rules.sem_floor_relative = 0.001;
  const Dataset d = build_dataset(r, rules);
  ASSERT_EQ(d.adjustments.size(), 1u);
  EXPECT_EQ(*d.adjustments[0].edge, 3u);
  EXPECT_DOUBLE_EQ(d.points[3].sem, 0.001 * d.points[3].omega);
  EXPECT_EQ(d.points[3].sem_measured, 1e-6);  // the run's own sem is kept
  EXPECT_EQ(d.points[2].sem_measured, d.points[2].sem);
  EXPECT_EQ(d.points.size(), 48u);
}

TEST(Dataset, MismatchedMaterialsWhenForbidden) {
  auto r = runs();
  r[4].materials = "steel";
  expect_data_error(r, {}, {"different materials", "synthetic_r15_0.h5", "steel"});
  ExclusionRules rules;
  rules.require_same_materials = false;
  EXPECT_NO_THROW((void)build_dataset(r, rules));
}

// What a fit's provenance records: each distinct description once, in the runs' order; a run that does not
// say is named as such, and nothing is recorded when no run says.
TEST(Dataset, DistinctMaterialsOfTheRuns) {
  EXPECT_EQ(build_dataset(runs(), {}).materials(), (std::vector<std::string>{"synthetic glass"}));
  auto r = runs();
  r[1].materials = "steel";
  r[3].materials = "";
  r[5].materials = "steel";
  ExclusionRules rules;
  rules.require_same_materials = false;
  EXPECT_EQ(build_dataset(r, rules).materials(),
            (std::vector<std::string>{"synthetic glass", "steel", unknown_materials}));
  for (RunData& run : r) run.materials.clear();
  EXPECT_TRUE(build_dataset(r, rules).materials().empty());
}

TEST(Dataset, TooFewPointsForTheParameters) {
  ExclusionRules rules;
  rules.ratios = {5.0, 15.0};
  rules.runs = {"r10_1"};
  rules.delta_star_max = 1.6;  // 3 points left
  const Dataset d = build_dataset(runs(), rules);
  ASSERT_EQ(d.points.size(), 3u);
  const auto obs = observations_of(d.points);
  try {
    (void)fit_form(ssdrag::correction_form("filtered"), obs, {});
    FAIL() << "expected FitError";
  } catch (const FitError& e) {
    EXPECT_NE(std::string(e.what()).find("filtered"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("4 parameters"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("3 data points"), std::string::npos);
  }
  EXPECT_NO_THROW((void)fit_form(ssdrag::correction_form("constant"), obs, {}));
}
