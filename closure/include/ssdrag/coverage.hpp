#pragma once
/// \file coverage.hpp
/// \brief Where inside its validity box a correction model had data: a point it covers is an interpolation of
/// the DEM points it was fitted to, a point it does not cover an extrapolation (the validity box is only the
/// points' bounding box, and the points do not fill it: a small averaging volume around a big particle holds
/// less of the small phase, so <alpha_s> rises with Delta*; data/models/README.md).
///
/// The description, chosen to be read and checked by eye in a model file:
/// at each node Delta*_k (the distinct Delta* of the points, ascending) the range of alpha_s and of r the
/// points there span; between two nodes both ranges are interpolated linearly in Delta*. A point
/// (Delta*, r, alpha_s) is covered when Delta* lies within the nodes and alpha_s and r lie in the
/// (interpolated) ranges, bounds included; a Delta* within 1e-9 (relative) of a node counts as that node.
/// Nothing else is widened: a point is covered when the data bracket it this way. What it cannot say: at a
/// node the alpha_s range is the union over the node's ratios (for the reference campaign the per-ratio ranges
/// nearly coincide; a campaign whose ratios see different alpha_s would be over-claimed), an r between two
/// fitted ratios counts as covered (leave-one-ratio-out cross-validation tells how well that works), and a gap
/// inside a range is invisible.
#include <cstddef>
#include <span>
#include <vector>

#include "ssdrag/correction_point.hpp"

namespace ssdrag {

struct Coverage {
  std::vector<double> delta_star;   ///< nodes, strictly ascending, >= 1 entry
  std::vector<double> alpha_s_min;  ///< per node: smallest and largest alpha_s of its points
  std::vector<double> alpha_s_max;
  std::vector<double> ratio_min;    ///< per node: smallest and largest r of its points
  std::vector<double> ratio_max;

  /// The coverage of a set of points: Delta* equal within 1e-9 (relative) form one node, at their mean
  /// (CV edges of 1.5 (d_s + d_b) come out as 1.5 or 1.5000000000000002 depending on the diameters).
  /// Throws InvalidArgument when `points` is empty or holds a non-finite coordinate.
  [[nodiscard]] static Coverage of_points(std::span<const CorrectionPoint> points);

  /// Throws InvalidArgument naming the array and entry unless: all five arrays have the same length >= 1,
  /// the nodes are finite, > 0 and strictly ascending, and each range is finite with min <= max.
  void validate() const;

  /// Whether x is covered (see the file comment). x must be finite; the coverage valid (validate(): false
  /// for arrays of different lengths, unspecified for unsorted nodes).
  [[nodiscard]] bool covers(const CorrectionPoint& x) const;
};

}  // namespace ssdrag
