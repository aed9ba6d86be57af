/// \file test_case_file.cpp
/// \brief Case files: every key of issue 3's example read back, and every error path with its message.
#include "dem/case/case_file.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "case_text.hpp"
#include "dem/case/build_case.hpp"
#include "dem/case/case_error.hpp"
#include "dem/case/relaxed_stream.hpp"

namespace ssdrag::dem {
namespace {

using test::example_case;
using test::replace;

/// The CaseError message of parsing (and building, if parsing passes) `text` as file `name`.
std::string error_of(const std::string& text, const std::string& name = "bad_case.toml") {
  try {
    const CaseSpec c = parse_case(text, name);
    (void)build_case(c);
  } catch (const CaseError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no CaseError for:\n" << text;
  return "";
}

TEST(CaseFile, ReadsEveryKeyOfTheIssueExample) {
  const CaseSpec c = parse_case(example_case(), "example.toml");
  EXPECT_EQ(c.file, "example.toml");
  EXPECT_EQ(c.text, example_case());
  ASSERT_EQ(c.materials.size(), 1U);
  EXPECT_EQ(c.materials[0].name, "glass");
  EXPECT_EQ(c.materials[0].density_kg_m3, 2500.0);
  EXPECT_EQ(c.materials[0].youngs_modulus_Pa, 1.0e9);
  EXPECT_EQ(c.materials[0].poisson_ratio, 0.2);
  EXPECT_EQ(c.contact.restitution, 0.95);
  EXPECT_EQ(c.contact.friction, 0.15);
  ASSERT_TRUE(c.big.has_value());
  EXPECT_EQ(c.big->material, "glass");
  EXPECT_EQ(c.big->diameter_m, 2.5e-3);
  EXPECT_EQ(c.big->position_m, (Vec3{0.0, 0.0, 0.0}));
  ASSERT_TRUE(c.stream.has_value());
  EXPECT_EQ(c.stream->diameter_m, 5.0e-4);
  EXPECT_EQ(c.stream->width_m, 3.0e-3);
  EXPECT_EQ(c.stream->height_m, 2.0e-3);
  EXPECT_EQ(c.stream->solid_fraction, 0.16);
  EXPECT_EQ(c.stream->velocity_m_s, (Vec3{0.0, 0.0, -0.5}));
  EXPECT_EQ(c.stream->gap_m, 2.5e-4);
  EXPECT_EQ(c.stream->seed, 1U);
  ASSERT_EQ(c.particles.size(), 1U);
  EXPECT_EQ(c.particles[0].diameter_m, 1.0e-3);
  EXPECT_EQ(c.particles[0].position_m, (Vec3{0.0, 0.0, -3.0e-3}));
  EXPECT_EQ(c.particles[0].velocity_m_s, (Vec3{0.0, 0.0, 1.0}));
  EXPECT_FALSE(c.particles[0].fixed);
  EXPECT_EQ(c.time.step_s, 2.5e-7);
  EXPECT_EQ(c.time.end_s, 1.0e-3);
  EXPECT_EQ(c.step_count(), 4000U);
  EXPECT_EQ(c.time.dt_fraction, 0.05);  // documented default
  EXPECT_FALSE(c.time.max_impact_speed_m_s.has_value());
  ASSERT_TRUE(c.averaging.has_value());
  EXPECT_EQ(c.averaging->window_s, 2.5e-4);
  EXPECT_EQ(c.averaging->edges, (std::vector<double>{1.0, 1.25, 1.5, 2.0, 2.5, 3.0}));
  EXPECT_EQ(c.output.force_every, 1U);
  EXPECT_EQ(c.output.snapshot_times_s, (std::vector<double>{0.0, 5.0e-4, 1.0e-3}));
  EXPECT_EQ(c.output.checkpoint_every, 100000U);  // documented default
}

TEST(CaseFile, ReadsTheAddedKeys) {
  std::string t = example_case();
  t = replace(t, "seed = 1\n", "seed = 7\nmax_attempts = 50\n");
  t = replace(t, "end = 1.0e-3\n", "end = 1.0e-3\nmax_impact_speed = 3.0\ndt_fraction = 0.1\n");
  t = replace(t, "force_every = 1 ", "force_every = 4\ncheckpoint_every = 33 ");
  t += "\n[domain]\nmargin = 2.0e-3\ndownstream = 4.0e-3\n\n[physics]\nbody_acceleration = [0.0, 0.0, -9.81]\n";
  t += "\n[[contact.pairs]]\nmaterials = [\"glass\", \"steel\"]\nrestitution = 0.9\n";
  t = replace(t, "[contact]", "[materials.steel]\ndensity = 7800.0\nyoungs_modulus = 2.0e11\npoisson_ratio = 0.3\n\n[contact]");
  const CaseSpec c = parse_case(t, "more.toml");
  EXPECT_EQ(c.stream->seed, 7U);
  EXPECT_EQ(c.stream->max_attempts, 50U);
  EXPECT_EQ(*c.time.max_impact_speed_m_s, 3.0);
  EXPECT_EQ(c.time.dt_fraction, 0.1);
  EXPECT_EQ(c.output.force_every, 4U);
  EXPECT_EQ(c.output.checkpoint_every, 33U);
  EXPECT_EQ(*c.domain.margin_m, 2.0e-3);
  EXPECT_EQ(*c.domain.downstream_m, 4.0e-3);
  EXPECT_EQ(c.body_acceleration_m_s2, (Vec3{0.0, 0.0, -9.81}));
  ASSERT_EQ(c.materials.size(), 2U);
  ASSERT_EQ(c.contact.pairs.size(), 1U);
  EXPECT_EQ(c.contact.pairs[0].restitution, 0.9);
  EXPECT_EQ(c.contact.pairs[0].friction, 0.15);  // inherited from [contact]
  const BuiltCase b = build_case(c);
  const std::size_t glass = c.material_index("glass"), steel = c.material_index("steel");
  EXPECT_EQ(b.setup.pair_contact[pair_index(steel, glass, 2)].restitution, 0.9);
  EXPECT_EQ(b.setup.pair_contact[pair_index(glass, glass, 2)].restitution, 0.95);
}

TEST(CaseFile, RelaxedPlacementPlacesDenseStreams) {
  std::string t = replace(example_case(), "solid_fraction = 0.16", "solid_fraction = 0.45\nplacement = \"relaxed\"");
  const CaseSpec c = parse_case(t, "dense.toml");
  EXPECT_EQ(c.stream->placement, StreamSpec::Placement::relaxed);
  EXPECT_EQ(c.stream->sweeps, default_relaxed_sweeps);
  const BuiltCase b = build_case(c);
  EXPECT_NEAR(b.stream_achieved_fraction, 0.45, 1e-3);
  const CaseSpec fewer = parse_case(replace(t, "seed = 1\n", "seed = 1\nsweeps = 7\n"), "dense.toml");
  EXPECT_EQ(fewer.stream->sweeps, 7U);
  EXPECT_EQ(parse_case(example_case(), "x.toml").stream->placement, StreamSpec::Placement::sequential);
}

TEST(CaseFile, AcceptsTheAveragingKeysOfIssue4) {
  const std::string t = replace(example_case(), "window = 2.5e-4\n",
                                "window = 2.5e-4\nsample_every = 10\nnormalization = \"volume\"\n"
                                "steady_tolerance = 0.2\nsteady_trim = 1\nblock_min = 4\n");
  EXPECT_NO_THROW((void)parse_case(t, "avg.toml"));
}

TEST(CaseFile, IntegersAreAcceptedForReals) {
  const CaseSpec c = parse_case(replace(example_case(), "density = 2500.0", "density = 2500"), "x.toml");
  EXPECT_EQ(c.materials[0].density_kg_m3, 2500.0);
}

// ---- error paths (issue 3): each message names the file and the key ----

TEST(CaseFileErrors, MissingSection) {
  std::string t = example_case();
  t = replace(t, "[time]\nstep = 2.5e-7\nend = 1.0e-3\n", "");
  const std::string m = error_of(t, "no_time.toml");
  EXPECT_NE(m.find("no_time.toml"), std::string::npos) << m;
  EXPECT_NE(m.find("missing section [time]"), std::string::npos) << m;
  const std::string m2 = error_of(replace(example_case(), "[contact]                    # every pair\nrestitution = 0.95\nfriction = 0.15\n", ""));
  EXPECT_NE(m2.find("missing section [contact]"), std::string::npos) << m2;
}

TEST(CaseFileErrors, MissingKey) {
  const std::string m = error_of(replace(example_case(), "step = 2.5e-7\n", ""));
  EXPECT_NE(m.find("bad_case.toml"), std::string::npos) << m;
  EXPECT_NE(m.find("missing key 'time.step'"), std::string::npos) << m;
}

TEST(CaseFileErrors, WrongType) {
  const std::string m = error_of(replace(example_case(), "solid_fraction = 0.16", "solid_fraction = \"0.16\""));
  EXPECT_NE(m.find("bad_case.toml:"), std::string::npos) << m;
  EXPECT_NE(m.find("stream.solid_fraction"), std::string::npos) << m;
  EXPECT_NE(m.find("expected a number"), std::string::npos) << m;
  EXPECT_NE(m.find("a string"), std::string::npos) << m;
  const std::string m2 = error_of(replace(example_case(), "force_every = 1", "force_every = 1.5"));
  EXPECT_NE(m2.find("output.force_every: expected an integer"), std::string::npos) << m2;
  const std::string m3 = error_of(replace(example_case(), "velocity = [0.0, 0.0, -0.5]", "velocity = [0.0, -0.5]"));
  EXPECT_NE(m3.find("stream.velocity: expected an array of 3 numbers"), std::string::npos) << m3;
  const std::string m4 = error_of(replace(example_case(), "fixed = false", "fixed = 0"));
  EXPECT_NE(m4.find("particles[0].fixed: expected true or false"), std::string::npos) << m4;
  const std::string m5 = error_of(replace(example_case(), "[[particles]]", "[particles]"));
  EXPECT_NE(m5.find("particles: expected an array of tables, written [[particles]]"), std::string::npos) << m5;
}

TEST(CaseFileErrors, UnknownKeyWithSuggestion) {
  const std::string m = error_of(replace(example_case(), "solid_fraction = 0.16", "solid_fractoin = 0.16"), "typo.toml");
  EXPECT_NE(m.find("typo.toml:"), std::string::npos) << m;
  EXPECT_NE(m.find("unknown key 'stream.solid_fractoin'"), std::string::npos) << m;
  EXPECT_NE(m.find("did you mean 'solid_fraction'"), std::string::npos) << m;
  const std::string m2 = error_of(example_case() + "\n[outptu]\nforce_every = 2\n");
  EXPECT_NE(m2.find("unknown key 'outptu'"), std::string::npos) << m2;
  EXPECT_NE(m2.find("did you mean 'output'"), std::string::npos) << m2;
  const std::string m3 = error_of(replace(example_case(), "youngs_modulus = 1.0e9", "youngs_modulus = 1.0e9\nyoung = 1.0"));
  EXPECT_NE(m3.find("unknown key 'materials.glass.young'"), std::string::npos) << m3;
}

TEST(CaseFileErrors, NegativeDiameter) {
  const std::string m = error_of(replace(example_case(), "diameter = 2.5e-3", "diameter = -2.5e-3"));
  EXPECT_NE(m.find("bad_case.toml:"), std::string::npos) << m;
  EXPECT_NE(m.find("big.diameter = -0.0025"), std::string::npos) << m;
  EXPECT_NE(m.find("allowed range (0, inf)"), std::string::npos) << m;
}

TEST(CaseFileErrors, OutOfRangeValues) {
  const std::string m = error_of(replace(example_case(), "poisson_ratio = 0.2", "poisson_ratio = 0.7"));
  EXPECT_NE(m.find("materials.glass.poisson_ratio = 0.7"), std::string::npos) << m;
  EXPECT_NE(m.find("[0, 0.5]"), std::string::npos) << m;
  const std::string m2 = error_of(replace(example_case(), "restitution = 0.95", "restitution = 0.0"));
  EXPECT_NE(m2.find("contact.restitution"), std::string::npos) << m2;
  EXPECT_NE(m2.find("(0.05, 1]"), std::string::npos) << m2;
  const std::string m3 = error_of(replace(example_case(), "snapshot_times = [0.0, 5.0e-4, 1.0e-3]", "snapshot_times = [0.0, 2.0e-3]"));
  EXPECT_NE(m3.find("output.snapshot_times[1]"), std::string::npos) << m3;
  const std::string m4 = error_of(replace(example_case(), "material = \"glass\"\ndiameter = 2.5e-3", "material = \"steel\"\ndiameter = 2.5e-3"));
  EXPECT_NE(m4.find("big.material = \"steel\" is not a material"), std::string::npos) << m4;
  const std::string m5 = error_of(replace(example_case(), "edges = [1.0, 1.25,", "edges = [1.25, 1.0,"));
  EXPECT_NE(m5.find("averaging.edges"), std::string::npos) << m5;
}

TEST(CaseFileErrors, UnreachableSolidFraction) {
  // Beyond what random sequential addition can reach at all: refused before placement.
  const std::string m = error_of(replace(example_case(), "solid_fraction = 0.16", "solid_fraction = 0.5"));
  EXPECT_NE(m.find("stream.solid_fraction = 0.5 cannot be reached"), std::string::npos) << m;
  EXPECT_NE(m.find("bad_case.toml"), std::string::npos) << m;
  // Within the range but not reached by the placement with its attempt budget.
  std::string t = replace(example_case(), "solid_fraction = 0.16", "solid_fraction = 0.34");
  t = replace(t, "seed = 1\n", "seed = 1\nmax_attempts = 20\n");
  const std::string m2 = error_of(t);
  EXPECT_NE(m2.find("stream.solid_fraction = 0.34 cannot be reached"), std::string::npos) << m2;
  EXPECT_NE(m2.find("stream.max_attempts"), std::string::npos) << m2;
}

TEST(CaseFileErrors, ZeroSolidFractionIsOutOfRangeNotUnreachable) {
  // 0 is no placement limit: a range error (> 0), worded like the others.
  for (const char* zero : {"0", "0.0"}) {
    const std::string m = error_of(replace(example_case(), "solid_fraction = 0.16", std::string("solid_fraction = ") + zero));
    EXPECT_NE(m.find("bad_case.toml:"), std::string::npos) << m;
    EXPECT_NE(m.find("stream.solid_fraction = 0 is outside the allowed range (0, 0.35]"), std::string::npos) << m;
    EXPECT_EQ(m.find("cannot be reached"), std::string::npos) << m;
  }
  const std::string m2 = error_of(replace(example_case(), "solid_fraction = 0.16", "solid_fraction = -0.1\nplacement = \"relaxed\""));
  EXPECT_NE(m2.find("stream.solid_fraction = -0.1 is outside the allowed range (0, 0.5]"), std::string::npos) << m2;
}

TEST(CaseFileErrors, UnboundedIntegersSayAtLeastNotTheLargestInteger) {
  const std::string m = error_of(replace(example_case(), "force_every = 1", "force_every = 0"));
  EXPECT_NE(m.find("output.force_every = 0 is outside the allowed range (an integer >= 1)"), std::string::npos) << m;
  EXPECT_EQ(m.find("9223372036854775807"), std::string::npos) << m;
}

TEST(CaseFileErrors, WindowShorterThanOneTimeStep) {
  const std::string text = replace(example_case(), "window = 2.5e-4", "window = 1e-7");
  const std::string m = error_of(text, "short_window.toml");
  const auto line = 1 + std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(text.find("window = 1e-7")), '\n');
  EXPECT_NE(m.find("short_window.toml:" + std::to_string(line) + ": averaging.window = 1e-07 s is shorter than one "
                   "time step (time.step = 2.5e-07 s): allowed range >= 2.5e-07 s"),
            std::string::npos)
      << m;
  // One step exactly is a window (of one step).
  EXPECT_NO_THROW((void)parse_case(replace(example_case(), "window = 2.5e-4", "window = 2.5e-7"), "x.toml"));
}

TEST(CaseFileErrors, PlacementKeys) {
  const std::string dense = replace(example_case(), "solid_fraction = 0.16", "solid_fraction = 0.45");
  // Sequential addition cannot reach 0.45: the message points to the relaxed placement.
  const std::string m = error_of(dense);
  EXPECT_NE(m.find("stream.solid_fraction = 0.45 cannot be reached"), std::string::npos) << m;
  EXPECT_NE(m.find("placement = \"relaxed\""), std::string::npos) << m;
  const std::string m2 = error_of(replace(dense, "seed = 1\n", "seed = 1\nplacement = \"lattice\"\n"));
  EXPECT_NE(m2.find("stream.placement = 'lattice'"), std::string::npos) << m2;
  EXPECT_NE(m2.find("\"sequential\""), std::string::npos) << m2;
  const std::string m3 = error_of(replace(example_case(), "seed = 1\n", "seed = 1\nsweeps = 10\n"));
  EXPECT_NE(m3.find("stream.sweeps"), std::string::npos) << m3;
  const std::string too_dense = replace(example_case(), "solid_fraction = 0.16", "solid_fraction = 0.55\nplacement = \"relaxed\"");
  const std::string m4 = error_of(too_dense);
  EXPECT_NE(m4.find("stream.solid_fraction = 0.55 cannot be reached by the relaxed placement"), std::string::npos) << m4;
  EXPECT_NE(m4.find("(0, 0.5]"), std::string::npos) << m4;
  const std::string m5 = error_of(replace(too_dense, "0.55", "0.45\nsweeps = -1"));
  EXPECT_NE(m5.find("stream.sweeps = -1 is outside the allowed range"), std::string::npos) << m5;
}

TEST(CaseFileErrors, TimeStepTooLarge) {
  const std::string text = replace(example_case(), "step = 2.5e-7", "step = 1.0e-6");
  const std::string m = error_of(text, "big_dt.toml");
  // FILE:LINE of the key, as every other case-file error.
  const auto line = 1 + std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(text.find("\nstep = ") + 1), '\n');
  EXPECT_NE(m.find("big_dt.toml:" + std::to_string(line) + ": time.step"), std::string::npos) << m;
  EXPECT_NE(m.find("time.step = 1e-06 s is too large"), std::string::npos) << m;
  EXPECT_NE(m.find("Hertz contact time"), std::string::npos) << m;
  EXPECT_NE(m.find("or less would do"), std::string::npos) << m;
}

TEST(CaseFileErrors, NotToml) {
  const std::string m = error_of("[time\nstep = 1\n", "broken.toml");
  EXPECT_NE(m.find("broken.toml:1: not valid TOML"), std::string::npos) << m;
}

TEST(CaseFileErrors, MissingFile) {
  EXPECT_THROW((void)load_case("/nonexistent/case.toml"), CaseError);
}

TEST(CaseFileErrors, FixedParticleMustNotMove) {
  const std::string m = error_of(replace(example_case(), "fixed = false", "fixed = true"));
  EXPECT_NE(m.find("particles[0]: a fixed particle does not move"), std::string::npos) << m;
}

TEST(CaseFileErrors, OverlappingExplicitParticles) {
  const std::string m = error_of(replace(example_case(), "position = [0.0, 0.0, -3.0e-3]", "position = [0.0, 0.0, -1.5e-3]"));
  EXPECT_NE(m.find("particles[0].position overlaps big"), std::string::npos) << m;
}

TEST(CaseFileErrors, ErrorsAreSsdragErrors) {
  try {
    (void)parse_case("x = 1\n", "y.toml");
    FAIL();
  } catch (const ssdrag::Error& e) {
    EXPECT_NE(std::string(e.what()).find("unknown key 'x'"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace ssdrag::dem
