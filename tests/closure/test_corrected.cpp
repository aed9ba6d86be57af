// K_cg = omega K_sb: composition, validity policies (clamp / strict / clamped reporting), batched path.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <limits>
#include <thread>
#include <vector>

#include "ssdrag/corrected.hpp"
#include "ssdrag/correction_registry.hpp"
#include "ssdrag/error.hpp"
#include "ssdrag/model_file.hpp"
#include "ssdrag/syamlal.hpp"

namespace ssdrag {
namespace {

Mixture paper(double ratio) {
  Mixture m;
  m.d_s_m = 5e-4;
  m.d_b_m = ratio * 5e-4;
  m.rho_s_kg_m3 = m.rho_b_kg_m3 = 2500.0;
  m.restitution = 0.95;
  m.friction = 0.15;
  return m;
}

CorrectionModel plateau_model() {
  ValidityBox box;
  box.delta_star = {1.0, 3.0};
  box.ratio = {5.0, 15.0};
  box.alpha_s = {0.05, 0.2};
  return CorrectionModel(correction_form("exp_plateau"), {1.2, 0.7, 0.8, 0.3, 0.2}, box);
}

TEST(Corrected, IsOmegaTimesSyamlal) {
  const CorrectionModel model = plateau_model();
  const Mixture m = paper(15.0);
  const double delta = 2.0 * (m.d_s_m + m.d_b_m);  // Delta* = 2
  bool clamped = true;
  const double K = corrected_coefficient(model, m, 0.16, 0.05, 0.5, delta, &clamped);
  EXPECT_FALSE(clamped);
  // omega(2, 15, 0.16) = 0.86688395809087651088 (hand value, test_correction_forms.cpp)
  EXPECT_NEAR(K, 0.866883958090876510883 * syamlal_coefficient(m, 0.16, 0.05, 0.5), 1e-13 * K);
  EXPECT_NEAR(K / syamlal_coefficient(m, 0.16, 0.05, 0.5), model.omega({2.0, 15.0, 0.16}), 1e-14);
}

TEST(Corrected, DefaultModelScalesSyamlalByItsOmega) {
  const Mixture m = paper(10.0);
  const double d_sum = m.d_s_m + m.d_b_m;
  // Inside the default's box (the shipped one: Delta* 1..3, r 5..15) and below and above it in Delta*.
  for (double delta : {1e-4, 5.5e-3, 1.2 * d_sum, 2.5 * d_sum, 1.0}) {
    bool clamped = false;
    const double K = corrected_coefficient(default_model(), m, 0.1, 0.2, 0.3, delta, &clamped);
    const double w = default_model().omega({delta / d_sum, 10.0, 0.1});
    EXPECT_NEAR(K, w * syamlal_coefficient(m, 0.1, 0.2, 0.3), 1e-14 * K) << delta;
    EXPECT_EQ(clamped, !default_model().validity().contains({delta / d_sum, 10.0, 0.1})) << delta;
  }
}

TEST(Corrected, ClampsToTheBoxEdgeByDefaultAndSaysSo) {
  const CorrectionModel model = plateau_model();
  const Mixture m = paper(15.0);
  const double d_sum = m.d_s_m + m.d_b_m;
  bool clamped = false;
  const double K_out = corrected_coefficient(model, m, 0.16, 0.05, 0.5, 10.0 * d_sum, &clamped);  // Delta* = 10 > 3
  EXPECT_TRUE(clamped);
  EXPECT_NEAR(K_out / syamlal_coefficient(m, 0.16, 0.05, 0.5), model.omega({3.0, 15.0, 0.16}), 1e-14);
  bool c2 = false;
  EXPECT_EQ(model.omega({10.0, 15.0, 0.16}, &c2), model.omega({3.0, 15.0, 0.16}));
  EXPECT_TRUE(c2);
  // ratio 20 > 15 and alpha_s 0.01 < 0.05 clamp too
  EXPECT_EQ(model.omega({2.0, 20.0, 0.01}, &c2), model.omega({2.0, 15.0, 0.05}));
  EXPECT_TRUE(c2);
}

TEST(Corrected, StrictModeReportsTheCoordinate) {
  CorrectionModel model = plateau_model();
  model.set_policy(ValidityPolicy::strict);
  const Mixture m = paper(15.0);
  try {
    (void)model.omega({2.0, 15.0, 0.3});
    FAIL();
  } catch (const OutOfValidity& e) {
    EXPECT_NE(std::string(e.what()).find("alpha_s = 0.3"), std::string::npos) << e.what();
  }
  // Only the coordinates that are out, each with its interval, in as many digits as tell it from the bound.
  const auto message = [&](const CorrectionPoint& x) {
    try {
      (void)model.omega(x);
    } catch (const OutOfValidity& e) {
      return std::string(e.what());
    }
    return std::string("(no OutOfValidity)");
  };
  const std::string both = message({0.5, 15.0, 0.3});
  EXPECT_NE(both.find(": point outside its validity box: delta_star = 0.5 not in [1, 3]; alpha_s = 0.3 not in "
                      "[0.05, 0.2]"),
            std::string::npos) << both;
  const std::string near = message({2.0, 15.0, 0.2000001});
  EXPECT_NE(near.find("alpha_s = 0.2000001 not in [0.05, 0.2]"), std::string::npos) << near;
  EXPECT_EQ(near.find("ratio"), std::string::npos) << near;
  // the single-cell call says the same
  try {
    (void)corrected_coefficient(model, m, 0.16, 0.05, 0.5, 1e-2 * (m.d_s_m + m.d_b_m));
    ADD_FAILURE() << "no OutOfValidity";
  } catch (const OutOfValidity& e) {
    EXPECT_NE(std::string(e.what()).find("(strict): point outside its validity box: delta_star = 0.01 not in [1, 3]"),
              std::string::npos) << e.what();
    EXPECT_EQ(std::string(e.what()).find("alpha_s"), std::string::npos) << e.what();
  }
  EXPECT_NO_THROW((void)corrected_coefficient(model, m, 0.16, 0.05, 0.5, 2.0 * (m.d_s_m + m.d_b_m)));
  // a cell with K = 0 evaluates no omega, so it is never out of validity
  EXPECT_EQ(corrected_coefficient(model, m, 0.0, 0.05, 0.5, 1e-9), 0.0);
  EXPECT_THROW((void)corrected_coefficient(model, paper(20.0), 0.16, 0.05, 0.5, 4.0 * 5.25e-3), OutOfValidity);
}

TEST(Corrected, ZeroExactlyForEmptyPhaseOrNoSlip) {
  const CorrectionModel model = plateau_model();
  const Mixture m = paper(5.0);
  EXPECT_EQ(corrected_coefficient(model, m, 0.0, 0.1, 0.5, 3e-3), 0.0);
  EXPECT_EQ(corrected_coefficient(model, m, 0.1, 0.0, 0.5, 3e-3), 0.0);
  EXPECT_EQ(corrected_coefficient(model, m, 0.1, 0.1, 0.0, 3e-3), 0.0);
}

TEST(Corrected, RejectsBadInput) {
  const CorrectionModel model = plateau_model();
  const Mixture m = paper(5.0);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW((void)corrected_coefficient(model, m, 0.1, 0.1, 0.5, 0.0), InvalidArgument);
  EXPECT_THROW((void)corrected_coefficient(model, m, 0.1, 0.1, 0.5, -1.0), InvalidArgument);
  EXPECT_THROW((void)corrected_coefficient(model, m, 0.1, 0.1, 0.5, nan), InvalidArgument);
  EXPECT_THROW((void)corrected_coefficient(model, m, nan, 0.1, 0.5, 3e-3), InvalidArgument);
  EXPECT_THROW((void)model.omega({nan, 10.0, 0.1}), InvalidArgument);
  EXPECT_THROW((void)model.omega({2.0, 0.5, 0.1}), InvalidArgument);
  Mixture swapped = m;
  std::swap(swapped.d_s_m, swapped.d_b_m);
  EXPECT_THROW((void)corrected_coefficient(model, swapped, 0.1, 0.1, 0.5, 3e-3), InvalidArgument);
}

TEST(Corrected, BatchedMatchesScalarAndCountsClamps) {
  const CorrectionModel model = plateau_model();
  const Mixture m = paper(10.0);
  const double d_sum = m.d_s_m + m.d_b_m;
  const std::size_t n = 2000;
  std::vector<double> as(n), ab(n), slip(n), delta(n), K(n);
  std::size_t expect_clamped = 0;
  for (std::size_t i = 0; i < n; ++i) {
    as[i] = 0.25 * static_cast<double>(i % 101) / 100.0;           // some below 0.05, some above 0.2
    ab[i] = 0.3 * static_cast<double>((i * 7) % 53) / 53.0;
    slip[i] = 0.2 * static_cast<double>(i % 5);
    delta[i] = d_sum * (0.5 + 4.0 * static_cast<double>(i % 89) / 89.0);  // Delta* in [0.5, 4.5)
    const double D = delta[i] / d_sum;
    const bool active = as[i] > 0 && ab[i] > 0 && slip[i] > 0;
    if (active && (D < 1.0 || D > 3.0 || as[i] < 0.05 || as[i] > 0.2)) ++expect_clamped;
  }
  const std::size_t clamped = corrected_coefficient_n(model, m, n, as.data(), ab.data(), slip.data(), delta.data(), K.data());
  EXPECT_EQ(clamped, expect_clamped);
  EXPECT_GT(clamped, 0u);
  for (std::size_t i = 0; i < n; ++i) {
    const double Ks = corrected_coefficient(model, m, as[i], ab[i], slip[i], delta[i]);
    EXPECT_NEAR(K[i], Ks, 4e-15 * Ks) << i;  // vectorised exp/log vs the scalar tail: a few ulp
    const double ref = syamlal_coefficient(m, as[i], ab[i], slip[i]) *
                       (K[i] == 0.0 ? 0.0 : model.omega({delta[i] / d_sum, 10.0, as[i]}));
    EXPECT_NEAR(K[i], ref, 1e-14 * std::abs(ref) + 1e-300) << i;
  }
  delta[1700] = -1.0;
  try {
    (void)corrected_coefficient_n(model, m, n, as.data(), ab.data(), slip.data(), delta.data(), K.data());
    FAIL();
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("cell 1700"), std::string::npos) << e.what();
  }
}

// The batched path evaluates the built-in forms inside its own fused loop; it must give exactly
// value_n(clamped points) x K_sb, bit for bit, for every form and g0 form.
TEST(Corrected, FusedKernelsAreValueNTimesSyamlalBitForBit) {
  const std::size_t n = 1500;  // three blocks, the last one partial
  std::vector<double> as(n), ab(n), slip(n), delta(n);
  for (std::size_t i = 0; i < n; ++i) {
    as[i] = 0.3 * static_cast<double>((i * 37) % 101) / 100.0;  // includes 0 and values outside the box
    ab[i] = 0.25 * static_cast<double>((i * 11) % 97) / 96.0;
    slip[i] = i % 13 == 0 ? 0.0 : 0.05 * static_cast<double>(i % 17);
    delta[i] = 1e-3 + 2e-5 * static_cast<double>((i * 29) % 1009);
  }
  ValidityBox box;
  box.delta_star = {1.0, 6.0};
  box.ratio = {5.0, 15.0};
  box.alpha_s = {0.01, 0.2};
  const std::array<std::pair<const char*, std::vector<double>>, 4> models{{
      {"constant", {1.3}},
      {"exp_plateau", {1.2, 0.7, 0.8, 0.3, 0.2}},
      {"power_plateau", {1.2, 0.7, 1.5, 0.3, 0.2}},
      {"filtered", {-0.8, 1.1, 0.4, 0.5}},
  }};
  for (const auto& [name, theta] : models) {
    const CorrectionModel model(correction_form(name), theta, box);
    for (RadialDistribution rdf :
         {RadialDistribution::lebowitz, RadialDistribution::mansoori, RadialDistribution::carnahan_starling}) {
      Mixture m = paper(18.0);  // ratio outside the box: clamped to 15
      m.rdf = rdf;
      std::vector<double> K(n), Ksb(n), D(n), A(n), w(n);
      (void)corrected_coefficient_n(model, m, n, as.data(), ab.data(), slip.data(), delta.data(), K.data());
      syamlal_coefficient_n(m, n, as.data(), ab.data(), slip.data(), Ksb.data());
      const double inv_d_sum = 1.0 / (m.d_s_m + m.d_b_m);
      for (std::size_t i = 0; i < n; ++i) {
        D[i] = std::clamp(delta[i] * inv_d_sum, box.delta_star[0], box.delta_star[1]);
        A[i] = std::clamp(as[i], box.alpha_s[0], box.alpha_s[1]);
      }
      model.form().value_n(model.parameters(), 15.0, n, D.data(), A.data(), w.data());
      for (std::size_t i = 0; i < n; ++i) {
        const bool active = as[i] > 0.0 && ab[i] > 0.0 && slip[i] > 0.0;
        const double want = active ? w[i] * Ksb[i] : 0.0;
        ASSERT_EQ(std::memcmp(&K[i], &want, sizeof want), 0)
            << name << " rdf " << static_cast<int>(rdf) << " cell " << i << ": " << K[i] << " vs " << want;
      }
    }
  }
}

// The per-cell fields of the batched call: omega is the factor K was multiplied by (value_n at the clamped
// point, bit for bit; 1 where K = 0), the flags are the clamped active cells the return value counts, and K
// does not change when they are asked for. Every built-in kernel (the built-in models' exp_blend_coupled too).
TEST(Corrected, CellFieldsAreTheFactorAppliedAndTheClampedCells) {
  const std::size_t n = 1300;  // three blocks, the last one partial
  std::vector<double> as(n), ab(n), slip(n), delta(n);
  for (std::size_t i = 0; i < n; ++i) {
    as[i] = 0.3 * static_cast<double>((i * 37) % 101) / 100.0;  // includes 0 and values outside the boxes
    ab[i] = i % 19 == 0 ? 0.0 : 0.25 * static_cast<double>((i * 11) % 97) / 96.0;
    slip[i] = i % 13 == 0 ? 0.0 : 0.05 * static_cast<double>(i % 17);
    delta[i] = 2e-3 + 4e-5 * static_cast<double>((i * 29) % 1009);  // Delta* 0.36..7.6 at r = 10
  }
  ValidityBox box;
  box.delta_star = {1.0, 6.0};
  box.ratio = {5.0, 15.0};
  box.alpha_s = {0.01, 0.2};
  std::vector<CorrectionModel> models{
      CorrectionModel(correction_form("constant"), {1.3}, box),
      CorrectionModel(correction_form("exp_plateau"), {1.2, 0.7, 0.8, 0.3, 0.2}, box),
      CorrectionModel(correction_form("power_plateau"), {1.2, 0.7, 1.5, 0.3, 0.2}, box),
      CorrectionModel(correction_form("filtered"), {-0.8, 1.1, 0.4, 0.5}, box),
      default_model(), built_in_model("dense")};
  for (const double ratio : {10.0, 18.0}) {  // 18: outside every box in r, so every active cell is clamped
    const Mixture m = paper(ratio);
    const double inv_d_sum = 1.0 / (m.d_s_m + m.d_b_m);
    for (const CorrectionModel& model : models) {
      const ValidityBox& b = model.validity();
      const double r_c = std::clamp(ratio, b.ratio[0], b.ratio[1]);
      std::vector<double> K_plain(n), K(n), omega(n, -1.0), D(n), A(n), w(n);
      std::vector<std::uint8_t> clamped(n, 7);
      const std::size_t plain =
          corrected_coefficient_n(model, m, n, as.data(), ab.data(), slip.data(), delta.data(), K_plain.data());
      const std::size_t with = corrected_coefficient_n(model, m, n, as.data(), ab.data(), slip.data(), delta.data(),
                                                       K.data(), CellFields{omega.data(), clamped.data()});
      const std::string what = std::string(model.form().name()) + " r " + std::to_string(ratio);
      EXPECT_EQ(with, plain) << what;
      ASSERT_EQ(std::memcmp(K.data(), K_plain.data(), n * sizeof(double)), 0) << what;
      for (std::size_t i = 0; i < n; ++i) {
        D[i] = std::clamp(delta[i] * inv_d_sum, b.delta_star[0], b.delta_star[1]);
        A[i] = std::clamp(as[i], b.alpha_s[0], b.alpha_s[1]);
      }
      model.form().value_n(model.parameters(), r_c, n, D.data(), A.data(), w.data());
      std::size_t flagged = 0, expect_flagged = 0;
      for (std::size_t i = 0; i < n; ++i) {
        const bool active = as[i] > 0.0 && ab[i] > 0.0 && slip[i] > 0.0;
        const bool moved = D[i] != delta[i] * inv_d_sum || A[i] != as[i] || r_c != ratio;
        const double want = active ? w[i] : 1.0;
        ASSERT_EQ(std::memcmp(&omega[i], &want, sizeof want), 0) << what << " cell " << i << ": " << omega[i]
                                                                 << " vs " << want;
        ASSERT_EQ(clamped[i], active && moved ? 1 : 0) << what << " cell " << i;
        flagged += clamped[i];
        expect_flagged += active && moved ? 1 : 0;
      }
      EXPECT_EQ(flagged, with) << what;
      EXPECT_EQ(flagged, expect_flagged) << what;
      EXPECT_GT(flagged, 0u) << what;
      const auto n_active = static_cast<std::size_t>(std::count_if(K.begin(), K.end(), [](double k) { return k != 0.0; }));
      if (ratio == 18.0) {
        EXPECT_EQ(flagged, n_active) << what;
      } else {
        EXPECT_LT(flagged, n_active) << what;  // some points inside the box: a flag per cell, not a constant
      }
      // Either field alone gives the same values.
      std::vector<double> omega_only(n), K_only(n);
      std::vector<std::uint8_t> clamped_only(n);
      (void)corrected_coefficient_n(model, m, n, as.data(), ab.data(), slip.data(), delta.data(), K_only.data(),
                                    CellFields{omega_only.data(), nullptr});
      EXPECT_EQ(omega_only, omega) << what;
      (void)corrected_coefficient_n(model, m, n, as.data(), ab.data(), slip.data(), delta.data(), K_only.data(),
                                    CellFields{nullptr, clamped_only.data()});
      EXPECT_EQ(clamped_only, clamped) << what;
    }
  }
}

TEST(Corrected, CellFieldsInStrictModeAndOnBadCells) {
  CorrectionModel model = plateau_model();
  const Mixture m = paper(10.0);
  const double d_sum = m.d_s_m + m.d_b_m;
  const std::size_t n = 600;
  std::vector<double> as(n, 0.1), ab(n, 0.1), slip(n, 0.3), delta(n, 2.0 * d_sum), K(n), omega(n);
  std::vector<std::uint8_t> clamped(n);
  const CellFields fields{omega.data(), clamped.data()};
  EXPECT_EQ(corrected_coefficient_n(model, m, n, as.data(), ab.data(), slip.data(), delta.data(), K.data(), fields),
            0u);
  EXPECT_EQ(omega, std::vector<double>(n, model.omega({2.0, 10.0, 0.1})));
  EXPECT_EQ(clamped, std::vector<std::uint8_t>(n, 0));
  as[555] = 0.3;  // above the box's 0.2
  model.set_policy(ValidityPolicy::strict);
  try {
    (void)corrected_coefficient_n(model, m, n, as.data(), ab.data(), slip.data(), delta.data(), K.data(), fields);
    FAIL() << "strict mode let a point outside the box through";
  } catch (const OutOfValidity& e) {
    EXPECT_NE(std::string(e.what()).find("cell 555"), std::string::npos) << e.what();
  }
  model.set_policy(ValidityPolicy::clamp);
  as[555] = -0.3;
  try {
    (void)corrected_coefficient_n(model, m, n, as.data(), ab.data(), slip.data(), delta.data(), K.data(), fields);
    FAIL() << "a negative alpha_s went through";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("cell 555"), std::string::npos) << e.what();
  }
  // n = 0: nothing read or written, null arrays fine.
  EXPECT_EQ(corrected_coefficient_n(model, m, 0, nullptr, nullptr, nullptr, nullptr, nullptr, CellFields{}), 0u);
}

// A form without a built-in kernel goes through its own value_n (here the default, a loop over value()).
class LinearForm final : public CorrectionForm {
 public:
  std::string_view name() const override { return "test_linear"; }
  std::string_view formula() const override { return "omega = t0 + t1 D + t2 alpha_s"; }
  std::span<const std::string_view> parameter_names() const override { return names_; }
  std::span<const double> lower_bounds() const override { return lo_; }
  std::span<const double> upper_bounds() const override { return hi_; }
  std::span<const double> initial_guess() const override { return lo_; }
  double value(std::span<const double> t, const CorrectionPoint& x) const override {
    return t[0] + t[1] * x.delta_star + t[2] * x.alpha_s;
  }
  double value_and_gradient(std::span<const double> t, const CorrectionPoint& x,
                            std::span<double> g) const override {
    g[0] = 1.0;
    g[1] = x.delta_star;
    g[2] = x.alpha_s;
    return value(t, x);
  }

 private:
  static constexpr std::array<std::string_view, 3> names_{"t0", "t1", "t2"};
  static constexpr std::array<double, 3> lo_{0.0, 0.0, 0.0}, hi_{10.0, 10.0, 10.0};
};

TEST(Corrected, FormWithoutBuiltInKernel) {
  const LinearForm form;
  ValidityBox box;
  box.delta_star = {1.0, 3.0};
  box.alpha_s = {0.05, 0.2};
  const CorrectionModel model(form, {0.5, 0.25, 2.0}, box);
  const Mixture m = paper(10.0);
  const double d_sum = m.d_s_m + m.d_b_m;
  const std::size_t n = 700;
  std::vector<double> as(n), ab(n, 0.1), slip(n, 0.3), delta(n), K(n), Ksb(n);
  std::size_t expect_clamped = 0;
  for (std::size_t i = 0; i < n; ++i) {
    as[i] = 0.25 * static_cast<double>(i % 50) / 49.0;
    delta[i] = d_sum * (0.5 + 4.0 * static_cast<double>(i % 31) / 31.0);
    const double D = delta[i] / d_sum;
    if (as[i] > 0.0 && (D < 1.0 || D > 3.0 || as[i] < 0.05 || as[i] > 0.2)) ++expect_clamped;
  }
  EXPECT_EQ(corrected_coefficient_n(model, m, n, as.data(), ab.data(), slip.data(), delta.data(), K.data()),
            expect_clamped);
  syamlal_coefficient_n(m, n, as.data(), ab.data(), slip.data(), Ksb.data());
  for (std::size_t i = 0; i < n; ++i) {
    const double w = model.omega({delta[i] / d_sum, 10.0, as[i]});
    EXPECT_NEAR(K[i], as[i] > 0.0 ? w * Ksb[i] : 0.0, 1e-15 * Ksb[i]) << i;
  }
  // Its per-cell fields: the same K, omega the form's value at the clamped point, the clamped cells flagged.
  std::vector<double> K2(n), omega(n);
  std::vector<std::uint8_t> clamped(n);
  EXPECT_EQ(corrected_coefficient_n(model, m, n, as.data(), ab.data(), slip.data(), delta.data(), K2.data(),
                                    CellFields{omega.data(), clamped.data()}),
            expect_clamped);
  EXPECT_EQ(K2, K);
  for (std::size_t i = 0; i < n; ++i) {
    const double D = delta[i] / d_sum;
    EXPECT_DOUBLE_EQ(omega[i], as[i] > 0.0 ? model.omega({D, 10.0, as[i]}) : 1.0) << i;  // D: delta / d_sum here
    EXPECT_EQ(clamped[i], as[i] > 0.0 && (D < 1.0 || D > 3.0 || as[i] < 0.05 || as[i] > 0.2) ? 1 : 0) << i;
  }
}

// Each block is evaluated into scratch and copied out once valid: a failing block is never written.
TEST(Corrected, FailingBlockLeavesKUntouched) {
  const CorrectionModel model = plateau_model();
  const Mixture m = paper(10.0);
  const std::size_t n = 300;
  std::vector<double> as(n, 0.1), ab(n, 0.1), slip(n, 0.3), delta(n, 6e-3), K(n, -7.0);
  as[123] = -0.1;
  EXPECT_THROW((void)corrected_coefficient_n(model, m, n, as.data(), ab.data(), slip.data(), delta.data(), K.data()),
               InvalidArgument);
  EXPECT_EQ(K, std::vector<double>(n, -7.0));
  as[123] = 0.1;
  delta[200] = std::numeric_limits<double>::infinity();
  EXPECT_THROW((void)corrected_coefficient_n(model, m, n, as.data(), ab.data(), slip.data(), delta.data(), K.data()),
               InvalidArgument);
  EXPECT_EQ(K, std::vector<double>(n, -7.0));
  ab[5] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(syamlal_coefficient_n(m, n, as.data(), ab.data(), slip.data(), K.data()), InvalidArgument);
  EXPECT_EQ(K, std::vector<double>(n, -7.0));
}

TEST(Corrected, ConcurrentCallsAgree) {
  // Thread safety: many threads evaluating the same model give the same bits.
  const CorrectionModel model = plateau_model();
  const Mixture m = paper(10.0);
  const std::size_t n = 4096;
  std::vector<double> as(n, 0.12), ab(n, 0.05), slip(n, 0.4), delta(n);
  for (std::size_t i = 0; i < n; ++i) delta[i] = 5.5e-3 * (1.0 + static_cast<double>(i) / static_cast<double>(n));
  std::vector<double> ref(n);
  (void)corrected_coefficient_n(model, m, n, as.data(), ab.data(), slip.data(), delta.data(), ref.data());
  std::vector<std::vector<double>> out(4, std::vector<double>(n));
  std::vector<std::thread> threads;
  for (std::size_t t = 0; t < out.size(); ++t)
    threads.emplace_back([&, t] {
      for (int rep = 0; rep < 20; ++rep)
        (void)corrected_coefficient_n(model, m, n, as.data(), ab.data(), slip.data(), delta.data(), out[t].data());
    });
  for (auto& th : threads) th.join();
  for (const auto& o : out) EXPECT_EQ(o, ref);
}

}  // namespace
}  // namespace ssdrag
