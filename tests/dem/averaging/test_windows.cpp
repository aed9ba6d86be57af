// A synthetic run (particles placed, forces given, no DEM) whose window means, Syamlal prediction and omega
// are known in closed form; the steady rule; block standard errors; checkpoint round trip; samples out of
// order refused.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "dem/averaging/averager.hpp"
#include "dem/averaging/windows.hpp"
#include "ssdrag/error.hpp"
#include "synthetic.hpp"

namespace av = ssdrag::dem::averaging;
namespace sy = synthetic;

TEST(Windows, SyntheticRunMatchesClosedForm) {
  av::Averager a(sy::config());
  sy::feed(a, 1, sy::steps);
  const av::Results r = a.results();
  ASSERT_EQ(r.windows, 10u);
  ASSERT_EQ(r.cvs, 2u);
  const double unit = sy::d_s + sy::d_b;
  for (std::size_t w = 0; w < r.windows; ++w) {
    EXPECT_DOUBLE_EQ(r.t_start[w], 1e-3 * static_cast<double>(w));
    EXPECT_EQ(r.force_steps[w], 1000u);
    EXPECT_EQ(r.samples[w], 10u);
    EXPECT_NEAR(r.contacts_mean[w], 2.0, 1e-15);
    EXPECT_NEAR(r.force_mean_N[3 * w + 2], -sy::G(w), 1e-15);
    for (std::size_t j = 0; j < 2; ++j) {
      const std::size_t k = w * 2 + j;
      const double L = unit * (j == 0 ? 1.0 : 2.0);
      const double V = L * L * L;
      const double as = sy::count[w] * sy::particle_volume(sy::d_s) / V;
      const double ab = sy::particle_volume(sy::d_b) / V;
      EXPECT_NEAR(r.alpha_s[k], as, 1e-14);
      EXPECT_NEAR(r.alpha_b[k], ab, 1e-14);
      EXPECT_NEAR(r.F_dem[3 * k], 0.3 * sy::G(w) / V, 1e-9 * sy::G(w) / V);
      EXPECT_NEAR(r.F_dem[3 * k + 2], -sy::G(w) / V, 1e-12 * sy::G(w) / V);
      if (sy::count[w] == 0) {
        EXPECT_TRUE(std::isnan(r.omega[k]));
        continue;
      }
      EXPECT_NEAR(r.u_s[3 * k], 0.0, 1e-15);
      EXPECT_NEAR(r.u_s[3 * k + 2], -sy::speed, 1e-15);
      EXPECT_EQ(r.u_b[3 * k + 2], 0.0);
      const double K = sy::syamlal_K(as, ab, sy::speed);
      EXPECT_NEAR(r.F_sy[3 * k + 2], -K * sy::speed, 1e-12 * K * sy::speed);
      const double omega = (sy::G(w) / V) / (K * sy::speed);
      EXPECT_NEAR(r.omega[k], omega, 1e-12 * omega) << w << " " << j;
    }
  }
  // Steady rule: plateau 8 particles (windows 3..7 are candidates), one window trimmed at each end.
  const std::vector<std::uint8_t> expected{0, 0, 0, 0, 1, 1, 1, 0, 0, 0};
  EXPECT_EQ(r.steady, expected);
  for (std::size_t j = 0; j < 2; ++j) {
    double s = 0, ss = 0;
    std::vector<double> om;
    for (std::size_t w = 4; w <= 6; ++w) om.push_back(r.omega[w * 2 + j]);
    for (const double v : om) s += v;
    const double mean = s / 3.0;
    for (const double v : om) ss += (v - mean) * (v - mean);
    EXPECT_NEAR(r.omega_mean[j], mean, 1e-14 * mean);
    EXPECT_NEAR(r.omega_sem[j], std::sqrt(ss / 2.0 / 3.0), 1e-12 * mean);
    EXPECT_NEAR(r.alpha_s_mean[j], r.alpha_s[4 * 2 + j], 1e-15);
    EXPECT_EQ(r.steady_windows[j], 3u);
    EXPECT_DOUBLE_EQ(r.delta_star[j], j == 0 ? 1.0 : 2.0);
  }
}

TEST(Windows, ContactsNormalizationDividesByTheMeanContactCount) {
  av::Config c = sy::config();
  c.options.normalization = av::ForceNormalization::contacts;
  av::Averager a(c);
  sy::feed(a, 1, sy::steps);
  av::Averager v(sy::config());
  sy::feed(v, 1, sy::steps);
  const av::Results rc = a.results(), rv = v.results();
  for (std::size_t k = 0; k < rc.F_dem.size(); ++k) EXPECT_NEAR(rc.F_dem[k], rv.F_dem[k] / 2.0, 1e-12 * std::abs(rv.F_dem[k]));
}

TEST(Windows, SamplingIntervalDoesNotChangeAStationaryField) {
  av::Config c = sy::config();
  c.options.sample_every = 10;
  av::Averager a(c);
  sy::feed(a, 1, sy::steps);
  av::Averager b(sy::config());
  sy::feed(b, 1, sy::steps);
  const av::Results ra = a.results(), rb = b.results();
  EXPECT_EQ(ra.samples[3], 100u);
  for (std::size_t k = 0; k < ra.omega.size(); ++k) {
    if (std::isnan(rb.omega[k])) continue;
    EXPECT_NEAR(ra.omega[k], rb.omega[k], 1e-12 * rb.omega[k]);
  }
}

TEST(Windows, CheckpointRoundTripIsBitIdentical) {
  av::Averager whole(sy::config());
  sy::feed(whole, 1, sy::steps);
  av::Averager first(sy::config());
  sy::feed(first, 1, 4321);  // mid-bin, mid-window
  const std::vector<std::byte> bytes = first.save_state();
  av::Averager resumed(sy::config());
  resumed.restore_state(bytes);
  sy::feed(resumed, 4322, sy::steps);
  const av::Results a = whole.results(), b = resumed.results();
  EXPECT_EQ(a.omega.size(), b.omega.size());
  for (std::size_t k = 0; k < a.omega.size(); ++k) {
    if (std::isnan(a.omega[k])) { EXPECT_TRUE(std::isnan(b.omega[k])); continue; }
    EXPECT_EQ(a.omega[k], b.omega[k]);
  }
  for (std::size_t k = 0; k < a.F_dem.size(); ++k) EXPECT_EQ(a.F_dem[k], b.F_dem[k]);
  // A state from another configuration is refused; so are truncated bytes.
  av::Config other = sy::config();
  other.options.edges = {1.0};
  av::Averager o(other);
  EXPECT_THROW(o.restore_state(bytes), ssdrag::InvalidArgument);
  av::Averager t(sy::config());
  EXPECT_THROW(t.restore_state(std::span<const std::byte>(bytes.data(), bytes.size() / 2)), ssdrag::InvalidArgument);
}

TEST(Averager, ASampleNotAfterTheLastOneIsRefused) {
  // Like add_step: a repeated or earlier sample would be counted twice or in the wrong window.
  av::Averager a(sy::config());
  a.add_sample(300, sy::state(0));
  for (const std::uint64_t s : {300u, 200u}) {
    try {
      a.add_sample(s, sy::state(0));
      FAIL() << "a sample at step " << s << " after one at step 300 must be refused";
    } catch (const ssdrag::InvalidArgument& e) {
      const std::string expected =
          "sample at step " + std::to_string(s) + " given after the sample at step 300 (sample steps must increase)";
      EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
    }
  }
  // The sums path (the worker's) is refused the same way; nothing refused was recorded.
  const std::vector<double> sums = a.sample_sums(sy::state(0));
  EXPECT_THROW(a.add_sample_sums(300, sums), ssdrag::InvalidArgument);
  EXPECT_EQ(a.series().sample_step, (std::vector<std::uint64_t>{300}));
  a.add_sample_sums(400, sums);
  EXPECT_EQ(a.series().sample_step, (std::vector<std::uint64_t>{300, 400}));
}

TEST(Averager, SampleOrderIsCheckedAfterARestore) {
  av::Averager first(sy::config());
  sy::feed(first, 1, 4321);  // last sample at step 4300
  av::Averager resumed(sy::config());
  resumed.restore_state(first.save_state());
  EXPECT_THROW(resumed.add_sample(4300, sy::state(4)), ssdrag::InvalidArgument);
  EXPECT_THROW(resumed.add_sample(100, sy::state(0)), ssdrag::InvalidArgument);
  // The refusals left the state alone: the run goes on as if uninterrupted.
  EXPECT_EQ(resumed.save_state(), first.save_state());
  sy::feed(resumed, 4322, sy::steps);
  av::Averager whole(sy::config());
  sy::feed(whole, 1, sy::steps);
  EXPECT_EQ(resumed.save_state(), whole.save_state());
}

TEST(Steady, LongestRunWithinToleranceTrimmed) {
  double plateau = 0.0;
  const std::vector<double> a{0.0, 0.05, 0.1, 0.15, 0.16, 0.17, 0.15, 0.16, 0.16, 0.1, 0.02, 0.16};
  const auto s = av::detect_steady(a, {}, 0.1, 1, plateau);
  EXPECT_NEAR(plateau, 0.16, 1e-15);
  const std::vector<std::uint8_t> expected{0, 0, 0, 0, 1, 1, 1, 1, 0, 0, 0, 0};
  EXPECT_EQ(s, expected);
  // Unusable windows break the run.
  std::vector<std::uint8_t> usable(a.size(), 1);
  usable[6] = 0;
  const auto s2 = av::detect_steady(a, usable, 0.1, 0, plateau);
  const std::vector<std::uint8_t> expected2{0, 0, 0, 1, 1, 1, 0, 0, 0, 0, 0, 0};
  EXPECT_EQ(s2, expected2);
  // Too short after trimming: nothing steady.
  const auto s3 = av::detect_steady(std::vector<double>{0.0, 0.1, 0.1, 0.0}, {}, 0.1, 1, plateau);
  EXPECT_EQ(s3, (std::vector<std::uint8_t>{0, 0, 0, 0}));
}

TEST(BlockAveraging, IndependentAndCorrelatedValues) {
  std::uint64_t block = 0;
  const std::vector<double> x{1, 2, 3, 4};
  EXPECT_NEAR(av::block_standard_error(x, 4, block), std::sqrt(5.0 / 3.0 / 4.0), 1e-15);
  EXPECT_EQ(block, 1u);
  // Each value repeated 4 times: the naive error is too small by about 2; block averaging recovers it.
  std::vector<double> y;
  for (int i = 0; i < 16; ++i) {
    for (int k = 0; k < 4; ++k) y.push_back(static_cast<double>((i * 7) % 5));
  }
  std::vector<double> z;
  for (int i = 0; i < 16; ++i) z.push_back(static_cast<double>((i * 7) % 5));
  std::uint64_t bz = 0;
  const double sez = av::block_standard_error(z, 4, bz);
  const double sey = av::block_standard_error(y, 4, block);
  EXPECT_GE(block, 4u);
  EXPECT_NEAR(sey, sez, 0.35 * sez);
  EXPECT_TRUE(std::isnan(av::block_standard_error(std::vector<double>{1.0}, 4, block)));
}

TEST(Options, Validation) {
  av::Config c = sy::config();
  c.options.edges = {0.5};  // smaller than the big particle
  EXPECT_THROW(av::Averager a(c), ssdrag::InvalidArgument);
  c = sy::config();
  c.options.edges = {2.0, 1.0};
  EXPECT_THROW(av::Averager a(c), ssdrag::InvalidArgument);
  c = sy::config();
  c.options.sample_every = 0;
  EXPECT_THROW(av::Averager a(c), ssdrag::InvalidArgument);
  EXPECT_THROW((void)av::parse_normalization("per_contact"), ssdrag::InvalidArgument);
}

TEST(Options, FromCaseText) {
  const std::string text = std::string(sy::case_text) +
                           "sample_every = 50\nnormalization = \"contacts\"\nsteady_tolerance = 0.1\nsteady_trim = 2\n";
  const av::Options o = av::options_from_case_text(text, "x.toml");
  EXPECT_EQ(o.sample_every, 50u);
  EXPECT_EQ(o.normalization, av::ForceNormalization::contacts);
  EXPECT_EQ(o.steady_trim, 2u);
  EXPECT_DOUBLE_EQ(o.steady_tolerance, 0.1);
  EXPECT_DOUBLE_EQ(o.window_s, 1e-3);
  EXPECT_EQ(o.edges, (std::vector<double>{1.0, 2.0}));
  EXPECT_ANY_THROW((void)av::options_from_case_text(std::string(sy::case_text) + "sample_every = 0\n", "x.toml"));
  EXPECT_ANY_THROW((void)av::options_from_case_text(std::string(sy::case_text) + "normalization = \"n\"\n", "x.toml"));
}
