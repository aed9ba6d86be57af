// Runs the Fortran driver and checks each of its results bit for bit against the C++ API.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include "hand_made_coverage.hpp"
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

std::map<std::string, std::string> run_driver(const std::string& model_path, const std::string& cov_model_path) {
  const std::string cmd = std::string(SSDRAG_FORTRAN_DRIVER) + " " + model_path + " " + cov_model_path;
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
  const std::filesystem::path cov_path =
      std::filesystem::temp_directory_path() / "ssdrag_fortran_model_coverage.toml";
  std::ofstream(path) << kModel;
  {
    // the driver knows which of its points the hand-made coverage (nodes Delta* = 1, 2, 4) covers
    std::ofstream(cov_path) << ssdrag::test::with_hand_made_coverage(kModel);
  }
  const auto out = run_driver(path.string(), cov_path.string());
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
  // ssdrag_model_form, ssdrag_model_validity: the C++ model's
  EXPECT_EQ(out.at("model_form"), model.form().name());
  {
    std::istringstream box(out.at("validity"));
    double v[6] = {-1, -1, -1, -1, -1, -1};
    for (double& x : v) box >> x;
    const ssdrag::ValidityBox& b = model.validity();
    const double want[6] = {b.delta_star[0], b.delta_star[1], b.ratio[0], b.ratio[1], b.alpha_s[0], b.alpha_s[1]};
    for (int i = 0; i < 6; ++i) EXPECT_EQ(v[i], want[i]) << i;
    EXPECT_EQ(want[1], 4.0);
    EXPECT_EQ(want[4], 0.02);
  }
  EXPECT_EQ(out.at("model_form_error"), "1 null pointer: model");
  EXPECT_EQ(out.at("validity_error"), "1 null pointer: model");
  EXPECT_EQ(num(out, "omega"), model.omega({2.0, 10.0, 0.5}));
  EXPECT_EQ(out.at("omega_clamped"), "T");
  EXPECT_EQ(num(out, "corrected"), ssdrag::corrected_coefficient(model, mix, 0.16, 0.05, 0.5, 0.011));
  bool scalar_clamped = false;
  EXPECT_EQ(num(out, "corrected_clamped"),
            ssdrag::corrected_coefficient(model, mix, 0.16, 0.05, 0.5, 0.1, &scalar_clamped));
  EXPECT_TRUE(scalar_clamped);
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
  // the per-cell fields: the same K, the C++ call's omega and clamp flags
  double K_fields[5], omega[5];
  std::uint8_t flags[5];
  EXPECT_EQ(ssdrag::corrected_coefficient_n(model, mix, 5, as, ab, slip, delta, K_fields,
                                            ssdrag::CellFields{omega, flags}),
            clamped);
  for (int i = 0; i < 5; ++i) {
    EXPECT_EQ(num(out, "fields_K_" + std::to_string(i)), K[i]) << i;
    EXPECT_EQ(num(out, "fields_omega_" + std::to_string(i)), omega[i]) << i;
    EXPECT_EQ(out.at("fields_clamped_" + std::to_string(i)), flags[i] ? "T" : "F") << i;
  }
  EXPECT_EQ(out.at("size_mismatch_clamped"),
            "1 ssdrag_corrected_n: arrays of different sizes: size(alpha_s) = 5, size(clamped) = 4; all must have the "
            "size of alpha_s");
  EXPECT_EQ(out.at("size_mismatch_omega"),
            "1 ssdrag_corrected_n: arrays of different sizes: size(alpha_s) = 5, size(omega) = 3; all must have the "
            "size of alpha_s");
  EXPECT_EQ(num(out, "error_status"), 1);  // SSDRAG_ERR_INVALID_ARGUMENT
  EXPECT_NE(out.at("error_message").find("alpha_s + alpha_b"), std::string::npos);
  // the module's size checks: status 1 and a message naming the arrays and their sizes
  EXPECT_EQ(out.at("size_mismatch_corrected_n"),
            "1 ssdrag_corrected_n: arrays of different sizes: size(alpha_s) = 5, size(alpha_b) = 3, size(slip) = 5, "
            "size(delta) = 5, size(K) = 5; all must have the size of alpha_s");
  EXPECT_EQ(out.at("size_mismatch_syamlal_n"),
            "1 ssdrag_syamlal_n: arrays of different sizes: size(alpha_s) = 5, size(alpha_b) = 5, size(slip) = 5, "
            "size(K) = 4; all must have the size of alpha_s");
  EXPECT_EQ(num(out, "strict_status"), 2);  // SSDRAG_ERR_OUT_OF_VALIDITY
  EXPECT_EQ(num(out, "missing_file_status"), 3);
  EXPECT_EQ(num(out, "default_omega"), ssdrag::default_model().omega({2.0, 10.0, 0.1}));
  EXPECT_EQ(num(out, "dense_omega"), ssdrag::built_in_model("dense").omega({2.0, 10.0, 0.4}));
  EXPECT_EQ(out.at("builtin_unknown"), "4 no built-in model 'sand' (built in: default, dense)");
  EXPECT_EQ(out.at("version"), ssdrag::version_string);

  // coverage: a model without one covers its box, whatever the policy
  auto flag = [&](const std::string& key) {
    const auto it = out.find(key);
    EXPECT_NE(it, out.end()) << key;
    return it != out.end() && it->second == "T";
  };
  EXPECT_EQ(out.count("MISMATCH"), 0u) << out.at("MISMATCH");
  EXPECT_FALSE(flag("nocov_has"));
  EXPECT_EQ(flag("nocov_in_box"), model.covers({2.0, 10.0, 0.1}));
  EXPECT_EQ(out.at("nocov_out_of_box"), "0 F");
  const ssdrag::CorrectionModel& dm = ssdrag::default_model();
  EXPECT_EQ(flag("default_has_coverage"), dm.coverage().has_value());
  EXPECT_EQ(flag("default_covered_1"), dm.covers({1.0, 5.0, 0.1}));
  EXPECT_EQ(flag("default_covered_2"), dm.covers({2.0, 10.0, 0.3}));
  EXPECT_EQ(flag("default_covered_3"), dm.covers({2.0, 10.0, 0.1}));
  const ssdrag::CorrectionModel cov = ssdrag::load_model(cov_path);
  EXPECT_TRUE(flag("cov_has"));
  ASSERT_TRUE(cov.coverage().has_value());
  EXPECT_EQ(num(out, "cov_nodes"), static_cast<double>(cov.coverage()->delta_star.size()));
  EXPECT_EQ(num(out, "cov_node_last"), cov.coverage()->delta_star.back());
  EXPECT_EQ(num(out, "cov_rmin_last"), cov.coverage()->ratio_min.back());
  const ssdrag::CorrectionPoint pts[6] = {{1.5, 10.0, 0.1}, {1.5, 10.0, 0.16}, {2.0, 15.0, 0.2},
                                          {3.0, 14.0, 0.1}, {4.0, 12.0, 0.25}, {4.5, 10.0, 0.1}};
  std::size_t n_pts_covered = 0;
  for (int i = 0; i < 6; ++i) {
    EXPECT_EQ(flag("cov_point_" + std::to_string(i)), cov.covers(pts[i])) << i;
    n_pts_covered += cov.covers(pts[i]) ? 1 : 0;
  }
  EXPECT_EQ(n_pts_covered, 3u);
  const double cas[8] = {0.1, 0.16, 0.1, 0.05, 0.16, 0.1, 0.0, 0.2}, cab[8] = {0.1, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1};
  const double cslip[8] = {0.5, 0.5, 0.5, 0.5, 0.0, 0.5, 0.5, 0.5};
  double cdelta[8];
  const double dstar[8] = {1.5, 1.5, 3.0, 3.0, 3.0, 5.0, 3.0, 3.5};
  for (int i = 0; i < 8; ++i) cdelta[i] = 5.5e-3 * dstar[i];
  std::uint8_t ref[8];
  const std::size_t uncovered = ssdrag::uncovered_cells_n(cov, mix, 8, cas, cab, cslip, cdelta, ref);
  for (int i = 0; i < 8; ++i) EXPECT_EQ(flag("covered_n_" + std::to_string(i)), ref[i] == 1) << i;
  EXPECT_EQ(num(out, "n_uncovered"), static_cast<double>(uncovered));
  EXPECT_EQ(num(out, "n_uncovered_only"), static_cast<double>(uncovered));
  EXPECT_EQ(uncovered, 3u);
  EXPECT_EQ(num(out, "covered_n_error_status"), 1);  // SSDRAG_ERR_INVALID_ARGUMENT
  EXPECT_NE(out.at("covered_n_error_message").find("cell 3: alpha_s = -0.1"), std::string::npos);
  EXPECT_EQ(out.at("size_mismatch_covered_n"),
            "1 ssdrag_covered_n: arrays of different sizes: size(alpha_s) = 3, size(alpha_b) = 8, size(slip) = 8, "
            "size(delta) = 8; all must have the size of alpha_s");
  EXPECT_EQ(out.at("size_mismatch_covered"),
            "1 ssdrag_covered_n: arrays of different sizes: size(alpha_s) = 8, size(covered) = 7; all must have the "
            "size of alpha_s");
  std::filesystem::remove(path);
  std::filesystem::remove(cov_path);
}

// Without ierr a failure stops the program with the library's message; the module's size check too.
TEST(Fortran, SizeMismatchWithoutIerrStopsWithTheMessage) {
  const std::string cmd = std::string(SSDRAG_FORTRAN_DRIVER) + " --size-mismatch-without-ierr 2>&1";
  FILE* pipe = popen(cmd.c_str(), "r");
  ASSERT_NE(pipe, nullptr);
  std::string output;
  char line[1024];
  while (fgets(line, sizeof line, pipe) != nullptr) output += line;
  EXPECT_NE(pclose(pipe), 0) << output;
  EXPECT_NE(output.find("ssdrag: ssdrag_corrected_n: arrays of different sizes: size(alpha_s) = 5, size(alpha_b) = 2, "
                        "size(slip) = 5, size(delta) = 5, size(K) = 5; all must have the size of alpha_s"),
            std::string::npos)
      << output;
  EXPECT_EQ(output.find("not stopped"), std::string::npos) << output;
}

}  // namespace
