#include "ssdrag/coverage.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "detail/cell_checks.hpp"
#include "detail/uncovered_cells.hpp"
#include "ssdrag/corrected.hpp"
#include "ssdrag/error.hpp"
#include "ssdrag/syamlal.hpp"

namespace ssdrag {
namespace {

constexpr double kSameDeltaStar = 1e-9;  ///< relative: CV edges that differ only by rounding are one node

[[noreturn]] void reject(const std::string& what) { throw InvalidArgument("coverage: " + what); }

/// "alpha_s_min entry 2 of 3 = 0.2" for index k (from 0) of n: counted from 1 with the list's length, as the
/// model-file messages count entries ("entry 3 of 5").
std::string entry(const char* array, std::size_t k, std::size_t n, double v) {
  std::ostringstream s;
  s.precision(15);
  s << array << " entry " << k + 1 << " of " << n << " = " << v;
  return s.str();
}

}  // namespace

Coverage Coverage::of_points(std::span<const CorrectionPoint> points) {
  if (points.empty()) reject("no points");
  for (std::size_t i = 0; i < points.size(); ++i) {
    const CorrectionPoint& p = points[i];
    if (!std::isfinite(p.delta_star) || !std::isfinite(p.ratio) || !std::isfinite(p.alpha_s)) {
      std::ostringstream msg;
      msg << "point " << i + 1 << " of " << points.size() << " is not finite (delta_star = " << p.delta_star
          << ", ratio = " << p.ratio << ", alpha_s = " << p.alpha_s << ")";
      reject(msg.str());
    }
  }
  std::vector<CorrectionPoint> sorted(points.begin(), points.end());
  std::sort(sorted.begin(), sorted.end(),
            [](const CorrectionPoint& a, const CorrectionPoint& b) { return a.delta_star < b.delta_star; });
  Coverage c;
  std::size_t first = 0;
  for (std::size_t i = 1; i <= sorted.size(); ++i) {
    const bool same = i < sorted.size() && sorted[i].delta_star - sorted[first].delta_star <=
                                               kSameDeltaStar * std::abs(sorted[first].delta_star);
    if (same) continue;
    double sum = 0.0, a_lo = sorted[first].alpha_s, a_hi = a_lo, r_lo = sorted[first].ratio, r_hi = r_lo;
    for (std::size_t k = first; k < i; ++k) {
      sum += sorted[k].delta_star;
      a_lo = std::min(a_lo, sorted[k].alpha_s);
      a_hi = std::max(a_hi, sorted[k].alpha_s);
      r_lo = std::min(r_lo, sorted[k].ratio);
      r_hi = std::max(r_hi, sorted[k].ratio);
    }
    // The node is the group's smallest Delta* when that is what all of them are (no rounding in the mean).
    const double node = sorted[first].delta_star == sorted[i - 1].delta_star
                            ? sorted[first].delta_star
                            : std::clamp(sum / static_cast<double>(i - first), sorted[first].delta_star,
                                         sorted[i - 1].delta_star);  // no rounding outside the group
    c.delta_star.push_back(node);
    c.alpha_s_min.push_back(a_lo);
    c.alpha_s_max.push_back(a_hi);
    c.ratio_min.push_back(r_lo);
    c.ratio_max.push_back(r_hi);
    first = i;
  }
  return c;
}

void Coverage::validate() const {
  const std::size_t n = delta_star.size();
  if (n == 0) reject("delta_star is empty (need at least one node)");
  const std::pair<const char*, const std::vector<double>*> ranges[] = {
      {"alpha_s_min", &alpha_s_min}, {"alpha_s_max", &alpha_s_max}, {"ratio_min", &ratio_min}, {"ratio_max", &ratio_max}};
  for (const auto& [name, v] : ranges) {
    if (v->size() != n) {
      reject(std::string(name) + " has " + std::to_string(v->size()) + " entries, delta_star " + std::to_string(n) +
             " (one per node)");
    }
  }
  for (std::size_t k = 0; k < n; ++k) {
    if (!(delta_star[k] > 0.0 && std::isfinite(delta_star[k])))
      reject(entry("delta_star", k, n, delta_star[k]) + " must be finite and > 0");
    if (k > 0 && !(delta_star[k] > delta_star[k - 1]))
      reject(entry("delta_star", k, n, delta_star[k]) + " must be greater than the node before it (strictly ascending)");
    for (const auto& [name, v] : ranges) {
      if (!std::isfinite((*v)[k])) reject(entry(name, k, n, (*v)[k]) + " is not finite");
    }
    if (!(alpha_s_min[k] <= alpha_s_max[k]))
      reject(entry("alpha_s_min", k, n, alpha_s_min[k]) + " exceeds " + entry("alpha_s_max", k, n, alpha_s_max[k]));
    if (!(ratio_min[k] <= ratio_max[k]))
      reject(entry("ratio_min", k, n, ratio_min[k]) + " exceeds " + entry("ratio_max", k, n, ratio_max[k]));
  }
}

bool Coverage::covers(const CorrectionPoint& x) const {
  const std::size_t n = delta_star.size();
  if (n == 0 || alpha_s_min.size() != n || alpha_s_max.size() != n || ratio_min.size() != n || ratio_max.size() != n)
    return false;  // not a valid coverage (validate() says why)
  auto inside = [&](std::size_t k, double t) {  // the ranges at t of the way from node k to node k + 1
    auto at = [&](const std::vector<double>& v) { return t == 0.0 ? v[k] : v[k] + t * (v[k + 1] - v[k]); };
    // & rather than &&: on a field of cells the outcome is hard to predict, four compares are cheaper
    return (x.alpha_s >= at(alpha_s_min)) & (x.alpha_s <= at(alpha_s_max)) & (x.ratio >= at(ratio_min)) &
           (x.ratio <= at(ratio_max));
  };
  // A Delta* within the nodes' tolerance of a node is that node (the same CV edge computed from other
  // diameters), so every point a coverage was made of is covered -- when two nodes are that close, either's
  // ranges will do.
  const auto near = [&](std::size_t k) { return std::abs(x.delta_star - delta_star[k]) <= kSameDeltaStar * delta_star[k]; };
  std::size_t above = 0;  // the first node > x (std::upper_bound; a branch-free count over the few nodes)
  for (const double d : delta_star) above += d <= x.delta_star ? 1 : 0;
  bool at_node = false;
  for (const std::size_t k : {above, above - 1}) {  // above - 1 wraps to SIZE_MAX when above = 0
    if (k < n && near(k)) {
      if (inside(k, 0.0)) return true;
      at_node = true;
    }
  }
  if (at_node || above == 0 || above == n) return false;  // at a node but outside its ranges, or beyond the nodes
  const std::size_t k = above - 1;
  return inside(k, (x.delta_star - delta_star[k]) / (delta_star[k + 1] - delta_star[k]));
}

namespace {

template <class Flag>
std::size_t uncovered_cells(const CorrectionModel& model, const Mixture& mix, std::size_t n, const double* alpha_s,
                            const double* alpha_b, const double* slip_m_s, const double* delta_m, Flag* covered) {
  validate(mix);
  if (n > 0 && (alpha_s == nullptr || alpha_b == nullptr || slip_m_s == nullptr || delta_m == nullptr)) {
    throw InvalidArgument("uncovered_cells_n: null array pointer with n > 0");
  }
  const double ratio = detail::correction_ratio(mix);
  const double inv_d_sum = 1.0 / (mix.d_s_m + mix.d_b_m);
  std::size_t uncovered = 0;
  for (std::size_t i = 0; i < n; ++i) {
    validate_cell(alpha_s[i], alpha_b[i], slip_m_s[i], i);
    if (!(delta_m[i] > 0.0 && delta_m[i] < 1.0e300)) detail::reject_delta(delta_m[i], i);
    bool ok = true;
    if (alpha_s[i] > 0.0 && alpha_b[i] > 0.0 && slip_m_s[i] > 0.0) {  // omega is used
      const CorrectionPoint x{delta_m[i] * inv_d_sum, ratio, alpha_s[i]};
      ok = model.covers(x);  // x is valid: the cell checks above
    }
    uncovered += ok ? 0 : 1;
    if (covered != nullptr) covered[i] = ok ? 1 : 0;
  }
  return uncovered;
}

}  // namespace

std::size_t uncovered_cells_n(const CorrectionModel& model, const Mixture& mix, std::size_t n, const double* alpha_s,
                              const double* alpha_b, const double* slip_m_s, const double* delta_m,
                              std::uint8_t* covered) {
  return uncovered_cells(model, mix, n, alpha_s, alpha_b, slip_m_s, delta_m, covered);
}

std::size_t detail::uncovered_cells_n(const CorrectionModel& model, const Mixture& mix, std::size_t n,
                                      const double* alpha_s, const double* alpha_b, const double* slip_m_s,
                                      const double* delta_m, int* covered) {
  return uncovered_cells(model, mix, n, alpha_s, alpha_b, slip_m_s, delta_m, covered);
}

}  // namespace ssdrag
