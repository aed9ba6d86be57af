#pragma once
// A hand-made [coverage] table for model-file texts in tests: nodes Delta* = 1, 2, 4 with the alpha_s and r
// ranges below. Shared by the C API tests and the Fortran driver's test (the driver knows which of its points
// this table covers).
#include <string>

namespace ssdrag::test {

inline constexpr const char* kHandMadeCoverage = R"([coverage]
delta_star = [1.0, 2.0, 4.0]
alpha_s_min = [0.03, 0.05, 0.08]
alpha_s_max = [0.10, 0.20, 0.25]
ratio_min = [5.0, 5.0, 8.0]
ratio_max = [15.0, 15.0, 12.0]
)";

/// A model-file text with kHandMadeCoverage before its [provenance] table.
inline std::string with_hand_made_coverage(std::string model_text) {
  return model_text.insert(model_text.find("[provenance]"), std::string(kHandMadeCoverage) + "\n");
}

}  // namespace ssdrag::test
