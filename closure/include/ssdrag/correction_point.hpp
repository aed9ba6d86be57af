#pragma once
/// \file correction_point.hpp
/// \brief Where the correction factor omega is evaluated: (Delta*, r, alpha_s).

namespace ssdrag {

/// One evaluation point of a correction form.
struct CorrectionPoint {
  double delta_star;  ///< Delta / (d_s + d_b) [-], > 0
  double ratio;       ///< r = d_b / d_s [-], >= 1
  double alpha_s;     ///< small-phase volume fraction in the cell [-], in [0, 1)
};

}  // namespace ssdrag
