// Coverage: where inside its validity box a model had data (ssdrag/coverage.hpp), and its place in models,
// model files and the batched cell check.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "ssdrag/corrected.hpp"
#include "ssdrag/correction_registry.hpp"
#include "ssdrag/coverage.hpp"
#include "ssdrag/error.hpp"
#include "ssdrag/model_file.hpp"

namespace ssdrag {
namespace {

/// Two nodes: Delta* 1 (alpha_s 0.03-0.09, r 5-15) and 2 (alpha_s 0.06-0.17, r 5-10).
Coverage two_nodes() { return Coverage{{1.0, 2.0}, {0.03, 0.06}, {0.09, 0.17}, {5.0, 5.0}, {15.0, 10.0}}; }

ValidityBox wide_box() {
  ValidityBox b;
  b.delta_star = {1.0, 3.0};
  b.ratio = {5.0, 15.0};
  b.alpha_s = {0.03, 0.2};
  return b;
}

CorrectionModel constant_model(std::optional<Coverage> c, ValidityBox box = wide_box()) {
  return CorrectionModel(correction_form("constant"), {0.5}, box, {}, {}, std::move(c));
}

double up(double x) { return std::nextafter(x, INFINITY); }
double down(double x) { return std::nextafter(x, -INFINITY); }
/// Just beyond the 1e-9 (relative) within which a Delta* counts as its node.
double past(double node) { return node * (1.0 + 2e-9); }
double before(double node) { return node * (1.0 - 2e-9); }

/// Expects f() to throw E with a message holding every fragment.
template <class E, class F>
void expect_error(F f, std::initializer_list<std::string> fragments) {
  try {
    f();
    ADD_FAILURE() << "no error; expected one naming '" << *fragments.begin() << "'";
  } catch (const E& e) {
    for (const std::string& fragment : fragments) EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

TEST(Coverage, OfPointsMakesOneNodePerDeltaStarWithTheRangesOfItsPoints) {
  // 1.5 and 1.5000000000000002 are the same CV edge from different diameters: one node.
  const std::vector<CorrectionPoint> pts = {{2.0, 10.0, 0.11}, {1.5, 5.0, 0.10},  {1.0, 15.0, 0.04},
                                            {1.5000000000000002, 15.0, 0.16}, {2.0, 5.0, 0.065}, {1.0, 5.0, 0.033}};
  const Coverage c = Coverage::of_points(pts);
  ASSERT_EQ(c.delta_star.size(), 3u);
  EXPECT_EQ(c.delta_star[0], 1.0);
  EXPECT_NEAR(c.delta_star[1], 1.5, 3e-16);
  EXPECT_GE(c.delta_star[1], 1.5);  // within the group's own values
  EXPECT_LE(c.delta_star[1], 1.5000000000000002);
  EXPECT_EQ(c.delta_star[2], 2.0);
  EXPECT_EQ(c.alpha_s_min, (std::vector<double>{0.033, 0.10, 0.065}));
  EXPECT_EQ(c.alpha_s_max, (std::vector<double>{0.04, 0.16, 0.11}));
  EXPECT_EQ(c.ratio_min, (std::vector<double>{5.0, 5.0, 5.0}));
  EXPECT_EQ(c.ratio_max, (std::vector<double>{15.0, 15.0, 10.0}));
  EXPECT_NO_THROW(c.validate());
  for (const CorrectionPoint& p : pts) EXPECT_TRUE(c.covers(p)) << p.delta_star << " " << p.alpha_s;
}

TEST(Coverage, OfPointsRejectsNoPointsAndNonFinitePoints) {
  EXPECT_THROW((void)Coverage::of_points({}), InvalidArgument);
  const std::vector<CorrectionPoint> bad = {{1.0, 5.0, 0.1}, {NAN, 5.0, 0.1}};
  EXPECT_THROW((void)Coverage::of_points(bad), InvalidArgument);
  // counted from 1, as the model-file messages count entries
  expect_error<InvalidArgument>([&] { (void)Coverage::of_points(bad); },
                                {"coverage: point 2 of 2 is not finite (delta_star = nan, ratio = 5, alpha_s = 0.1)"});
}

TEST(Coverage, CoversNodesInclusivelyAndNothingBeyondThem) {
  const Coverage c = two_nodes();
  EXPECT_TRUE(c.covers({1.0, 10.0, 0.03}));
  EXPECT_TRUE(c.covers({1.0, 15.0, 0.09}));
  EXPECT_FALSE(c.covers({1.0, 10.0, down(0.03)}));
  EXPECT_FALSE(c.covers({1.0, 10.0, up(0.09)}));
  EXPECT_FALSE(c.covers({1.0, up(15.0), 0.05}));
  EXPECT_FALSE(c.covers({1.0, down(5.0), 0.05}));
  EXPECT_TRUE(c.covers({2.0, 10.0, 0.17}));
  EXPECT_FALSE(c.covers({2.0, up(10.0), 0.1}));
  EXPECT_FALSE(c.covers({before(1.0), 10.0, 0.05}));  // below the first node
  EXPECT_FALSE(c.covers({past(2.0), 10.0, 0.1}));     // beyond the last
  // ... but a Delta* off a node by rounding is that node (the same CV edge from other diameters).
  EXPECT_TRUE(c.covers({down(1.0), 10.0, 0.05}));
  EXPECT_TRUE(c.covers({up(2.0), 10.0, 0.17}));
  EXPECT_TRUE(c.covers({down(2.0), 10.0, 0.17}));  // not the interpolated range just below the node
}

TEST(Coverage, InterpolatesTheRangesLinearlyBetweenNodes) {
  const Coverage c = two_nodes();
  // Delta* = 1.25: alpha_s in [0.0375, 0.11], r in [5, 13.75].
  EXPECT_TRUE(c.covers({1.25, 10.0, 0.0376}));
  EXPECT_FALSE(c.covers({1.25, 10.0, 0.0374}));
  EXPECT_TRUE(c.covers({1.25, 10.0, 0.1099}));
  EXPECT_FALSE(c.covers({1.25, 10.0, 0.1101}));
  EXPECT_TRUE(c.covers({1.25, 13.74, 0.05}));
  EXPECT_FALSE(c.covers({1.25, 13.76, 0.05}));
  // A dense small cell and a dilute large one: inside the bounding box, outside the coverage.
  EXPECT_FALSE(c.covers({1.0, 10.0, 0.15}));
  EXPECT_FALSE(c.covers({2.0, 10.0, 0.04}));
}

TEST(Coverage, EveryPointItWasMadeOfIsCoveredEvenWhenNodesAreWithinTheTolerance) {
  // Delta* 1, 1 + 0.8e-9, 1 + 1.6e-9: the first two make one node, the third another 1.2e-9 away; the middle
  // point is within the tolerance of both nodes and must be judged by its own one's ranges.
  const std::vector<CorrectionPoint> pts = {{1.0, 10.0, 0.05}, {1.0 + 0.8e-9, 10.0, 0.20}, {1.0 + 1.6e-9, 10.0, 0.06}};
  const Coverage c = Coverage::of_points(pts);
  ASSERT_EQ(c.delta_star.size(), 2u);
  for (const CorrectionPoint& p : pts) EXPECT_TRUE(c.covers(p)) << p.delta_star - 1.0 << " " << p.alpha_s;
  EXPECT_FALSE(c.covers({1.0 + 0.8e-9, 10.0, 0.21}));  // outside both nodes' ranges
}

TEST(Coverage, ArraysOfDifferentLengthsCoverNothing) {
  Coverage c = two_nodes();
  c.alpha_s_max.pop_back();
  EXPECT_FALSE(c.covers({1.0, 10.0, 0.05}));  // no out-of-bounds read; validate() says why
}

TEST(Coverage, OneNodeCoversOnlyItsDeltaStar) {
  const Coverage c{{1.5}, {0.05}, {0.1}, {10.0}, {10.0}};
  EXPECT_NO_THROW(c.validate());
  EXPECT_TRUE(c.covers({1.5, 10.0, 0.07}));
  EXPECT_TRUE(c.covers({up(1.5), 10.0, 0.07}));
  EXPECT_FALSE(c.covers({past(1.5), 10.0, 0.07}));
  EXPECT_FALSE(c.covers({before(1.5), 10.0, 0.07}));
  EXPECT_FALSE(c.covers({1.5, 11.0, 0.07}));
}

void expect_invalid(const Coverage& c, const std::string& fragment) {
  expect_error<InvalidArgument>([&] { c.validate(); }, {fragment});
}

TEST(Coverage, ValidateNamesTheBadArrayAndEntry) {
  Coverage c = two_nodes();
  c.ratio_max.pop_back();
  expect_invalid(c, "ratio_max has 1 entries, delta_star 2");
  c = two_nodes();
  c.delta_star = {2.0, 2.0};
  expect_invalid(c, "coverage: delta_star entry 2 of 2 = 2 must be greater than the node before it (strictly ascending)");
  c = two_nodes();
  c.delta_star[0] = 0.0;
  expect_invalid(c, "coverage: delta_star entry 1 of 2 = 0 must be finite and > 0");
  c = two_nodes();
  c.alpha_s_min[1] = 0.2;
  expect_invalid(c, "coverage: alpha_s_min entry 2 of 2 = 0.2 exceeds alpha_s_max entry 2 of 2 = 0.17");
  c = two_nodes();
  c.ratio_min[0] = 16.0;
  expect_invalid(c, "coverage: ratio_min entry 1 of 2 = 16 exceeds ratio_max entry 1 of 2 = 15");
  c = two_nodes();
  c.alpha_s_max[0] = NAN;
  expect_invalid(c, "coverage: alpha_s_max entry 1 of 2 = nan is not finite");
  expect_invalid(Coverage{}, "delta_star is empty");
}

TEST(CorrectionModelCoverage, MustLieInsideTheValidityBox) {
  ValidityBox box = wide_box();
  box.ratio = {5.0, 12.0};
  // a coverage reaching r = 15 in a box up to r = 12
  expect_error<InvalidArgument>([&] { (void)constant_model(two_nodes(), box); },
                                {"coverage: ratio_max entry 1 of 2 = 15 lies outside the validity box's ratio = [5, 12]"});
  Coverage bad = two_nodes();
  bad.alpha_s_min[1] = 0.2;  // invalid coverage: the model refuses it too
  EXPECT_THROW((void)constant_model(bad), InvalidArgument);
}

TEST(CorrectionModelCoverage, CoversIsTheBoxAndTheCoverageAndChecksItsInputs) {
  const CorrectionModel with = constant_model(two_nodes());
  const CorrectionModel without = constant_model(std::nullopt);
  ASSERT_TRUE(with.coverage().has_value());
  EXPECT_FALSE(without.coverage().has_value());
  // Inside the box: the coverage decides; without one the whole box counts as covered.
  EXPECT_TRUE(with.covers({1.5, 10.0, 0.08}));
  EXPECT_FALSE(with.covers({1.0, 10.0, 0.15}));
  EXPECT_TRUE(without.covers({1.0, 10.0, 0.15}));
  EXPECT_TRUE(without.covers({3.0, 15.0, 0.2}));
  // Outside the box: never covered, whatever the policy (strict mode does not throw here).
  EXPECT_FALSE(without.covers({0.5, 10.0, 0.1}));
  EXPECT_FALSE(without.covers({1.5, 10.0, 0.25}));
  CorrectionModel strict = constant_model(two_nodes());
  strict.set_policy(ValidityPolicy::strict);
  EXPECT_FALSE(strict.covers({0.5, 10.0, 0.1}));
  // Impossible inputs are errors, as for omega.
  EXPECT_THROW((void)with.covers({NAN, 10.0, 0.1}), InvalidArgument);
  EXPECT_THROW((void)with.covers({1.5, 0.5, 0.1}), InvalidArgument);
  EXPECT_THROW((void)with.covers({1.5, 10.0, 1.0}), InvalidArgument);
}

Mixture glass_mixture(double ratio) {
  Mixture m;
  m.d_s_m = 1e-3;
  m.d_b_m = ratio * 1e-3;
  m.rho_s_kg_m3 = 2500;
  m.rho_b_kg_m3 = 2500;
  m.restitution = 0.95;
  m.friction = 0.15;
  return m;
}

TEST(CoveredCells, AreTheCellsWhoseOmegaPointIsCoveredAndZeroKCellsCount) {
  const CorrectionModel model = constant_model(two_nodes());
  const Mixture mix = glass_mixture(10.0);  // d_s + d_b = 11 mm
  const double dsum = 11e-3;
  std::vector<double> as, ab, slip, delta;
  std::vector<bool> expect;
  for (double d_star : {0.8, 1.0, 1.25, 1.5, 2.0, 2.5}) {
    for (double a : {0.02, 0.04, 0.08, 0.12, 0.16, 0.19}) {
      as.push_back(a);
      ab.push_back(0.1);
      slip.push_back(0.3);
      delta.push_back(d_star * dsum);
      expect.push_back(model.covers({delta.back() / dsum, 10.0, a}));
    }
  }
  // omega unused (K = 0): covered even far outside the data.
  as.push_back(0.0); ab.push_back(0.1); slip.push_back(0.3); delta.push_back(10 * dsum); expect.push_back(true);
  as.push_back(0.15); ab.push_back(0.0); slip.push_back(0.3); delta.push_back(10 * dsum); expect.push_back(true);
  as.push_back(0.15); ab.push_back(0.1); slip.push_back(0.0); delta.push_back(10 * dsum); expect.push_back(true);
  std::vector<std::uint8_t> flags(as.size(), 7);
  const std::size_t n_out =
      uncovered_cells_n(model, mix, as.size(), as.data(), ab.data(), slip.data(), delta.data(), flags.data());
  std::size_t zeros = 0, ones = 0;
  for (std::size_t i = 0; i < as.size(); ++i) {
    EXPECT_EQ(flags[i], expect[i] ? 1 : 0) << "cell " << i;
    zeros += flags[i] == 0 ? 1 : 0;
    ones += flags[i] == 1 ? 1 : 0;
  }
  EXPECT_EQ(n_out, zeros);
  EXPECT_GT(zeros, 10u);  // the grid reaches outside the coverage...
  EXPECT_GT(ones, 10u);   // ... and inside it
  EXPECT_EQ(uncovered_cells_n(model, mix, as.size(), as.data(), ab.data(), slip.data(), delta.data(), nullptr), n_out);
}

TEST(CoveredCells, AClampedCellIsNeverCoveredAndACellOfExactlyOneDiameterSumIs) {
  const CorrectionModel model = constant_model(two_nodes());
  const Mixture mix = glass_mixture(10.0);
  std::mt19937_64 g(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::size_t clamped_cells = 0;
  for (int i = 0; i < 20000; ++i) {
    const double a = 0.25 * u(g), b = 0.05 + 0.2 * u(g), slip = 0.5, delta = (0.5 + 3.0 * u(g)) * 11e-3;
    bool clamped = false;
    (void)corrected_coefficient(model, mix, a, b, slip, delta, &clamped);
    std::uint8_t flag = 7;
    (void)uncovered_cells_n(model, mix, 1, &a, &b, &slip, &delta, &flag);
    if (clamped) {
      ++clamped_cells;
      EXPECT_EQ(flag, 0) << "alpha_s " << a << " delta " << delta;
    }
  }
  EXPECT_GT(clamped_cells, 2000u);
  // Delta = d_s + d_b computes Delta* = 1 - 1 ulp for these diameters: still the first node's cell.
  Mixture m7 = glass_mixture(10.0);
  m7.d_s_m = 0.7e-3;
  m7.d_b_m = 7e-3;
  const double delta = m7.d_s_m + m7.d_b_m, a = 0.05, b = 0.1, slip = 0.5;
  ASSERT_LT(delta * (1.0 / (m7.d_s_m + m7.d_b_m)), 1.0);
  EXPECT_EQ(uncovered_cells_n(model, m7, 1, &a, &b, &slip, &delta, nullptr), 0u);
}

TEST(CoveredCells, ValidateTheCellsAndTheMixture) {
  const CorrectionModel model = constant_model(two_nodes());
  const Mixture mix = glass_mixture(10.0);
  std::vector<double> as(5, 0.05), ab(5, 0.1), slip(5, 0.3), delta(5, 0.015);
  as[3] = -0.1;
  expect_error<InvalidArgument>(
      [&] { (void)uncovered_cells_n(model, mix, 5, as.data(), ab.data(), slip.data(), delta.data(), nullptr); },
      {"cell 3: alpha_s = -0.1"});
  as[3] = 0.05;
  delta[4] = 0.0;
  EXPECT_THROW((void)uncovered_cells_n(model, mix, 5, as.data(), ab.data(), slip.data(), delta.data(), nullptr),
               InvalidArgument);
  delta[4] = 0.015;
  EXPECT_THROW((void)uncovered_cells_n(model, glass_mixture(0.5), 5, as.data(), ab.data(), slip.data(), delta.data(),
                                     nullptr),
               InvalidArgument);  // phase b must be the bigger one
  EXPECT_THROW((void)uncovered_cells_n(model, mix, 5, nullptr, ab.data(), slip.data(), delta.data(), nullptr),
               InvalidArgument);
  EXPECT_EQ(uncovered_cells_n(model, mix, 0, nullptr, nullptr, nullptr, nullptr, nullptr), 0u);
}

const char* kModelText = R"(
[model]
form = "constant"
parameters = [0.5]
[validity]
delta_star = [1.0, 3.0]
ratio = [5.0, 15.0]
alpha_s = [0.03, 0.2]
[coverage]
delta_star = [1.0, 2.0]
alpha_s_min = [0.03, 0.06]
alpha_s_max = [0.09, 0.17]
ratio_min = [5.0, 5.0]
ratio_max = [15.0, 10.0]
[provenance]
campaign = "test"
software_version = "0.1.0"
residual = 0.0
)";

TEST(ModelFileCoverage, RoundTripsBitForBit) {
  const CorrectionModel m = parse_model(kModelText, "cov.toml");
  ASSERT_TRUE(m.coverage().has_value());
  EXPECT_EQ(m.coverage()->alpha_s_max, two_nodes().alpha_s_max);
  Coverage odd{{1.0, 1.5000000000000002, 2.9999999999999996},
               {0.033223790024390805, 0.060122537280411156, 0.066033294656300104},
               {0.091257614172077631, 0.16368654895105864, 0.1741338102338274},
               {5.0, 5.0, 5.0},
               {15.0, 15.0, 10.0}};
  const CorrectionModel written = constant_model(odd);
  const CorrectionModel back = parse_model(format_model(written), "round-trip");
  ASSERT_TRUE(back.coverage().has_value());
  EXPECT_EQ(back.coverage()->delta_star, odd.delta_star);
  EXPECT_EQ(back.coverage()->alpha_s_min, odd.alpha_s_min);
  EXPECT_EQ(back.coverage()->alpha_s_max, odd.alpha_s_max);
  EXPECT_EQ(back.coverage()->ratio_min, odd.ratio_min);
  EXPECT_EQ(back.coverage()->ratio_max, odd.ratio_max);
  // A model without one writes none and reads back without one.
  const CorrectionModel plain = parse_model(format_model(constant_model(std::nullopt)), "plain");
  EXPECT_FALSE(plain.coverage().has_value());
}

void expect_file_error(const std::string& text, const std::string& fragment) {
  expect_error<ModelFileError>([&] { (void)parse_model(text, "cov.toml"); }, {fragment, "cov.toml"});
}

std::string with(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return text.replace(at, from.size(), to);
}

TEST(ModelFileCoverage, MalformedCoverageNamesFileAndKey) {
  const std::string t = kModelText;
  expect_file_error(with(t, "ratio_max = [15.0, 10.0]\n", ""), "key 'coverage.ratio_max': missing");
  expect_file_error(with(t, "ratio_min = [5.0, 5.0]", "ratio_min = [5.0, \"five\"]"),
                    "key 'coverage.ratio_min': entry 2 of 2 is not a number");
  expect_file_error(with(t, "ratio_min = [5.0, 5.0]", "ratio_min = 5.0"),
                    "key 'coverage.ratio_min': must be an array of numbers");
  expect_file_error(with(t, "ratio_min = [5.0, 5.0]", "ratio_min = [5.0, 5.0]\nalpha_b_max = [0.1, 0.1]"),
                    "key 'coverage.alpha_b_max': unknown key");
  expect_file_error(with(t, "alpha_s_max = [0.09, 0.17]", "alpha_s_max = [0.09]"),
                    "alpha_s_max has 1 entries, delta_star 2");
  expect_file_error(with(t, "delta_star = [1.0, 2.0]", "delta_star = [2.0, 1.0]"),
                    "delta_star entry 2 of 2 = 1 must be greater than the node before it");
  expect_file_error(with(t, "alpha_s_max = [0.09, 0.17]", "alpha_s_max = [0.09, 0.25]"),
                    "alpha_s_max entry 2 of 2 = 0.25 lies outside the validity box's alpha_s = [0.03, 0.2]");
  const std::string no_table = t.substr(0, t.find("[coverage]")) + t.substr(t.find("[provenance]"));
  expect_file_error("coverage = 1\n" + no_table, "key 'coverage': must be a table");
}

}  // namespace
}  // namespace ssdrag
