// K_sb (eq. 10) against values worked out by hand (40-digit decimal arithmetic, independent of the
// library), limits, linearity, monotonicity and every edge policy.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "ssdrag/error.hpp"
#include "ssdrag/syamlal.hpp"

namespace ssdrag {
namespace {

constexpr double kRel = 1e-13;

Mixture make(double d_s, double d_b, double rho_s, double rho_b, double e, double mu,
             RadialDistribution rdf = RadialDistribution::lebowitz) {
  Mixture m;
  m.d_s_m = d_s;
  m.d_b_m = d_b;
  m.rho_s_kg_m3 = rho_s;
  m.rho_b_kg_m3 = rho_b;
  m.restitution = e;
  m.friction = mu;
  m.rdf = rdf;
  return m;
}

Mixture paper_r5(RadialDistribution rdf = RadialDistribution::lebowitz) {
  return make(5e-4, 2.5e-3, 2500, 2500, 0.95, 0.15, rdf);
}

struct KCase {
  const char* name;
  Mixture mix;
  double alpha_s, alpha_b, slip;
  double K;  // hand value [kg m^-3 s^-1]
};

TEST(Syamlal, HandValues) {
  using R = RadialDistribution;
  const Mixture sand_biomass = make(1e-4, 1.5e-3, 2650, 800, 0.9, 0.3);
  Mixture sb_m = sand_biomass, sb_c = sand_biomass;
  sb_m.rdf = R::mansoori;
  sb_c.rdf = R::carnahan_starling;
  const KCase cases[] = {
      {"paper_r5 lebowitz", paper_r5(), 0.16, 0.05, 0.5, 1.81864446388702176469e+4},
      {"paper_r5 mansoori", paper_r5(R::mansoori), 0.16, 0.05, 0.5, 1.89469631372226067499e+4},
      {"paper_r5 carnahan_starling", paper_r5(R::carnahan_starling), 0.16, 0.05, 0.5, 1.69577204269300878199e+4},
      {"sand_biomass lebowitz", sand_biomass, 0.3, 0.1, 0.37, 1.59441720414197797940e+5},
      {"sand_biomass mansoori", sb_m, 0.3, 0.1, 0.37, 1.89478996090519249190e+5},
      {"sand_biomass carnahan_starling", sb_c, 0.3, 0.1, 0.37, 1.45359973027188875615e+5},
      // equal sizes, e = 1, mu = 0: K = 3 (pi/2)(2)(0.04)(2500^2)(4e-6)(10/3)(1.25) / (2 pi 5e-6) = 1.25e6
      {"equal_size lebowitz", make(1e-3, 1e-3, 2500, 2500, 1.0, 0.0), 0.2, 0.2, 1.25, 1.25e6},
      {"packing capped", paper_r5(), 0.5, 0.3, 0.5, 2.00024731208752193281e+6},
  };
  for (const KCase& c : cases) {
    SCOPED_TRACE(c.name);
    EXPECT_NEAR(syamlal_coefficient(c.mix, c.alpha_s, c.alpha_b, c.slip), c.K, kRel * c.K);
  }
}

TEST(Syamlal, ZeroExactlyForEmptyPhaseOrNoSlip) {
  const Mixture m = paper_r5();
  EXPECT_EQ(syamlal_coefficient(m, 0.0, 0.05, 0.5), 0.0);
  EXPECT_EQ(syamlal_coefficient(m, 0.16, 0.0, 0.5), 0.0);
  EXPECT_EQ(syamlal_coefficient(m, 0.16, 0.05, 0.0), 0.0);
  EXPECT_EQ(syamlal_coefficient(m, 0.0, 0.0, 0.0), 0.0);
}

TEST(Syamlal, LimitsAlphaToZeroAreLinear) {
  // K ~ alpha_s alpha_b for vanishing fractions (g0 -> 1 + O(alpha))
  const Mixture m = paper_r5();
  const double k1 = syamlal_coefficient(m, 1e-8, 0.05, 0.5), k2 = syamlal_coefficient(m, 2e-8, 0.05, 0.5);
  EXPECT_NEAR(k2 / k1, 2.0, 1e-6);
  const double C = syamlal_prefactor(m);
  EXPECT_NEAR(syamlal_coefficient(m, 1e-9, 1e-9, 1.0) / (C * 1e-18), 1.0, 1e-6);
}

TEST(Syamlal, EqualSizesAreSymmetricInThePhases) {
  const Mixture m = make(1e-3, 1e-3, 2500, 2500, 0.9, 0.2);
  for (auto rdf : {RadialDistribution::lebowitz, RadialDistribution::mansoori, RadialDistribution::carnahan_starling}) {
    Mixture x = m;
    x.rdf = rdf;
    EXPECT_NEAR(syamlal_coefficient(x, 0.1, 0.3, 0.7), syamlal_coefficient(x, 0.3, 0.1, 0.7),
                1e-14 * syamlal_coefficient(x, 0.1, 0.3, 0.7));
  }
}

TEST(Syamlal, LinearInSlip) {
  const Mixture m = paper_r5();
  const double k = syamlal_coefficient(m, 0.16, 0.05, 1.0);
  for (double u : {1e-6, 0.01, 0.5, 3.0, 100.0}) EXPECT_NEAR(syamlal_coefficient(m, 0.16, 0.05, u), k * u, 1e-14 * k * u);
}

TEST(Syamlal, MonotoneInBothFractions) {
  for (auto rdf : {RadialDistribution::lebowitz, RadialDistribution::mansoori, RadialDistribution::carnahan_starling}) {
    const Mixture m = paper_r5(rdf);
    double prev = 0.0;
    for (double a = 0.0; a < 0.5; a += 0.01) {
      const double k = syamlal_coefficient(m, a, 0.1, 0.5);
      EXPECT_GE(k, prev);
      prev = k;
    }
    prev = 0.0;
    for (double a = 0.0; a < 0.5; a += 0.01) {
      const double k = syamlal_coefficient(m, 0.1, a, 0.5);
      EXPECT_GE(k, prev);
      prev = k;
    }
  }
}

TEST(Syamlal, RejectsBadCellsNamingTheInput) {
  const Mixture m = paper_r5();
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  struct Bad {
    double as, ab, slip;
    const char* needle;
  };
  const Bad bad[] = {{nan, 0.1, 0.5, "alpha_s"},  {-0.1, 0.1, 0.5, "alpha_s"},       {0.1, nan, 0.5, "alpha_b"},
                     {0.1, -1e-9, 0.5, "alpha_b"}, {0.6, 0.4, 0.5, "alpha_s + alpha_b"}, {0.7, 0.5, 0.5, "alpha_s + alpha_b"},
                     {0.1, 0.1, -1.0, "slip"},     {0.1, 0.1, nan, "slip"},           {0.1, 0.1, inf, "slip"}};
  for (const Bad& b : bad) {
    try {
      (void)syamlal_coefficient(m, b.as, b.ab, b.slip);
      ADD_FAILURE() << "no error for " << b.needle;
    } catch (const InvalidArgument& e) {
      EXPECT_NE(std::string(e.what()).find(b.needle), std::string::npos) << e.what();
    }
  }
}

TEST(Syamlal, RejectsBadMixturesNamingTheField) {
  struct Bad {
    Mixture mix;
    const char* needle;
  };
  Mixture bad_rdf = paper_r5();
  bad_rdf.rdf = static_cast<RadialDistribution>(7);
  Mixture bad_pack = paper_r5();
  bad_pack.max_packing = 1.0;
  const Bad bad[] = {{make(0.0, 2.5e-3, 2500, 2500, 0.95, 0.15), "d_s"},
                     {make(5e-4, -1.0, 2500, 2500, 0.95, 0.15), "d_b"},
                     {make(5e-4, 2.5e-3, 0.0, 2500, 0.95, 0.15), "rho_s"},
                     {make(5e-4, 2.5e-3, 2500, std::nan(""), 0.95, 0.15), "rho_b"},
                     {make(5e-4, 2.5e-3, 2500, 2500, 1.01, 0.15), "restitution"},
                     {make(5e-4, 2.5e-3, 2500, 2500, -0.01, 0.15), "restitution"},
                     {make(5e-4, 2.5e-3, 2500, 2500, 0.95, -0.1), "friction"},
                     {bad_rdf, "rdf"},
                     {bad_pack, "max_packing"}};
  for (const Bad& b : bad) {
    try {
      (void)syamlal_coefficient(b.mix, 0.1, 0.1, 0.5);
      ADD_FAILURE() << "no error for " << b.needle;
    } catch (const InvalidArgument& e) {
      EXPECT_NE(std::string(e.what()).find(b.needle), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("allowed"), std::string::npos) << e.what();
    }
  }
}

TEST(Syamlal, BatchedEqualsScalarAndNamesTheBadIndex) {
  const Mixture m = paper_r5(RadialDistribution::mansoori);
  const std::size_t n = 1500;  // spans several internal blocks
  std::vector<double> as(n), ab(n), slip(n), K(n);
  for (std::size_t i = 0; i < n; ++i) {
    as[i] = 0.3 * static_cast<double>(i % 97) / 97.0;
    ab[i] = 0.2 * static_cast<double>(i % 31) / 31.0;
    slip[i] = 0.01 * static_cast<double>(i % 13);
  }
  syamlal_coefficient_n(m, n, as.data(), ab.data(), slip.data(), K.data());
  for (std::size_t i = 0; i < n; ++i) EXPECT_EQ(K[i], syamlal_coefficient(m, as[i], ab[i], slip[i])) << i;
  as[1234] = 0.9;
  try {
    syamlal_coefficient_n(m, n, as.data(), ab.data(), slip.data(), K.data());
    FAIL() << "expected InvalidArgument";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("cell 1234"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace ssdrag
