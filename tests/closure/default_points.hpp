#pragma once
// The DEM points the built-in default model was fitted to (data/models/<model>_points.csv, written with the
// model by the main job): shared by the closure's tests of the default model and the calibration's refit test.
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "ssdrag/correction.hpp"

namespace ssdrag::test {

struct ReferencePoint {
  std::string run;        ///< run file of the campaign
  CorrectionPoint x;      ///< Delta*, r, <alpha_s>
  double omega = 0.0;     ///< steady-period mean omega measured by the DEM
  double sem = 0.0;       ///< its standard error as fitted
};

/// In a test of the shipped default model: skip when another model was built in (-DSSDRAG_DEFAULT_MODEL_FILE);
/// its own fit report is where that one is judged.
#define SSDRAG_SKIP_UNLESS_SHIPPED_DEFAULT()                                                                \
  if (!SSDRAG_DEFAULT_MODEL_IS_SHIPPED)                                                                     \
  GTEST_SKIP() << "another default model is built in (SSDRAG_DEFAULT_MODEL_FILE): these tests are of the shipped one"

/// Reads the CSV (comment lines start with '#'; header run,edge,ratio,delta_star,alpha_s,omega,sem,windows).
inline std::vector<ReferencePoint> read_reference_points(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open the default model's points");
  std::vector<ReferencePoint> points;
  std::string line;
  bool header = true;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (header) {
      if (line != "run,edge,ratio,delta_star,alpha_s,omega,sem,windows") {
        throw std::runtime_error(path + ": unexpected header '" + line + "'");
      }
      header = false;
      continue;
    }
    std::istringstream row(line);
    std::vector<std::string> cell;
    for (std::string c; std::getline(row, c, ',');) cell.push_back(c);
    if (cell.size() != 8) throw std::runtime_error(path + ": row '" + line + "' has not 8 columns");
    ReferencePoint p;
    p.run = cell[0];
    p.x = {std::stod(cell[3]), std::stod(cell[2]), std::stod(cell[4])};
    p.omega = std::stod(cell[5]);
    p.sem = std::stod(cell[6]);
    points.push_back(p);
  }
  return points;
}

}  // namespace ssdrag::test
