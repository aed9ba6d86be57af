#pragma once
// Shared helpers of the calibration tests.
#include <filesystem>
#include <string>

#include "calibrate/synthetic.hpp"

namespace ssdrag::calibrate::test {

/// A fresh directory under the working directory, named after the test.
inline std::filesystem::path scratch(const std::string& name) {
  const std::filesystem::path p = std::filesystem::current_path() / "calibrate_test_tmp" / name;
  std::filesystem::remove_all(p);
  std::filesystem::create_directories(p);
  return p;
}

/// The filtered form's truth used across the tests: h_0, lambda, a_ratio, b_alpha.
inline SyntheticSpec filtered_spec(std::uint64_t seed) {
  SyntheticSpec s;
  s.form = "filtered";
  s.theta = {-0.5, 1.5, 0.8, 0.5};
  s.seed = seed;
  s.exact_sem = true;
  s.relative_noise = 0.05;
  s.phi = 0.3;
  s.replicates = 2;
  return s;
}

}  // namespace ssdrag::calibrate::test
