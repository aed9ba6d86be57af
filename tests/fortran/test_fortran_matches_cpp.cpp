// Runs the Fortran driver and checks each of its results bit for bit against the C++ API.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include "ssdrag/ssdrag.hpp"

namespace {

const char* kModel = R"([model]
form = "power_plateau"
parameters = [1.1, 0.6, 1.3, 0.25, 0.15]
[validity]
delta_star = [1.0, 4.0]
ratio = [5.0, 15.0]
alpha_s = [0.02, 0.3]
[provenance]
campaign = "fortran test"
software_version = "0.1.0"
residual = 0.9
)";

std::map<std::string, std::string> run_driver(const std::string& model_path) {
  const std::string cmd = std::string(SSDRAG_FORTRAN_DRIVER) + " " + model_path;
  FILE* pipe = popen(cmd.c_str(), "r");
  EXPECT_NE(pipe, nullptr);
  std::map<std::string, std::string> out;
  char line[1024];
  while (pipe != nullptr && fgets(line, sizeof line, pipe) != nullptr) {
    std::istringstream ss(line);
    std::string key, rest;
    ss >> key;
    std::getline(ss >> std::ws, rest);
    out[key] = rest;
  }
  EXPECT_EQ(pipe != nullptr ? pclose(pipe) : -1, 0);
  return out;
}

double num(const std::map<std::string, std::string>& m, const std::string& key) {
  const auto it = m.find(key);
  EXPECT_NE(it, m.end()) << key;
  return it == m.end() ? -1.0 : std::stod(it->second);
}

TEST(Fortran, ResultsIdenticalToCpp) {
  const std::filesystem::path path = std::filesystem::temp_directory_path() / "ssdrag_fortran_model.toml";
  std::ofstream(path) << kModel;
  const auto out = run_driver(path.string());
  ssdrag::Mixture mix;
  mix.d_s_m = 5e-4;
  mix.d_b_m = 5e-3;
  mix.rho_s_kg_m3 = 2500;
  mix.rho_b_kg_m3 = 900;
  mix.restitution = 0.9;
  mix.friction = 0.2;
  for (int rdf = 0; rdf < 3; ++rdf) {
    ssdrag::Mixture m = mix;
    m.rdf = static_cast<ssdrag::RadialDistribution>(rdf);
    EXPECT_EQ(num(out, "g0_" + std::to_string(rdf)), ssdrag::g0(m, 0.16, 0.05));
    EXPECT_EQ(num(out, "K_" + std::to_string(rdf)), ssdrag::syamlal_coefficient(m, 0.16, 0.05, 0.5));
  }
  const ssdrag::CorrectionModel model = ssdrag::load_model(path);
  EXPECT_EQ(num(out, "load_status"), 0);
  EXPECT_EQ(num(out, "omega"), model.omega({2.0, 10.0, 0.5}));
  EXPECT_EQ(out.at("omega_clamped"), "T");
  EXPECT_EQ(num(out, "corrected"), ssdrag::corrected_coefficient(model, mix, 0.16, 0.05, 0.5, 0.011));
  const double as[5] = {0.0, 0.05, 0.1, 0.2, 0.01}, ab[5] = {0.1, 0.1, 0.05, 0.2, 0.3};
  const double slip[5] = {0.5, 0.5, 0.2, 0.0, 1.0}, delta[5] = {5.5e-3, 1.1e-2, 2.0e-2, 5.5e-3, 2.0e-3};
  double K[5], Ks[5];
  const std::size_t clamped = ssdrag::corrected_coefficient_n(model, mix, 5, as, ab, slip, delta, K);
  ssdrag::syamlal_coefficient_n(mix, 5, as, ab, slip, Ks);
  for (int i = 0; i < 5; ++i) {
    EXPECT_EQ(num(out, "corrected_n_" + std::to_string(i)), K[i]) << i;
    EXPECT_EQ(num(out, "syamlal_n_" + std::to_string(i)), Ks[i]) << i;
  }
  EXPECT_EQ(num(out, "n_clamped"), static_cast<double>(clamped));
  EXPECT_EQ(num(out, "error_status"), 1);  // SSDRAG_ERR_INVALID_ARGUMENT
  EXPECT_NE(out.at("error_message").find("alpha_s + alpha_b"), std::string::npos);
  EXPECT_EQ(num(out, "strict_status"), 2);  // SSDRAG_ERR_OUT_OF_VALIDITY
  EXPECT_EQ(num(out, "missing_file_status"), 3);
  EXPECT_EQ(num(out, "default_omega"), ssdrag::default_model().omega({2.0, 10.0, 0.1}));
  EXPECT_EQ(out.at("version"), ssdrag::version_string);
  std::filesystem::remove(path);
}

}  // namespace
