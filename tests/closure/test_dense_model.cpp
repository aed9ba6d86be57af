// The shipped model for dense cells (data/models/dense.toml: the reference and dense campaigns fitted
// together), against the DEM points it was fitted to and the paper's trends where it has data: what a solver
// of a bubbling bed, whose cells reach alpha_s 0.4 and more, loads instead of the built-in default.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "default_points.hpp"
#include "ssdrag/coverage.hpp"
#include "ssdrag/error.hpp"
#include "ssdrag/model_file.hpp"

namespace ssdrag {
namespace {

const CorrectionModel& dense() { return built_in_model("dense"); }

const std::vector<test::ReferencePoint>& points() {
  static const std::vector<test::ReferencePoint> p = test::read_reference_points(SSDRAG_DENSE_POINTS_PATH);
  return p;
}

// Built in by name, it is the shipped file (which the install puts in share/ssdrag/models/).
TEST(DenseModel, TheBuiltInIsTheShippedFile) {
  const CorrectionModel file = load_model(SSDRAG_DENSE_MODEL_PATH);
  EXPECT_EQ(format_model(dense()), format_model(file));
  EXPECT_EQ(&built_in_model("dense"), &dense());  // parsed once
  EXPECT_EQ(&built_in_model("default"), &default_model());
  EXPECT_EQ(std::vector<std::string_view>(built_in_model_names().begin(), built_in_model_names().end()),
            (std::vector<std::string_view>{"default", "dense"}));
  try {
    (void)built_in_model("Dense");
    ADD_FAILURE() << "no UnknownName";
  } catch (const UnknownName& e) {
    EXPECT_STREQ(e.what(), "no built-in model 'Dense' (built in: default, dense)");
  }
}

TEST(DenseModel, IsAFitOfTheReferenceAndDenseCampaignsTogether) {
  const Provenance& prov = dense().provenance();
  EXPECT_EQ(prov.campaign, "reference+dense");
  ASSERT_TRUE(prov.points.has_value());
  EXPECT_EQ(points().size(), *prov.points);
  std::set<std::string> runs, reference, dense_runs;
  for (const auto& p : points()) {
    runs.insert(p.run);
    (p.run.find("/dense/") != std::string::npos ? dense_runs : reference).insert(p.run);
  }
  EXPECT_EQ(prov.runs.size(), runs.size());
  EXPECT_EQ(reference.size(), 15u);  // the default's campaign, all of it
  EXPECT_EQ(dense_runs.size(), 6u);  // stream fractions 0.35 and 0.45 at r = 5, 10, 15
  // Its validity box is its points' bounding box, reaching the dense streams' cells.
  const ValidityBox& box = dense().validity();
  double lo = INFINITY, hi = -INFINITY;
  for (const auto& p : points()) lo = std::min(lo, p.x.alpha_s), hi = std::max(hi, p.x.alpha_s);
  EXPECT_NEAR(box.alpha_s[0], lo, 1e-15);
  EXPECT_NEAR(box.alpha_s[1], hi, 1e-15);
  EXPECT_GT(box.alpha_s[1], 0.45);
  EXPECT_EQ(box.ratio, (std::array<double, 2>{5.0, 15.0}));
  EXPECT_NEAR(box.delta_star[0], 1.0, 1e-12);  // CV edges / (d_s + d_b): 1 and 3 to rounding
  EXPECT_NEAR(box.delta_star[1], 3.0, 1e-12);
  EXPECT_EQ(prov.materials, default_model().provenance().materials);  // the paper's glass, as the default
}

TEST(DenseModel, ReproducesItsPointsWithinTheirErrors) {
  const CorrectionModel& m = dense();
  double chi2 = 0.0, worst = 0.0;
  for (const auto& p : points()) {
    bool clamped = true;
    const double z = (m.omega(p.x, &clamped) - p.omega) / p.sem;
    EXPECT_FALSE(clamped) << p.run;
    EXPECT_TRUE(m.covers(p.x)) << p.run;
    chi2 += z * z;
    worst = std::max(worst, std::abs(z));
  }
  const double n = static_cast<double>(points().size());
  const double dof = n - static_cast<double>(m.parameters().size());
  // Measured at the fit: chi2/dof = 1.04, worst |z| = 3.17 (the smallest CV of a 0.45 stream, r = 15), in the
  // sems as fitted (raised to 5 % of omega; with the DEM's own sems 9.0: data/models/README.md).
  EXPECT_LT(chi2 / dof, 1.2);
  EXPECT_LT(worst, 3.5);
  EXPECT_NEAR(m.provenance().residual, std::sqrt(chi2 / n), 1e-8);
  ASSERT_TRUE(m.provenance().reduced_chi2.has_value());
  EXPECT_NEAR(*m.provenance().reduced_chi2, chi2 / dof, 1e-8);
  ASSERT_TRUE(m.provenance().cv_leave_one_run_out.has_value());
  EXPECT_LT(*m.provenance().cv_leave_one_run_out, 1.3);    // 1.12
  EXPECT_LT(*m.provenance().cv_leave_one_ratio_out, 1.6);  // 1.40
}

// Where it is needed: in the cells denser than the default's box (alpha_s > 0.4) it is within 10 % of the
// DEM, where the built-in default, clamped to its box's 0.27, is 1.4-1.9 times too high.
TEST(DenseModel, InDenseCellsIsWithinTenPercentWhereTheDefaultIsNot) {
  std::size_t dense_points = 0;
  for (const auto& p : points()) {
    if (p.x.alpha_s <= 0.4) continue;
    ++dense_points;
    const double q = dense().omega(p.x) / p.omega;
    std::printf("  %s Delta* %.2f alpha_s %.3f: dense / DEM %.3f, default / DEM %.3f\n", p.run.c_str(),
                p.x.delta_star, p.x.alpha_s, q, default_model().omega(p.x) / p.omega);
    EXPECT_NEAR(q, 1.0, 0.10) << p.run << " Delta* " << p.x.delta_star;
    if (SSDRAG_DEFAULT_MODEL_IS_SHIPPED) {
      EXPECT_GT(default_model().omega(p.x) / p.omega, 1.3) << p.run;
    }
  }
  EXPECT_EQ(dense_points, 6u);
}

// The paper's trends where the model has data (its coverage): omega falls with the cell size and with
// alpha_s. (With r it falls too except in the dilute large cells, where its data end: data/models/README.md.)
TEST(DenseModel, FallsWithCellSizeAndFractionWhereItHasData) {
  const CorrectionModel& m = dense();
  const ValidityBox& box = m.validity();
  std::size_t pairs = 0;
  for (double r : {5.0, 7.5, 10.0, 12.5, 15.0}) {
    for (double d = 1.0; d < 3.0; d += 0.125) {
      for (int i = 0; i <= 24; ++i) {  // alpha_s log-spaced over the box
        const double a = box.alpha_s[0] * std::pow(box.alpha_s[1] / box.alpha_s[0], i / 24.0);
        const CorrectionPoint x{d, r, a}, coarser{d + 0.125, r, a}, denser{d, r, a * 1.05};
        if (m.covers(x) && m.covers(coarser)) {
          EXPECT_GT(m.omega(x), m.omega(coarser)) << "r " << r << " Delta* " << d << " alpha_s " << a;
          ++pairs;
        }
        if (m.covers(x) && m.covers(denser)) {
          EXPECT_GT(m.omega(x), m.omega(denser)) << "r " << r << " Delta* " << d << " alpha_s " << a;
          ++pairs;
        }
      }
    }
  }
  EXPECT_GT(pairs, 1000u);
}

}  // namespace
}  // namespace ssdrag
