// The C API gives bit-identical results to the C++ API and maps every failure to a status and a message.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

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

struct TempModelFile {
  std::filesystem::path path = std::filesystem::temp_directory_path() / "ssdrag_c_api_model.toml";
  explicit TempModelFile(const std::string& text) { std::ofstream(path) << text; }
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

TEST(CApi, DefaultModelHandle) {
  ssdrag_model* model = nullptr;
  ASSERT_EQ(ssdrag_model_default(&model), SSDRAG_OK);
  double w = 0;
  ASSERT_EQ(ssdrag_omega(model, 2.0, 10.0, 0.1, &w), SSDRAG_OK);
  EXPECT_EQ(w, ssdrag::default_model().omega({2.0, 10.0, 0.1}));  // the same model as the C++ default
  ssdrag_model_free(model);
}

}  // namespace
