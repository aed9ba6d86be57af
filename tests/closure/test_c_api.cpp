// The C API gives bit-identical results to the C++ API and maps every failure to a status and a message.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "hand_made_coverage.hpp"
#include "ssdrag/ssdrag.h"
#include "ssdrag/ssdrag.hpp"

namespace {

ssdrag_mixture c_mixture() {
  ssdrag_mixture m{};
  m.d_s = 5e-4;
  m.d_b = 5e-3;
  m.rho_s = 2500;
  m.rho_b = 900;
  m.restitution = 0.9;
  m.friction = 0.2;
  return m;
}

ssdrag::Mixture cpp_mixture(int rdf = 0) {
  ssdrag::Mixture m;
  m.d_s_m = 5e-4;
  m.d_b_m = 5e-3;
  m.rho_s_kg_m3 = 2500;
  m.rho_b_kg_m3 = 900;
  m.restitution = 0.9;
  m.friction = 0.2;
  m.rdf = static_cast<ssdrag::RadialDistribution>(rdf);
  return m;
}

const char* kModel = R"([model]
form = "power_plateau"
parameters = [1.1, 0.6, 1.3, 0.25, 0.15]
[validity]
delta_star = [1.0, 4.0]
ratio = [5.0, 15.0]
alpha_s = [0.02, 0.3]
[provenance]
campaign = "c-api test"
software_version = "0.1.0"
residual = 0.9
)";

/// A model file named after the running test (ctest -j runs the tests as parallel processes).
struct TempModelFile {
  std::filesystem::path path;
  explicit TempModelFile(const std::string& text) {
    static int count = 0;
    const std::string test = ::testing::UnitTest::GetInstance()->current_test_info()->name();
    path = std::filesystem::temp_directory_path() /
           ("ssdrag_c_api_" + test + "_" + std::to_string(count++) + ".toml");
    std::ofstream(path) << text;
  }
  ~TempModelFile() { std::filesystem::remove(path); }
};

TEST(CApi, IdenticalToCpp) {
  TempModelFile file(kModel);
  ssdrag_model* model = nullptr;
  ASSERT_EQ(ssdrag_model_load(file.path.c_str(), &model), SSDRAG_OK) << ssdrag_last_error();
  const ssdrag::CorrectionModel cpp_model = ssdrag::load_model(file.path);
  for (int rdf : {SSDRAG_RDF_LEBOWITZ, SSDRAG_RDF_MANSOORI, SSDRAG_RDF_CARNAHAN_STARLING}) {
    ssdrag_mixture cm = c_mixture();
    cm.rdf = rdf;
    const ssdrag::Mixture m = cpp_mixture(rdf);
    for (double as : {0.0, 0.03, 0.1, 0.25}) {
      for (double ab : {0.0, 0.05, 0.3}) {
        double g = 0, K = 0, Kc = 0;
        ASSERT_EQ(ssdrag_g0(&cm, as, ab, &g), SSDRAG_OK);
        EXPECT_EQ(g, ssdrag::g0(m, as, ab));
        ASSERT_EQ(ssdrag_syamlal(&cm, as, ab, 0.4, &K), SSDRAG_OK);
        EXPECT_EQ(K, ssdrag::syamlal_coefficient(m, as, ab, 0.4));
        ASSERT_EQ(ssdrag_corrected(model, &cm, as, ab, 0.4, 0.011, &Kc), SSDRAG_OK);
        EXPECT_EQ(Kc, ssdrag::corrected_coefficient(cpp_model, m, as, ab, 0.4, 0.011));
      }
    }
  }
  double w = 0;
  int clamped = -1;
  ASSERT_EQ(ssdrag_omega_ex(model, 2.0, 10.0, 0.5, &w, &clamped), SSDRAG_OK);
  EXPECT_EQ(w, cpp_model.omega({2.0, 10.0, 0.5}));
  EXPECT_EQ(clamped, 1);
  ASSERT_EQ(ssdrag_omega(model, 2.0, 10.0, 0.1, &w), SSDRAG_OK);
  EXPECT_EQ(w, cpp_model.omega({2.0, 10.0, 0.1}));
  {  // the scalar corrected coefficient tells a clamp too
    const ssdrag_mixture cm = c_mixture();
    const ssdrag::Mixture m = cpp_mixture(SSDRAG_RDF_LEBOWITZ);
    for (double delta : {0.011, 0.5}) {
      double Kc = 0;
      bool want = true;
      ASSERT_EQ(ssdrag_corrected_ex(model, &cm, 0.1, 0.05, 0.4, delta, &Kc, &clamped), SSDRAG_OK);
      EXPECT_EQ(Kc, ssdrag::corrected_coefficient(cpp_model, m, 0.1, 0.05, 0.4, delta, &want));
      EXPECT_EQ(clamped, want ? 1 : 0) << delta;
      EXPECT_EQ(ssdrag_corrected_ex(model, &cm, 0.1, 0.05, 0.4, delta, &Kc, nullptr), SSDRAG_OK);
    }
    ASSERT_EQ(ssdrag_corrected_ex(model, &cm, 0.1, 0.05, 0.4, 0.5, &w, &clamped), SSDRAG_OK);
    EXPECT_EQ(clamped, 1);  // Delta* = 0.5 / 0.0055 = 91: above the box
  }

  const std::size_t n = 1000;
  std::vector<double> as(n), ab(n), slip(n), delta(n), K(n), Kref(n);
  for (std::size_t i = 0; i < n; ++i) {
    as[i] = 0.35 * static_cast<double>(i % 50) / 50.0;
    ab[i] = 0.2 * static_cast<double>(i % 7) / 7.0;
    slip[i] = 0.1 * static_cast<double>(i % 3);
    delta[i] = 5.5e-3 * (0.8 + 0.005 * static_cast<double>(i));
  }
  const ssdrag_mixture cm = c_mixture();
  std::size_t c_clamped = 0;
  ASSERT_EQ(ssdrag_corrected_n_ex(model, &cm, n, as.data(), ab.data(), slip.data(), delta.data(), K.data(), &c_clamped),
            SSDRAG_OK);
  EXPECT_EQ(c_clamped, ssdrag::corrected_coefficient_n(cpp_model, cpp_mixture(), n, as.data(), ab.data(), slip.data(),
                                                       delta.data(), Kref.data()));
  EXPECT_EQ(K, Kref);
  // The per-cell fields: the C++ call's, the flags as int; K the same; NULL fields allowed.
  std::vector<double> omega(n, -1.0), omega_ref(n);
  std::vector<int> flags(n, 7);
  std::vector<std::uint8_t> clamped_ref(n);
  std::size_t n_fields = 0;
  ASSERT_EQ(ssdrag_corrected_n_fields(model, &cm, n, as.data(), ab.data(), slip.data(), delta.data(), K.data(),
                                      omega.data(), flags.data(), &n_fields),
            SSDRAG_OK);
  EXPECT_EQ(n_fields, c_clamped);
  EXPECT_EQ(K, Kref);
  (void)ssdrag::corrected_coefficient_n(cpp_model, cpp_mixture(), n, as.data(), ab.data(), slip.data(), delta.data(),
                                        Kref.data(), ssdrag::CellFields{omega_ref.data(), clamped_ref.data()});
  EXPECT_EQ(omega, omega_ref);
  EXPECT_EQ(std::vector<int>(clamped_ref.begin(), clamped_ref.end()), flags);
  EXPECT_EQ(static_cast<std::size_t>(std::count(flags.begin(), flags.end(), 1)), c_clamped);
  EXPECT_GT(c_clamped, 0u);
  ASSERT_EQ(ssdrag_corrected_n_fields(model, &cm, n, as.data(), ab.data(), slip.data(), delta.data(), K.data(),
                                      nullptr, nullptr, nullptr),
            SSDRAG_OK);
  EXPECT_EQ(K, Kref);
  as[321] = -1.0;
  EXPECT_EQ(ssdrag_corrected_n_fields(model, &cm, n, as.data(), ab.data(), slip.data(), delta.data(), K.data(),
                                      omega.data(), flags.data(), &n_fields),
            SSDRAG_ERR_INVALID_ARGUMENT);
  EXPECT_NE(std::string(ssdrag_last_error()).find("cell 321"), std::string::npos) << ssdrag_last_error();
  as[321] = 0.1;
  ASSERT_EQ(ssdrag_syamlal_n(&cm, n, as.data(), ab.data(), slip.data(), K.data()), SSDRAG_OK);
  ssdrag::syamlal_coefficient_n(cpp_mixture(), n, as.data(), ab.data(), slip.data(), Kref.data());
  EXPECT_EQ(K, Kref);
  ssdrag_model_free(model);
}

TEST(CApi, ZeroInitialisedMixturePlusSixNumbersIsValid) {
  ssdrag_mixture m{};
  m.d_s = 5e-4;
  m.d_b = 2.5e-3;
  m.rho_s = m.rho_b = 2500;
  m.restitution = 0.95;
  m.friction = 0.15;
  double K = 0;
  ASSERT_EQ(ssdrag_syamlal(&m, 0.16, 0.05, 0.5, &K), SSDRAG_OK);
  EXPECT_NEAR(K, 1.81864446388702176469e+4, 1e-13 * K);  // hand value (test_syamlal.cpp)
}

TEST(CApi, ErrorsAreStatusCodesWithMessages) {
  const ssdrag_mixture m = c_mixture();
  double out = 42.0;
  EXPECT_EQ(ssdrag_syamlal(&m, 0.6, 0.5, 0.1, &out), SSDRAG_ERR_INVALID_ARGUMENT);
  EXPECT_NE(std::string(ssdrag_last_error()).find("alpha_s + alpha_b"), std::string::npos);
  EXPECT_EQ(out, 42.0);  // not written on failure
  EXPECT_EQ(ssdrag_syamlal(&m, std::nan(""), 0.1, 0.1, &out), SSDRAG_ERR_INVALID_ARGUMENT);
  EXPECT_EQ(ssdrag_syamlal(nullptr, 0.1, 0.1, 0.1, &out), SSDRAG_ERR_INVALID_ARGUMENT);
  EXPECT_EQ(ssdrag_syamlal(&m, 0.1, 0.1, 0.1, nullptr), SSDRAG_ERR_INVALID_ARGUMENT);
  ssdrag_mixture bad = m;
  bad.restitution = 1.5;
  EXPECT_EQ(ssdrag_syamlal(&bad, 0.1, 0.1, 0.1, &out), SSDRAG_ERR_INVALID_ARGUMENT);
  EXPECT_NE(std::string(ssdrag_last_error()).find("restitution"), std::string::npos);
  bad = m;
  bad.rdf = 9;
  EXPECT_EQ(ssdrag_syamlal(&bad, 0.1, 0.1, 0.1, &out), SSDRAG_ERR_INVALID_ARGUMENT);

  ssdrag_model* model = nullptr;
  EXPECT_EQ(ssdrag_model_load("/no/such/model.toml", &model), SSDRAG_ERR_MODEL_FILE);
  EXPECT_NE(std::string(ssdrag_last_error()).find("/no/such/model.toml"), std::string::npos);
  EXPECT_EQ(model, nullptr);
  TempModelFile unknown(std::string(kModel).replace(std::string(kModel).find("power_plateau"), 13, "power_plate"));
  EXPECT_EQ(ssdrag_model_load(unknown.path.c_str(), &model), SSDRAG_ERR_MODEL_FILE);
  EXPECT_NE(std::string(ssdrag_last_error()).find("model.form"), std::string::npos);

  TempModelFile file(kModel);
  ASSERT_EQ(ssdrag_model_load(file.path.c_str(), &model), SSDRAG_OK);
  EXPECT_EQ(ssdrag_model_set_policy(model, 7), SSDRAG_ERR_INVALID_ARGUMENT);
  ASSERT_EQ(ssdrag_model_set_policy(model, SSDRAG_POLICY_STRICT), SSDRAG_OK);
  EXPECT_EQ(ssdrag_omega(model, 9.0, 10.0, 0.1, &out), SSDRAG_ERR_OUT_OF_VALIDITY);
  EXPECT_NE(std::string(ssdrag_last_error()).find("delta_star = 9"), std::string::npos) << ssdrag_last_error();
  EXPECT_EQ(ssdrag_corrected(model, &m, 0.1, 0.1, 0.5, 1.0, &out), SSDRAG_ERR_OUT_OF_VALIDITY);
  double box[6];
  ASSERT_EQ(ssdrag_model_validity(model, box), SSDRAG_OK);
  EXPECT_EQ(box[1], 4.0);
  EXPECT_EQ(box[4], 0.02);
  const char* name = nullptr;
  ASSERT_EQ(ssdrag_model_form(model, &name), SSDRAG_OK);
  EXPECT_STREQ(name, "power_plateau");
  ssdrag_model_free(model);
  ssdrag_model_free(nullptr);  // like free(NULL)

  for (int s = 0; s <= 6; ++s) EXPECT_GT(std::string(ssdrag_strerror(s)).size(), 0u);
  EXPECT_STREQ(ssdrag_version(), ssdrag::version_string);
}

TEST(CApi, LastErrorIsPerThread) {
  const ssdrag_mixture m = c_mixture();
  double out = 0;
  ASSERT_EQ(ssdrag_syamlal(&m, -1.0, 0.1, 0.1, &out), SSDRAG_ERR_INVALID_ARGUMENT);
  std::string other;
  std::thread([&] {
    ssdrag_mixture mm = m;
    double o = 0;
    (void)ssdrag_syamlal(&mm, 0.1, 0.1, 0.1, &o);
    other = ssdrag_last_error();
  }).join();
  EXPECT_EQ(other, "");
  EXPECT_NE(std::string(ssdrag_last_error()).find("alpha_s"), std::string::npos);
}

// errno-like: only a failure sets the message; later successful calls leave it for the caller to read.
TEST(CApi, LastErrorSurvivesSuccessfulCalls) {
  const ssdrag_mixture m = c_mixture();
  double out = 0;
  ASSERT_EQ(ssdrag_syamlal(&m, -0.25, 0.1, 0.1, &out), SSDRAG_ERR_INVALID_ARGUMENT);
  const std::string failure = ssdrag_last_error();
  EXPECT_EQ(failure, "alpha_s = -0.25 is out of range; allowed: [0, 1)");
  ASSERT_EQ(ssdrag_syamlal(&m, 0.1, 0.1, 0.1, &out), SSDRAG_OK);
  ssdrag_model* model = nullptr;
  ASSERT_EQ(ssdrag_model_default(&model), SSDRAG_OK);
  ASSERT_EQ(ssdrag_omega(model, 2.0, 10.0, 0.1, &out), SSDRAG_OK);
  ssdrag_model_free(model);
  EXPECT_EQ(std::string(ssdrag_last_error()), failure);
  // the next failure replaces it
  ASSERT_EQ(ssdrag_g0(&m, 0.1, 0.95, &out), SSDRAG_ERR_INVALID_ARGUMENT);
  EXPECT_EQ(std::string(ssdrag_last_error()),
            "alpha_s + alpha_b = 1.05 leaves no void; allowed: alpha_s + alpha_b < 1");
}

// A single-point call has no cell index to report: its messages name the input only; batched ones the cell.
TEST(CApi, ScalarCallsNameNoCell) {
  const ssdrag_mixture m = c_mixture();
  ssdrag_model* model = nullptr;
  ASSERT_EQ(ssdrag_model_default(&model), SSDRAG_OK);
  double out = 0;
  EXPECT_EQ(ssdrag_syamlal(&m, -0.1, 0.05, 0.5, &out), SSDRAG_ERR_INVALID_ARGUMENT);
  EXPECT_STREQ(ssdrag_last_error(), "alpha_s = -0.1 is out of range; allowed: [0, 1)");
  EXPECT_EQ(ssdrag_g0(&m, 0.1, -0.2, &out), SSDRAG_ERR_INVALID_ARGUMENT);
  EXPECT_STREQ(ssdrag_last_error(), "alpha_b = -0.2 is out of range; allowed: [0, 1)");
  EXPECT_EQ(ssdrag_corrected(model, &m, 0.1, 0.05, -0.5, 3e-3, &out), SSDRAG_ERR_INVALID_ARGUMENT);
  EXPECT_STREQ(ssdrag_last_error(), "slip |u_b - u_s| = -0.5 m/s is out of range; allowed: finite, >= 0");
  EXPECT_EQ(ssdrag_corrected(model, &m, 0.1, 0.05, 0.5, 0.0, &out), SSDRAG_ERR_INVALID_ARGUMENT);
  EXPECT_STREQ(ssdrag_last_error(), "delta = 0 m is out of range; allowed: finite, > 0");
  ASSERT_EQ(ssdrag_model_set_policy(model, SSDRAG_POLICY_STRICT), SSDRAG_OK);
  EXPECT_EQ(ssdrag_corrected(model, &m, 0.1, 0.05, 0.5, 1.0, &out), SSDRAG_ERR_OUT_OF_VALIDITY);
  const std::string strict = ssdrag_last_error();
  EXPECT_EQ(strict.rfind("correction model '", 0), 0u) << strict;
  // only the coordinate that is out, with the box's interval for it
  const char* form = nullptr;
  ASSERT_EQ(ssdrag_model_form(model, &form), SSDRAG_OK);
  EXPECT_EQ(strict, "correction model '" + std::string(form) +
                        "' (strict): point outside its validity box: delta_star = 181.818 not in [1, 3]");
  // the batched call still names the cell (0 here)
  const double as = -0.1, ab = 0.05, slip = 0.5, delta = 3e-3;
  EXPECT_EQ(ssdrag_corrected_n(model, &m, 1, &as, &ab, &slip, &delta, &out), SSDRAG_ERR_INVALID_ARGUMENT);
  EXPECT_STREQ(ssdrag_last_error(), "cell 0: alpha_s = -0.1 is out of range; allowed: [0, 1)");
  ssdrag_model_free(model);
  EXPECT_EQ(out, 0.0);  // never written
}

TEST(CApi, DefaultModelHandle) {
  ssdrag_model* model = nullptr;
  ASSERT_EQ(ssdrag_model_default(&model), SSDRAG_OK);
  double w = 0;
  ASSERT_EQ(ssdrag_omega(model, 2.0, 10.0, 0.1, &w), SSDRAG_OK);
  EXPECT_EQ(w, ssdrag::default_model().omega({2.0, 10.0, 0.1}));  // the same model as the C++ default
  ssdrag_model_free(model);
}

// Built-in models by name: the C++ ones; an unknown name is SSDRAG_ERR_UNKNOWN_NAME naming the valid ones
// and leaves the handle untouched.
TEST(CApi, BuiltInModelsByName) {
  for (const char* name : {"default", "dense"}) {
    ssdrag_model* model = nullptr;
    ASSERT_EQ(ssdrag_model_builtin(name, &model), SSDRAG_OK) << ssdrag_last_error();
    double w = 0;
    ASSERT_EQ(ssdrag_omega(model, 2.0, 10.0, 0.4, &w), SSDRAG_OK);
    EXPECT_EQ(w, ssdrag::built_in_model(name).omega({2.0, 10.0, 0.4})) << name;
    ssdrag_model_free(model);
  }
  ssdrag_model* untouched = reinterpret_cast<ssdrag_model*>(0x1);
  EXPECT_EQ(ssdrag_model_builtin("sand", &untouched), SSDRAG_ERR_UNKNOWN_NAME);
  EXPECT_STREQ(ssdrag_last_error(), "no built-in model 'sand' (built in: default, dense)");
  EXPECT_EQ(untouched, reinterpret_cast<ssdrag_model*>(0x1));
  EXPECT_EQ(ssdrag_model_builtin(nullptr, &untouched), SSDRAG_ERR_INVALID_ARGUMENT);
}

/// kModel with the hand-made coverage (nodes Delta* = 1, 2, 4: hand_made_coverage.hpp).
std::string model_with_coverage() { return ssdrag::test::with_hand_made_coverage(kModel); }

struct ModelHandle {
  ssdrag_model* p = nullptr;
  ModelHandle() = default;
  ModelHandle(const ModelHandle&) = delete;
  ModelHandle& operator=(const ModelHandle&) = delete;
  ~ModelHandle() { ssdrag_model_free(p); }
};

/// ssdrag_omega_covered equals CorrectionModel::covers over a grid inside, on the edges of and outside the
/// box and the coverage; returns how many grid points were covered.
std::size_t expect_omega_covered_matches(const ssdrag_model* model, const ssdrag::CorrectionModel& cpp) {
  std::size_t n_covered = 0, n_points = 0;
  for (double d : {0.5, 1.0, 1.25, 1.5, 2.0, 2.5, 3.0, 3.0000000000000004, 3.5, 4.0, 4.5}) {
    for (double r : {4.0, 5.0, 6.5, 8.0, 10.0, 12.0, 13.5, 15.0, 16.0}) {
      for (double a : {0.0, 0.02, 0.03, 0.04, 0.05, 0.1, 0.15, 0.17722445320096428, 0.2, 0.25, 0.3, 0.35}) {
        int covered = -1;
        EXPECT_EQ(ssdrag_omega_covered(model, d, r, a, &covered), SSDRAG_OK) << ssdrag_last_error();
        EXPECT_EQ(covered, cpp.covers({d, r, a}) ? 1 : 0) << d << " " << r << " " << a;
        n_covered += covered == 1 ? 1 : 0;
        ++n_points;
      }
    }
  }
  EXPECT_GT(n_covered, 0u);
  EXPECT_LT(n_covered, n_points);
  return n_covered;
}

/// Cells over Delta* (via delta), alpha_s and some alpha_b or slip 0 (K = 0); n > the C API's block of 256.
struct Cells {
  std::vector<double> as, ab, slip, delta;
  explicit Cells(std::size_t n) : as(n), ab(n), slip(n), delta(n) {
    const double d_sum = 5e-4 + 5e-3;
    for (std::size_t i = 0; i < n; ++i) {
      as[i] = 0.35 * static_cast<double>(i % 36) / 36.0;
      ab[i] = i % 11 == 5 ? 0.0 : 0.1;
      slip[i] = i % 13 == 7 ? 0.0 : 0.5;
      delta[i] = d_sum * (0.5 + 4.5 * static_cast<double>(i % 37) / 36.0);  // Delta* in [0.5, 5]
    }
  }
};

/// ssdrag_covered_n equals uncovered_cells_n cell by cell and with an independent per-cell reference
/// (CorrectionModel::covers at the cell's point, K = 0 cells covered); NULL outputs work.
void expect_covered_n_matches(const ssdrag_model* model, const ssdrag::CorrectionModel& cpp) {
  const ssdrag_mixture cm = c_mixture();
  const ssdrag::Mixture m = cpp_mixture();
  const std::size_t n = 1000;
  const Cells c(n);
  std::vector<int> covered(n, -1);
  std::vector<std::uint8_t> ref(n, 7);
  std::size_t n_uncovered = 12345;
  ASSERT_EQ(ssdrag_covered_n(model, &cm, n, c.as.data(), c.ab.data(), c.slip.data(), c.delta.data(), covered.data(),
                             &n_uncovered),
            SSDRAG_OK)
      << ssdrag_last_error();
  const std::size_t ref_uncovered =
      ssdrag::uncovered_cells_n(cpp, m, n, c.as.data(), c.ab.data(), c.slip.data(), c.delta.data(), ref.data());
  EXPECT_EQ(n_uncovered, ref_uncovered);
  std::size_t zeros = 0, k0 = 0;
  for (std::size_t i = 0; i < n; ++i) {
    EXPECT_EQ(covered[i], static_cast<int>(ref[i])) << i;
    const bool active = c.as[i] > 0.0 && c.ab[i] > 0.0 && c.slip[i] > 0.0;
    const ssdrag::CorrectionPoint x{c.delta[i] * (1.0 / (m.d_s_m + m.d_b_m)), m.ratio(), c.as[i]};
    EXPECT_EQ(covered[i], !active || cpp.covers(x) ? 1 : 0) << i;
    zeros += covered[i] == 0 ? 1 : 0;
    k0 += active ? 0 : 1;
    if (c.slip[i] == 0.0) {
      EXPECT_EQ(covered[i], 1) << i;  // K = 0: counted as covered
    }
  }
  EXPECT_EQ(n_uncovered, zeros);
  EXPECT_GT(zeros, 0u);
  EXPECT_LT(zeros, n - k0);
  std::vector<int> covered2(n, -1);
  ASSERT_EQ(ssdrag_covered_n(model, &cm, n, c.as.data(), c.ab.data(), c.slip.data(), c.delta.data(), covered2.data(),
                             nullptr),
            SSDRAG_OK);
  EXPECT_EQ(covered2, covered);
  n_uncovered = 12345;
  ASSERT_EQ(ssdrag_covered_n(model, &cm, n, c.as.data(), c.ab.data(), c.slip.data(), c.delta.data(), nullptr,
                             &n_uncovered),
            SSDRAG_OK);
  EXPECT_EQ(n_uncovered, zeros);
  ASSERT_EQ(ssdrag_covered_n(model, &cm, n, c.as.data(), c.ab.data(), c.slip.data(), c.delta.data(), nullptr, nullptr),
            SSDRAG_OK);
  // n = 0 (arrays may be NULL), and n = 1 at a few cells
  n_uncovered = 12345;
  ASSERT_EQ(ssdrag_covered_n(model, &cm, 0, nullptr, nullptr, nullptr, nullptr, nullptr, &n_uncovered), SSDRAG_OK);
  EXPECT_EQ(n_uncovered, 0u);
  for (std::size_t i : {std::size_t{0}, std::size_t{1}, std::size_t{255}, std::size_t{256}, std::size_t{999}}) {
    int one = -1;
    ASSERT_EQ(ssdrag_covered_n(model, &cm, 1, &c.as[i], &c.ab[i], &c.slip[i], &c.delta[i], &one, &n_uncovered),
              SSDRAG_OK);
    EXPECT_EQ(one, covered[i]) << i;
    EXPECT_EQ(n_uncovered, one == 0 ? 1u : 0u) << i;
  }
}

TEST(CApi, CoverageOfAModelWithOne) {
  TempModelFile file(model_with_coverage());
  ModelHandle model;
  ASSERT_EQ(ssdrag_model_load(file.path.c_str(), &model.p), SSDRAG_OK) << ssdrag_last_error();
  const ssdrag::CorrectionModel cpp = ssdrag::load_model(file.path);
  ASSERT_TRUE(cpp.coverage().has_value());
  int has = -1;
  ASSERT_EQ(ssdrag_model_has_coverage(model.p, &has), SSDRAG_OK);
  EXPECT_EQ(has, 1);
  // hand values: (Delta*, r, alpha_s) inside the coverage, on its edges, in the box but outside it, outside the box
  struct Case {
    double d, r, a;
    int covered;
  };
  const Case cases[] = {
      {1.5, 10.0, 0.1, 1},   // alpha_s in [0.04, 0.15] halfway between the first two nodes
      {1.5, 10.0, 0.16, 0},  // above 0.15: in the box, not covered
      {1.0, 10.0, 0.03, 1},  // the first node's lower alpha_s bound
      {1.0, 10.0, 0.02, 0},  // the box's lower alpha_s bound, below the coverage
      {2.0, 15.0, 0.2, 1},   // a node's corner
      {2.0, 10.0, 0.2000000000000001, 0},
      {3.0, 13.0, 0.1, 1},   // r in [6.5, 13.5] halfway between the last two nodes
      {3.0, 14.0, 0.1, 0},
      {4.0, 12.0, 0.25, 1},  // the last node's corner
      {4.0, 12.5, 0.25, 0},
      {4.5, 10.0, 0.1, 0},   // outside the box
      {0.9, 10.0, 0.05, 0},
  };
  for (const Case& k : cases) {
    int covered = -1;
    ASSERT_EQ(ssdrag_omega_covered(model.p, k.d, k.r, k.a, &covered), SSDRAG_OK) << ssdrag_last_error();
    EXPECT_EQ(covered, k.covered) << k.d << " " << k.r << " " << k.a;
    EXPECT_EQ(cpp.covers({k.d, k.r, k.a}), k.covered == 1);
  }
  expect_omega_covered_matches(model.p, cpp);
  expect_covered_n_matches(model.p, cpp);
  // the validity policy does not apply: strict mode still answers outside the box
  ASSERT_EQ(ssdrag_model_set_policy(model.p, SSDRAG_POLICY_STRICT), SSDRAG_OK);
  int covered = -1;
  EXPECT_EQ(ssdrag_omega_covered(model.p, 9.0, 10.0, 0.1, &covered), SSDRAG_OK) << ssdrag_last_error();
  EXPECT_EQ(covered, 0);
  expect_covered_n_matches(model.p, cpp);
}

TEST(CApi, CoverageNodesAreTheModelFilesAndTheSizeCanBeAskedFirst) {
  TempModelFile file(model_with_coverage());
  ModelHandle model;
  ASSERT_EQ(ssdrag_model_load(file.path.c_str(), &model.p), SSDRAG_OK) << ssdrag_last_error();
  std::size_t n = 99;
  ASSERT_EQ(ssdrag_model_coverage(model.p, 0, &n, nullptr, nullptr, nullptr, nullptr, nullptr), SSDRAG_OK);
  ASSERT_EQ(n, 3u);  // the hand-made coverage's nodes 1, 2, 4
  std::vector<double> d(n), amin(n), amax(n), rmin(n), rmax(n);
  ASSERT_EQ(ssdrag_model_coverage(model.p, n, &n, d.data(), amin.data(), amax.data(), rmin.data(), rmax.data()),
            SSDRAG_OK);
  EXPECT_EQ(d, (std::vector<double>{1.0, 2.0, 4.0}));
  EXPECT_EQ(amin, (std::vector<double>{0.03, 0.05, 0.08}));
  EXPECT_EQ(amax, (std::vector<double>{0.10, 0.20, 0.25}));
  EXPECT_EQ(rmin, (std::vector<double>{5.0, 5.0, 8.0}));
  EXPECT_EQ(rmax, (std::vector<double>{15.0, 15.0, 12.0}));
  // Too small, some arrays missing, no count: errors that say what is wrong; nothing written.
  std::size_t m = 77;
  EXPECT_EQ(ssdrag_model_coverage(model.p, 2, &m, d.data(), amin.data(), amax.data(), rmin.data(), rmax.data()),
            SSDRAG_ERR_INVALID_ARGUMENT);
  EXPECT_NE(std::string(ssdrag_last_error()).find("capacity = 2 entries, the coverage has 3 nodes"), std::string::npos)
      << ssdrag_last_error();
  EXPECT_EQ(m, 77u);
  EXPECT_EQ(ssdrag_model_coverage(model.p, 3, &m, d.data(), nullptr, amax.data(), rmin.data(), rmax.data()),
            SSDRAG_ERR_INVALID_ARGUMENT);
  EXPECT_NE(std::string(ssdrag_last_error()).find("all five arrays or none"), std::string::npos) << ssdrag_last_error();
  EXPECT_EQ(ssdrag_model_coverage(model.p, 3, nullptr, d.data(), amin.data(), amax.data(), rmin.data(), rmax.data()),
            SSDRAG_ERR_INVALID_ARGUMENT);
  // A model without a coverage has none; the built-in one has the C++ model's.
  TempModelFile plain(kModel);
  ModelHandle without;
  ASSERT_EQ(ssdrag_model_load(plain.path.c_str(), &without.p), SSDRAG_OK) << ssdrag_last_error();
  ASSERT_EQ(ssdrag_model_coverage(without.p, 0, &n, nullptr, nullptr, nullptr, nullptr, nullptr), SSDRAG_OK);
  EXPECT_EQ(n, 0u);
  ModelHandle builtin;
  ASSERT_EQ(ssdrag_model_default(&builtin.p), SSDRAG_OK);
  ASSERT_EQ(ssdrag_model_coverage(builtin.p, 0, &n, nullptr, nullptr, nullptr, nullptr, nullptr), SSDRAG_OK);
  const auto& cpp = ssdrag::default_model().coverage();
  ASSERT_EQ(n, cpp ? cpp->delta_star.size() : 0u);
  d.resize(n), amin.resize(n), amax.resize(n), rmin.resize(n), rmax.resize(n);
  if (n > 0) {
    ASSERT_EQ(ssdrag_model_coverage(builtin.p, n, &n, d.data(), amin.data(), amax.data(), rmin.data(), rmax.data()),
              SSDRAG_OK);
    EXPECT_EQ(d, cpp->delta_star);
    EXPECT_EQ(amax, cpp->alpha_s_max);
    EXPECT_EQ(rmax, cpp->ratio_max);
  }
}

TEST(CApi, CoverageOfAModelWithoutOneIsItsBox) {
  TempModelFile file(kModel);
  ModelHandle model;
  ASSERT_EQ(ssdrag_model_load(file.path.c_str(), &model.p), SSDRAG_OK) << ssdrag_last_error();
  const ssdrag::CorrectionModel cpp = ssdrag::load_model(file.path);
  int has = -1;
  ASSERT_EQ(ssdrag_model_has_coverage(model.p, &has), SSDRAG_OK);
  EXPECT_EQ(has, 0);
  const double box[6] = {1.0, 4.0, 5.0, 15.0, 0.02, 0.3};
  for (double d : {0.9, 1.0, 2.5, 4.0, 4.1}) {
    for (double r : {4.9, 5.0, 10.0, 15.0, 15.1}) {
      for (double a : {0.01, 0.02, 0.1, 0.3, 0.31}) {
        int covered = -1;
        ASSERT_EQ(ssdrag_omega_covered(model.p, d, r, a, &covered), SSDRAG_OK);
        const bool in_box = d >= box[0] && d <= box[1] && r >= box[2] && r <= box[3] && a >= box[4] && a <= box[5];
        EXPECT_EQ(covered, in_box ? 1 : 0) << d << " " << r << " " << a;
      }
    }
  }
  expect_omega_covered_matches(model.p, cpp);
  expect_covered_n_matches(model.p, cpp);
}

TEST(CApi, CoverageOfTheDefaultModel) {
  ModelHandle model;
  ASSERT_EQ(ssdrag_model_default(&model.p), SSDRAG_OK);
  const ssdrag::CorrectionModel& cpp = ssdrag::default_model();
  int has = -1;
  ASSERT_EQ(ssdrag_model_has_coverage(model.p, &has), SSDRAG_OK);
  // Whether the built-in model file has a [coverage] table (the shipped default has: a fit writes one).
  EXPECT_EQ(has, ssdrag::default_model_text().find("\n[coverage]") != std::string_view::npos ? 1 : 0);
  EXPECT_EQ(has, cpp.coverage().has_value() ? 1 : 0);
  expect_omega_covered_matches(model.p, cpp);
  expect_covered_n_matches(model.p, cpp);
}

TEST(CApi, CoverageErrors) {
  TempModelFile file(model_with_coverage());
  ModelHandle model;
  ASSERT_EQ(ssdrag_model_load(file.path.c_str(), &model.p), SSDRAG_OK) << ssdrag_last_error();
  const ssdrag_mixture cm = c_mixture();
  int has = -1, covered = -1;
  EXPECT_EQ(ssdrag_model_has_coverage(nullptr, &has), SSDRAG_ERR_INVALID_ARGUMENT);
  EXPECT_NE(std::string(ssdrag_last_error()).find("null pointer: model"), std::string::npos) << ssdrag_last_error();
  EXPECT_EQ(ssdrag_model_has_coverage(model.p, nullptr), SSDRAG_ERR_INVALID_ARGUMENT);
  EXPECT_EQ(has, -1);
  EXPECT_EQ(ssdrag_omega_covered(nullptr, 2.0, 10.0, 0.1, &covered), SSDRAG_ERR_INVALID_ARGUMENT);
  EXPECT_NE(std::string(ssdrag_last_error()).find("null pointer: model"), std::string::npos) << ssdrag_last_error();
  EXPECT_EQ(ssdrag_omega_covered(model.p, 2.0, 10.0, 0.1, nullptr), SSDRAG_ERR_INVALID_ARGUMENT);
  EXPECT_EQ(ssdrag_omega_covered(model.p, std::nan(""), 10.0, 0.1, &covered), SSDRAG_ERR_INVALID_ARGUMENT);
  EXPECT_NE(std::string(ssdrag_last_error()).find("delta_star"), std::string::npos) << ssdrag_last_error();
  EXPECT_EQ(ssdrag_omega_covered(model.p, 2.0, 0.5, 0.1, &covered), SSDRAG_ERR_INVALID_ARGUMENT);  // r < 1
  EXPECT_EQ(ssdrag_omega_covered(model.p, 2.0, 10.0, -0.1, &covered), SSDRAG_ERR_INVALID_ARGUMENT);
  EXPECT_EQ(covered, -1);  // not written on failure

  const std::size_t n = 1000;
  Cells c(n);
  std::vector<int> flags(n, -1);
  std::size_t n_uncovered = 12345;
  // a bad cell in the first block and one beyond it: the message names the caller's index
  for (std::size_t bad : {std::size_t{3}, std::size_t{700}}) {
    Cells b = c;
    b.as[bad] = -0.1;
    for (int* out : {flags.data(), static_cast<int*>(nullptr)}) {
      EXPECT_EQ(ssdrag_covered_n(model.p, &cm, n, b.as.data(), b.ab.data(), b.slip.data(), b.delta.data(), out,
                                 &n_uncovered),
                SSDRAG_ERR_INVALID_ARGUMENT);
      const std::string msg = ssdrag_last_error();
      EXPECT_NE(msg.find("cell " + std::to_string(bad) + ": alpha_s = -0.1"), std::string::npos) << msg;
      EXPECT_EQ(n_uncovered, 12345u);  // not written on failure
    }
  }
  c.delta[300] = 0.0;
  EXPECT_EQ(ssdrag_covered_n(model.p, &cm, n, c.as.data(), c.ab.data(), c.slip.data(), c.delta.data(), flags.data(),
                             &n_uncovered),
            SSDRAG_ERR_INVALID_ARGUMENT);
  EXPECT_NE(std::string(ssdrag_last_error()).find("cell 300: delta"), std::string::npos) << ssdrag_last_error();
  c.delta[300] = 1e-2;
  EXPECT_EQ(ssdrag_covered_n(nullptr, &cm, n, c.as.data(), c.ab.data(), c.slip.data(), c.delta.data(), flags.data(),
                             &n_uncovered),
            SSDRAG_ERR_INVALID_ARGUMENT);
  EXPECT_NE(std::string(ssdrag_last_error()).find("null pointer: model"), std::string::npos) << ssdrag_last_error();
  EXPECT_EQ(ssdrag_covered_n(model.p, nullptr, n, c.as.data(), c.ab.data(), c.slip.data(), c.delta.data(),
                             flags.data(), &n_uncovered),
            SSDRAG_ERR_INVALID_ARGUMENT);
  EXPECT_EQ(ssdrag_covered_n(model.p, &cm, n, nullptr, c.ab.data(), c.slip.data(), c.delta.data(), flags.data(),
                             &n_uncovered),
            SSDRAG_ERR_INVALID_ARGUMENT);
  EXPECT_NE(std::string(ssdrag_last_error()).find("null array pointer"), std::string::npos) << ssdrag_last_error();
  ssdrag_mixture swapped = cm;  // d_b < d_s: no correction point, even for n = 0
  std::swap(swapped.d_s, swapped.d_b);
  EXPECT_EQ(ssdrag_covered_n(model.p, &swapped, 0, nullptr, nullptr, nullptr, nullptr, nullptr, &n_uncovered),
            SSDRAG_ERR_INVALID_ARGUMENT);
  EXPECT_NE(std::string(ssdrag_last_error()).find("d_b / d_s"), std::string::npos) << ssdrag_last_error();
  EXPECT_EQ(n_uncovered, 12345u);
}

}  // namespace
