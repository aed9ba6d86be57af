/// \file test_build_case.cpp
/// \brief CaseSpec -> SimulationSetup: particle order and ids, the stream box, the removal box, the time-step
/// check, the paper's cases in data/cases.
#include "dem/case/build_case.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <numbers>
#include <string>

#include "case_text.hpp"
#include "dem/case/case_error.hpp"
#include "dem/case/case_file.hpp"

namespace ssdrag::dem {
namespace {

std::string source_dir() {
  const char* s = std::getenv("SSDRAG_SOURCE_DIR");
  return s != nullptr ? s : SSDRAG_TEST_SOURCE_DIR;
}

TEST(BuildCase, OrderIdsAndFixedParticles) {
  std::string t = test::example_case();
  t += "\n[[particles]]\nmaterial = \"glass\"\ndiameter = 1.0e-3\nposition = [5.0e-3, 0.0, -5.0e-3]\nfixed = true\n";
  const CaseSpec c = parse_case(t, "order.toml");
  const BuiltCase b = build_case(c, 3);
  EXPECT_EQ(b.setup.threads, 3);
  const auto& p = b.setup.particles;
  ASSERT_GE(p.size(), 3U);
  EXPECT_EQ(p[0].id, 0U);
  EXPECT_TRUE(p[0].fixed);
  EXPECT_EQ(p[0].diameter_m, 2.5e-3);
  EXPECT_EQ(p[1].id, 1U);
  EXPECT_FALSE(p[1].fixed);
  EXPECT_EQ(p[2].id, 2U);
  EXPECT_TRUE(p[2].fixed);
  EXPECT_EQ(b.fixed_names, (std::vector<std::string>{"big", "particles[1]"}));
  EXPECT_EQ(b.fixed_ids, (std::vector<std::uint64_t>{0, 2}));
  EXPECT_EQ(p.size(), 3 + b.stream_count);
  for (std::size_t i = 3; i < p.size(); ++i) {
    EXPECT_EQ(p[i].id, i);
    EXPECT_EQ(p[i].velocity_m_s, (Vec3{0.0, 0.0, -0.5}));
    // Stream above the big particle: near face at R_b + gap.
    EXPECT_GE(p[i].position_m.z - 2.5e-4, 1.25e-3 + 2.5e-4 - 1e-15);
    EXPECT_LE(p[i].position_m.z + 2.5e-4, 1.25e-3 + 2.5e-4 + 2.0e-3 + 1e-15);
    EXPECT_LE(std::abs(p[i].position_m.x) + 2.5e-4, 1.5e-3 + 1e-15);
  }
  // The removal box holds every initial particle.
  for (const auto& q : p) {
    EXPECT_GT(q.position_m.x, b.setup.bounds.lo.x); EXPECT_LT(q.position_m.x, b.setup.bounds.hi.x);
    EXPECT_GT(q.position_m.z, b.setup.bounds.lo.z); EXPECT_LT(q.position_m.z, b.setup.bounds.hi.z);
  }
  EXPECT_EQ(b.steps, 4000U);
  EXPECT_EQ(b.snapshot_steps, (std::vector<std::uint64_t>{0, 2000, 4000}));
}

TEST(BuildCase, StreamBelowForUpwardVelocity) {
  const std::string t = test::replace(test::replace(test::example_case(), "velocity = [0.0, 0.0, -0.5]", "velocity = [0.0, 0.0, 0.5]"),
                                      "position = [0.0, 0.0, -3.0e-3]", "position = [0.0, 0.0, 6.0e-3]");
  const BuiltCase b = build_case(parse_case(t, "up.toml"));
  EXPECT_DOUBLE_EQ(b.stream_hi_m.z, -1.25e-3 - 2.5e-4);
  EXPECT_GT(b.setup.bounds.hi.z, 0.0);
}

TEST(BuildCase, TimeStepCheckAgainstHertz) {
  const CaseSpec c = parse_case(test::example_case(), "x.toml");
  const TimeStepCheck t = check_time_step(c);
  // Largest initial speed 1 m/s (the explicit particle), times the documented factor 2.
  EXPECT_EQ(t.impact_speed_m_s, 2.0);
  // Independent Hertz contact time of two 0.5 mm glass spheres (Johnson 1985): the shortest of the case's pairs.
  const double m = 2500.0 * std::numbers::pi / 6.0 * std::pow(5.0e-4, 3);
  const double m_eff = m / 2.0, r_eff = 2.5e-4 / 2.0, y_eff = 1.0e9 / (2.0 * (1.0 - 0.2 * 0.2));
  const double tc = 2.868 * std::pow(m_eff * m_eff / (r_eff * y_eff * y_eff * 2.0), 0.2);
  EXPECT_NEAR(t.contact_time_s, tc, 1e-3 * tc);
  EXPECT_NEAR(t.allowed_step_s, 0.05 * tc, 1e-3 * 0.05 * tc);
  EXPECT_TRUE(t.ok);
}

TEST(BuildCase, NothingMovesNeedsMaxImpactSpeed) {
  std::string t = R"([materials.glass]
density = 2500.0
youngs_modulus = 1.0e9
poisson_ratio = 0.2
[contact]
restitution = 0.9
friction = 0.1
[time]
step = 1.0e-7
end = 1.0e-5
[[particles]]
material = "glass"
diameter = 1.0e-3
position = [0.0, 0.0, 0.0]
[[particles]]
material = "glass"
diameter = 1.0e-3
position = [0.0, 0.0, 2.0e-3]
)";
  try {
    (void)build_case(parse_case(t, "still.toml"));
    FAIL();
  } catch (const CaseError& e) {
    EXPECT_NE(std::string(e.what()).find("time.max_impact_speed"), std::string::npos) << e.what();
  }
  t = test::replace(t, "end = 1.0e-5\n", "end = 1.0e-5\nmax_impact_speed = 1.0\n");
  const BuiltCase b = build_case(parse_case(t, "still.toml"));
  EXPECT_EQ(b.time_step.impact_speed_m_s, 1.0);
  EXPECT_GT(b.setup.bounds.hi.x, 1e299);  // no stream, no [domain]: unbounded
}

TEST(BuildCase, PaperCasesInData) {
  struct Expect { const char* file; double d_b, fraction; };
  for (const Expect& e : {Expect{"paper_db5.toml", 2.5e-3, 0.16}, Expect{"paper_db10.toml", 5.0e-3, 0.10},
                          Expect{"paper_db15.toml", 7.5e-3, 0.06}}) {
    const CaseSpec c = load_case(source_dir() + "/data/cases/" + e.file);
    EXPECT_EQ(c.big->diameter_m, e.d_b) << e.file;
    EXPECT_EQ(c.stream->solid_fraction, e.fraction) << e.file;
    EXPECT_EQ(c.stream->diameter_m, 5.0e-4);
    EXPECT_EQ(c.time.step_s, 2.5e-7);
    EXPECT_EQ(c.time.end_s, 0.2);
    EXPECT_EQ(c.materials[0].density_kg_m3, 2500.0);
    EXPECT_EQ(c.materials[0].youngs_modulus_Pa, 1.0e9);
    EXPECT_EQ(c.materials[0].poisson_ratio, 0.2);
    EXPECT_EQ(c.contact.restitution, 0.95);
    EXPECT_EQ(c.contact.friction, 0.15);
    EXPECT_TRUE(check_time_step(c).ok) << e.file;
  }
  const BuiltCase b = build_case(load_case(source_dir() + "/data/cases/paper_db5.toml"));
  EXPECT_EQ(b.setup.particles.size(), 58672U);
  EXPECT_NEAR(b.stream_achieved_fraction, 0.16, 1e-5);
}

TEST(BuildCase, SmallCasesInDataBuild) {
  for (const char* f : {"small_db5.toml", "small_db15_narrow.toml", "impact_two_spheres.toml"}) {
    const CaseSpec c = load_case(source_dir() + "/data/cases/" + f);
    EXPECT_NO_THROW((void)build_case(c)) << f;
  }
}

}  // namespace
}  // namespace ssdrag::dem
