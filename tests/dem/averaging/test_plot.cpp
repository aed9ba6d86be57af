// tools/plot_run.py draws its figures from a synthetic run file (skipped when Debian's /usr/bin/python3 lacks
// h5py or matplotlib).
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "synthetic_file.hpp"

namespace fs = std::filesystem;

TEST(PlotRun, DrawsThePaperFiguresFromASyntheticRun) {
  const char* src = std::getenv("SSDRAG_SOURCE_DIR");
  if (src == nullptr) GTEST_SKIP() << "SSDRAG_SOURCE_DIR is not set (run through ctest)";
  const std::string python = "/usr/bin/python3";
  if (!fs::exists(python) ||
      std::system((python + " -c 'import h5py, matplotlib' > /dev/null 2>&1").c_str()) != 0) {
    GTEST_SKIP() << python << " has no h5py or matplotlib";
  }
  const fs::path dir = fs::temp_directory_path() / ("ssdrag-avg-plot-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string run = (dir / "run.h5").string();
  synthetic::write_run_file(run);
  const std::string cmd = python + " " + std::string(src) + "/tools/plot_run.py " + run + " -o " +
                          (dir / "figs").string() + " --dt 5e-4,1e-3,2e-3 > " + (dir / "log").string() + " 2>&1";
  EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
  for (const char* name : {"fig3_force", "fig4_transfer", "fig5_omega", "fig6_steady_omega", "fig9_alpha_s"}) {
    for (const char* ext : {".png", ".svg"}) {
      const fs::path p = dir / "figs" / (std::string(name) + ext);
      EXPECT_TRUE(fs::exists(p)) << p;
      if (fs::exists(p)) {
        EXPECT_GT(fs::file_size(p), 1000u) << p;
      }
    }
  }
  std::error_code ec;
  fs::remove_all(dir, ec);
}
