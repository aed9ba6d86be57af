// The built-in default model (data/models/default.toml) against the DEM points it was fitted to and the
// trends the paper reports: what a solver that links the closure without a model file relies on.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include "default_points.hpp"
#include "ssdrag/coverage.hpp"
#include "ssdrag/model_file.hpp"

namespace ssdrag {
namespace {

const std::vector<test::ReferencePoint>& points() {
  static const std::vector<test::ReferencePoint> p = test::read_reference_points(SSDRAG_DEFAULT_POINTS_PATH);
  return p;
}

TEST(DefaultModel, IsAFitOfTheReferenceCampaign) {
  SSDRAG_SKIP_UNLESS_SHIPPED_DEFAULT();
  const CorrectionModel& m = default_model();
  const Provenance& prov = m.provenance();
  EXPECT_EQ(prov.campaign, "reference");
  EXPECT_EQ(prov.note.find("placeholder"), std::string::npos) << prov.note;
  // Its points are those it was fitted to: as many, from as many runs (9 runs x 6 CVs less the 6 CVs as wide
  // as the stream or wider, for the shipped one; data/models/README.md).
  ASSERT_TRUE(prov.points.has_value());
  EXPECT_EQ(points().size(), *prov.points);
  std::set<std::string> runs;
  for (const auto& p : points()) runs.insert(p.run);
  EXPECT_EQ(prov.runs.size(), runs.size());
  // The validity box is the bounding box of the fitted points (which do not fill it: data/models/README.md).
  const ValidityBox& box = m.validity();
  auto range = [&](auto field) {
    double lo = INFINITY, hi = -INFINITY;
    for (const auto& p : points()) lo = std::min(lo, field(p.x)), hi = std::max(hi, field(p.x));
    return std::array<double, 2>{lo, hi};
  };
  const auto d = range([](const CorrectionPoint& x) { return x.delta_star; });
  const auto r = range([](const CorrectionPoint& x) { return x.ratio; });
  const auto a = range([](const CorrectionPoint& x) { return x.alpha_s; });
  EXPECT_NEAR(box.delta_star[0], d[0], 1e-15);
  EXPECT_NEAR(box.delta_star[1], d[1], 1e-15);
  EXPECT_DOUBLE_EQ(box.ratio[0], r[0]);
  EXPECT_DOUBLE_EQ(box.ratio[1], r[1]);
  EXPECT_NEAR(box.alpha_s[0], a[0], 1e-15);  // the CSV keeps 17 significant digits
  EXPECT_NEAR(box.alpha_s[1], a[1], 1e-15);
}

TEST(DefaultModel, ReproducesTheDemPointsWithinTheirErrors) {
  SSDRAG_SKIP_UNLESS_SHIPPED_DEFAULT();
  const CorrectionModel& m = default_model();
  double chi2 = 0.0, worst = 0.0;
  for (const auto& p : points()) {
    bool clamped = true;
    const double z = (m.omega(p.x, &clamped) - p.omega) / p.sem;
    EXPECT_FALSE(clamped) << p.run;
    chi2 += z * z;
    worst = std::max(worst, std::abs(z));
  }
  const double n = static_cast<double>(points().size());
  const double dof = n - static_cast<double>(m.parameters().size());
  // Measured at the fit: chi2/dof = 0.38, worst |z| = 1.32 (d_b = 10 d_s, fraction 0.06, Delta* = 1.25), in the
  // sems as fitted (raised to 5 % of omega: with the DEM's own sems chi2/dof is 1.17, data/models/README.md;
  // exp_blend, the default before, 1.09 and 2.5 here).
  EXPECT_LT(chi2 / dof, 0.6);
  EXPECT_LT(worst, 2.0);
  // The provenance residual is the weighted RMS of the same residuals, as the calibration computed it, and its
  // reduced chi2 the same chi2 per degree of freedom.
  EXPECT_NEAR(m.provenance().residual, std::sqrt(chi2 / n), 1e-8);
  EXPECT_EQ(m.provenance().points, points().size());
  ASSERT_TRUE(m.provenance().reduced_chi2.has_value());
  EXPECT_NEAR(*m.provenance().reduced_chi2, chi2 / dof, 1e-8);
  ASSERT_TRUE(m.provenance().cv_leave_one_run_out.has_value());
  EXPECT_LT(*m.provenance().cv_leave_one_run_out, 1.0);  // held-out runs predicted within 1 sem RMS (0.71)
  EXPECT_LT(*m.provenance().cv_leave_one_ratio_out, 1.5);  // held-out ratios (1.22)
}

TEST(DefaultModel, FallsWithCellSizeTowardsAPlateauAndWithFractionAndRatio) {
  SSDRAG_SKIP_UNLESS_SHIPPED_DEFAULT();
  const CorrectionModel& m = default_model();
  const ValidityBox& box = m.validity();
  const int k = 9;
  auto at = [&](const std::array<double, 2>& range, int i) { return range[0] + (range[1] - range[0]) * i / (k - 1); };
  for (int ir = 0; ir < k; ++ir) {
    for (int ia = 0; ia < k; ++ia) {
      const double r = at(box.ratio, ir), a = at(box.alpha_s, ia);
      double prev = INFINITY;
      for (int id = 0; id < k; ++id) {
        const double w = m.omega({at(box.delta_star, id), r, a});
        EXPECT_GT(w, 0.0);
        EXPECT_LT(w, prev) << "r " << r << " alpha_s " << a;  // Fig. 6: omega falls with the CV size
        prev = w;
      }
      // ... towards a plateau: the last eighth of the Delta* range changes omega far less than the first.
      const double first = m.omega({at(box.delta_star, 0), r, a}) - m.omega({at(box.delta_star, 1), r, a});
      const double last = m.omega({at(box.delta_star, k - 2), r, a}) - m.omega({at(box.delta_star, k - 1), r, a});
      EXPECT_LT(last, 0.1 * first);
      if (ia > 0) {
        EXPECT_LT(m.omega({2.0, r, a}), m.omega({2.0, r, at(box.alpha_s, ia - 1)}));  // Fig. 10
      }
      // At a given <alpha_s>, a bigger particle needs a smaller correction (the paper's cases vary r and the
      // stream fraction together; the reference campaign separates them).
      if (ir > 0) {
        EXPECT_LT(m.omega({2.0, r, a}), m.omega({2.0, at(box.ratio, ir - 1), a}));
      }
    }
  }
}

TEST(DefaultModel, CoversItsPointsAndSaysWhereItExtrapolates) {
  SSDRAG_SKIP_UNLESS_SHIPPED_DEFAULT();
  const CorrectionModel& m = default_model();
  ASSERT_TRUE(m.coverage().has_value()) << "the shipped default carries the coverage of its points";
  // It is the coverage of the points it was fitted to (the CSV keeps 17 digits: equal within 1e-15).
  std::vector<CorrectionPoint> xs;
  for (const auto& p : points()) xs.push_back(p.x);
  const Coverage expect = Coverage::of_points(xs);
  const Coverage& c = *m.coverage();
  ASSERT_EQ(c.delta_star.size(), expect.delta_star.size());
  for (std::size_t k = 0; k < c.delta_star.size(); ++k) {
    EXPECT_NEAR(c.delta_star[k], expect.delta_star[k], 1e-15);
    EXPECT_NEAR(c.alpha_s_min[k], expect.alpha_s_min[k], 1e-15);
    EXPECT_NEAR(c.alpha_s_max[k], expect.alpha_s_max[k], 1e-15);
    EXPECT_EQ(c.ratio_min[k], expect.ratio_min[k]);
    EXPECT_EQ(c.ratio_max[k], expect.ratio_max[k]);
  }
  for (const auto& p : points()) EXPECT_TRUE(m.covers(p.x)) << p.run << " Delta* " << p.x.delta_star;
  // The corners of the box without data behind them (data/models/README.md): inside the box, not covered.
  const std::vector<CorrectionPoint> corners = {
      {1.0, 10.0, 0.15},   // a dense cell one particle size wide (the points there: alpha_s <= 0.119)
      {3.0, 10.0, 0.025},  // a dilute coarse cell (alpha_s >= 0.032 at Delta* >= 2)
      {3.0, 15.0, 0.10},   // r = 15 in cells wider than 2 (d_s + d_b)
  };
  for (const CorrectionPoint& x : corners) {
    EXPECT_TRUE(m.validity().contains(x));
    EXPECT_FALSE(m.covers(x)) << x.delta_star << " " << x.ratio << " " << x.alpha_s;
  }
  // ... while the middle of the data is.
  EXPECT_TRUE(m.covers({2.0, 10.0, 0.1}));
  EXPECT_TRUE(m.covers({1.75, 12.0, 0.12}));
}

TEST(DefaultModel, IsClampedToTheCampaignOutsideIt) {
  SSDRAG_SKIP_UNLESS_SHIPPED_DEFAULT();
  const CorrectionModel& m = default_model();
  bool clamped = false;
  EXPECT_EQ(m.omega({0.5, 10.0, 0.1}, &clamped), m.omega({m.validity().delta_star[0], 10.0, 0.1}));
  EXPECT_TRUE(clamped);
  EXPECT_EQ(m.omega({8.0, 20.0, 0.4}, &clamped),
            m.omega({m.validity().delta_star[1], m.validity().ratio[1], m.validity().alpha_s[1]}));
  EXPECT_TRUE(clamped);
}

}  // namespace
}  // namespace ssdrag
