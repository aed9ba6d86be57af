// g0 against values worked out by hand (40-digit decimal arithmetic of the formulas in
// radial_distribution.hpp, independent of the library), and the packing policy.
#include <gtest/gtest.h>

#include <cmath>

#include "ssdrag/error.hpp"
#include "ssdrag/radial_distribution.hpp"
#include "ssdrag/syamlal.hpp"

namespace ssdrag {
namespace {

constexpr double kRel = 1e-13;  // >= 12 significant digits

Mixture paper_r5() {
  Mixture m;
  m.d_s_m = 5e-4;
  m.d_b_m = 2.5e-3;
  m.rho_s_kg_m3 = m.rho_b_kg_m3 = 2500.0;
  m.restitution = 0.95;
  m.friction = 0.15;
  return m;
}

struct G0Case {
  const char* name;
  double d_s, d_b, alpha_s, alpha_b;
  double lebowitz, mansoori, carnahan_starling;
};

// alpha_g = 1 - alpha_s - alpha_b, xi = alpha_s/d_s + alpha_b/d_b, d_sb = d_s d_b/(d_s + d_b):
// paper_r5: alpha_g = 0.79, xi = 340 1/m, d_sb = 4.1667e-4 m -> 3 d_sb xi / alpha_g^2 = 0.68098...
const G0Case kCases[] = {
    {"paper_r5", 5e-4, 2.5e-3, 0.16, 0.05, 1.94680339689152379426e+0, 2.02821458117692289837e+0,
     1.81527221984467760157e+0},
    {"sand_biomass", 1e-4, 1.5e-3, 0.3, 0.1, 4.0625, 4.82783564814814814815e+0, 3.70370370370370370370e+0},
    // equal sizes: Mansoori and Carnahan-Starling coincide, as they must for a monodisperse system
    {"equal_size", 1e-3, 1e-3, 0.2, 0.2, 3.33333333333333333333e+0, 3.70370370370370370370e+0,
     3.70370370370370370370e+0},
};

TEST(RadialDistribution, HandValues) {
  for (const G0Case& c : kCases) {
    SCOPED_TRACE(c.name);
    EXPECT_NEAR(g0_unchecked(RadialDistribution::lebowitz, c.alpha_s, c.alpha_b, c.d_s, c.d_b, 0.64), c.lebowitz,
                kRel * c.lebowitz);
    EXPECT_NEAR(g0_unchecked(RadialDistribution::mansoori, c.alpha_s, c.alpha_b, c.d_s, c.d_b, 0.64), c.mansoori,
                kRel * c.mansoori);
    EXPECT_NEAR(g0_unchecked(RadialDistribution::carnahan_starling, c.alpha_s, c.alpha_b, c.d_s, c.d_b, 0.64),
                c.carnahan_starling, kRel * c.carnahan_starling);
  }
}

TEST(RadialDistribution, DiluteLimitIsOne) {
  for (auto rdf : {RadialDistribution::lebowitz, RadialDistribution::mansoori, RadialDistribution::carnahan_starling}) {
    EXPECT_DOUBLE_EQ(g0_unchecked(rdf, 0.0, 0.0, 5e-4, 2.5e-3, 0.64), 1.0);
    const double g = g0_unchecked(rdf, 1e-9, 1e-9, 5e-4, 2.5e-3, 0.64);
    EXPECT_NEAR(g, 1.0, 1e-7);
  }
}

TEST(RadialDistribution, PackingCapHoldsG0OnTheLimit) {
  // alpha_s + alpha_b = 0.8 > 0.64: fractions scaled by 0.8 -> (0.4, 0.24); hand value 11.419753086419753...
  const double g = g0_unchecked(RadialDistribution::lebowitz, 0.5, 0.3, 5e-4, 2.5e-3, 0.64);
  EXPECT_NEAR(g, 1.14197530864197530864e+1, kRel * g);
  EXPECT_TRUE(packing_capped(0.5, 0.3, 0.64));
  EXPECT_FALSE(packing_capped(0.3, 0.3, 0.64));
  // continuous across the limit, finite up to alpha_g -> 0
  const double below = g0_unchecked(RadialDistribution::lebowitz, 0.4 * (1 - 1e-12), 0.24 * (1 - 1e-12), 5e-4,
                                    2.5e-3, 0.64);
  EXPECT_NEAR(below, g0_unchecked(RadialDistribution::lebowitz, 0.4, 0.24, 5e-4, 2.5e-3, 0.64), 1e-9);
  EXPECT_TRUE(std::isfinite(g0_unchecked(RadialDistribution::mansoori, 0.6, 0.4 - 1e-15, 5e-4, 2.5e-3, 0.64)));
}

TEST(RadialDistribution, ValidatedEntryRejectsImpossibleFractions) {
  const Mixture m = paper_r5();
  EXPECT_THROW((void)g0(m, 0.6, 0.4), InvalidArgument);
  EXPECT_THROW((void)g0(m, -0.1, 0.2), InvalidArgument);
  EXPECT_THROW((void)g0(m, std::nan(""), 0.2), InvalidArgument);
  EXPECT_NEAR(g0(m, 0.16, 0.05), kCases[0].lebowitz, kRel * kCases[0].lebowitz);
}

TEST(RadialDistribution, Names) {
  EXPECT_EQ(radial_distribution_from_name("mansoori"), RadialDistribution::mansoori);
  EXPECT_EQ(name_of(RadialDistribution::carnahan_starling), "carnahan_starling");
  try {
    (void)radial_distribution_from_name("lebowitzz");
    FAIL() << "expected UnknownName";
  } catch (const UnknownName& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("lebowitzz"), std::string::npos);
    EXPECT_NE(msg.find("lebowitz, mansoori, carnahan_starling"), std::string::npos);
  }
}

}  // namespace
}  // namespace ssdrag
