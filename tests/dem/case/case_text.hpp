#pragma once
/// \file case_text.hpp
/// \brief Case-file texts and a scratch directory for the DEM I/O tests.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace ssdrag::dem::test {

/// The example of issue 3 (every key of the contract) with a small stream so that it builds in milliseconds.
inline std::string example_case() {
  return R"([materials.glass]            # any number of named materials
density = 2500.0             # kg/m^3
youngs_modulus = 1.0e9       # Pa
poisson_ratio = 0.2

[contact]                    # every pair
restitution = 0.95
friction = 0.15

[big]                        # the fixed big particle
material = "glass"
diameter = 2.5e-3
position = [0.0, 0.0, 0.0]

[stream]
material = "glass"
diameter = 5.0e-4
width = 3.0e-3
height = 2.0e-3
solid_fraction = 0.16
velocity = [0.0, 0.0, -0.5]
gap = 2.5e-4
seed = 1

[[particles]]                # explicit particles
material = "glass"
diameter = 1.0e-3
position = [0.0, 0.0, -3.0e-3]
velocity = [0.0, 0.0, 1.0]
angular_velocity = [0.0, 0.0, 0.0]
fixed = false

[time]
step = 2.5e-7
end = 1.0e-3

[averaging]
window = 2.5e-4
edges = [1.0, 1.25, 1.5, 2.0, 2.5, 3.0]   # CV edges in units of d_s + d_b

[output]
force_every = 1              # steps per force sample
snapshot_times = [0.0, 5.0e-4, 1.0e-3]
)";
}

/// `text` with the first occurrence of `from` replaced by `to` (fails the test if absent).
inline std::string replace(std::string text, const std::string& from, const std::string& to) {
  const auto pos = text.find(from);
  EXPECT_NE(pos, std::string::npos) << "test bug: '" << from << "' not in the case text";
  if (pos != std::string::npos) text.replace(pos, from.size(), to);
  return text;
}

/// A fresh directory under the system's temporary directory, removed at the end of the test.
class ScratchDir {
 public:
  ScratchDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string name = std::string("ssdrag-dem-") + info->test_suite_name() + "-" + info->name() + "-" +
                       std::to_string(::getpid());
    for (char& c : name) {
      if (c == '/') c = '_';
    }
    path_ = std::filesystem::temp_directory_path() / name;
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~ScratchDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  [[nodiscard]] std::string file(const std::string& name) const { return (path_ / name).string(); }
  [[nodiscard]] std::string write(const std::string& name, const std::string& text) const {
    std::ofstream(file(name)) << text;
    return file(name);
  }
  [[nodiscard]] const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

inline std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace ssdrag::dem::test
