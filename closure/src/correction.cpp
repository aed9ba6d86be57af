#include "ssdrag/correction.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "ssdrag/error.hpp"

namespace ssdrag {

void CorrectionForm::value_n(std::span<const double> theta, double ratio, std::size_t n, const double* delta_star,
                             const double* alpha_s, double* omega) const {
  for (std::size_t i = 0; i < n; ++i) omega[i] = value(theta, {delta_star[i], ratio, alpha_s[i]});
}

bool ValidityBox::contains(const CorrectionPoint& x) const {
  return x.delta_star >= delta_star[0] && x.delta_star <= delta_star[1] && x.ratio >= ratio[0] &&
         x.ratio <= ratio[1] && x.alpha_s >= alpha_s[0] && x.alpha_s <= alpha_s[1];
}

CorrectionPoint ValidityBox::clamp(const CorrectionPoint& x, bool* clamped) const {
  const CorrectionPoint c{std::clamp(x.delta_star, delta_star[0], delta_star[1]),
                          std::clamp(x.ratio, ratio[0], ratio[1]), std::clamp(x.alpha_s, alpha_s[0], alpha_s[1])};
  if (clamped != nullptr) {
    *clamped = c.delta_star != x.delta_star || c.ratio != x.ratio || c.alpha_s != x.alpha_s;
  }
  return c;
}

namespace {

std::string with_digits(double v, int digits) {
  std::ostringstream os;
  os.precision(digits);
  os << v;
  return os.str();
}

}  // namespace

std::string ValidityBox::outside(const CorrectionPoint& x) const {
  std::string out;
  const auto one = [&](const char* name, double v, const std::array<double, 2>& iv) {
    if (v >= iv[0] && v <= iv[1]) return;
    // 6 digits, more where the value would print as the bound it lies beyond (0.269891 not in [.., 0.269891])
    const double bound = v < iv[0] ? iv[0] : iv[1];
    int digits = 6;
    while (digits < 17 && with_digits(v, digits) == with_digits(bound, digits)) ++digits;
    out += (out.empty() ? "" : "; ") + std::string(name) + " = " + with_digits(v, digits) + " not in [" +
           with_digits(iv[0], digits) + ", " + with_digits(iv[1], digits) + "]";
  };
  one("delta_star", x.delta_star, delta_star);
  one("ratio", x.ratio, ratio);
  one("alpha_s", x.alpha_s, alpha_s);
  return out;
}

namespace {

void check_interval(const char* name, const std::array<double, 2>& iv) {
  if (!(iv[0] <= iv[1]) || std::isnan(iv[0]) || std::isnan(iv[1])) {
    std::ostringstream msg;
    msg << "validity box: " << name << " = [" << iv[0] << ", " << iv[1] << "] is not an interval (need lo <= hi)";
    throw InvalidArgument(msg.str());
  }
}

[[noreturn]] void reject_point(const char* what, double value, const char* range) {
  std::ostringstream msg;
  msg.precision(15);
  msg << "correction factor: " << what << " = " << value << " is out of range; allowed: " << range;
  throw InvalidArgument(msg.str());
}

}  // namespace

void check_parameters(const CorrectionForm& form, std::span<const double> theta) {
  const std::size_t k = form.parameter_count();
  if (theta.size() != k) {
    throw InvalidArgument("correction model: form '" + std::string(form.name()) + "' takes " + std::to_string(k) +
                          " parameters, got " + std::to_string(theta.size()));
  }
  for (std::size_t i = 0; i < k; ++i) {
    const double lo = form.lower_bounds()[i], hi = form.upper_bounds()[i];
    if (theta[i] >= lo && theta[i] <= hi) continue;  // false for NaN
    std::ostringstream msg;
    msg.precision(15);
    // counted from 1, as a reader of the file counts: "entry 3 of 5" is the third number in the list
    msg << "parameter '" << form.parameter_names()[i] << "' (entry " << i + 1 << " of " << k << ") of form '"
        << form.name()
        << "' = " << theta[i] << " is out of range; allowed: [" << lo << ", " << hi
        << "] (the form's bounds, inside which omega is positive and finite for delta_star >= 1)";
    throw InvalidArgument(msg.str());
  }
}

CorrectionModel::CorrectionModel(const CorrectionForm& form, std::vector<double> theta, ValidityBox box,
                                 Provenance provenance, std::vector<double> covariance,
                                 std::optional<Coverage> coverage)
    : form_(&form),
      theta_(std::move(theta)),
      box_(box),
      provenance_(std::move(provenance)),
      covariance_(std::move(covariance)),
      coverage_(std::move(coverage)) {
  check_parameters(form, theta_);
  const std::size_t k = form.parameter_count();
  if (!covariance_.empty() && covariance_.size() != k * k) {
    throw InvalidArgument("correction model: covariance has " + std::to_string(covariance_.size()) +
                          " entries, form '" + std::string(form.name()) + "' needs " + std::to_string(k * k));
  }
  check_interval("delta_star", box_.delta_star);
  check_interval("ratio", box_.ratio);
  check_interval("alpha_s", box_.alpha_s);
  // The bounds keep omega positive and finite for delta_star >= 1; the part of a box below (CVs smaller than
  // d_s + d_b) can still make it <= 0 inside the bounds (the plateau term grows there): checked on a
  // 5 x 5 x 5 grid of that part, its corners included (points are clamped into the box, so that is where omega
  // is evaluated). The ratio and alpha_s ranges are cut to physical values for the grid (r <= 1000, alpha_s <=
  // 0.99: ValidityBox's defaults are open-ended).
  if (box_.delta_star[0] > 0.0 && box_.delta_star[0] < 1.0 && box_.ratio[0] >= 1.0 && box_.alpha_s[0] >= 0.0) {
    constexpr int kGrid = 5;
    const auto node = [](double lo, double hi, int i) {
      return lo + (hi - lo) * static_cast<double>(i) / static_cast<double>(kGrid - 1);
    };
    const double d_hi = std::min(box_.delta_star[1], 1.0), r_hi = std::max(box_.ratio[0], std::min(box_.ratio[1], 1000.0));
    const double a_hi = std::max(box_.alpha_s[0], std::min(box_.alpha_s[1], 0.99));
    for (int a = 0; a < kGrid; ++a)
      for (int b = 0; b < kGrid; ++b)
        for (int c = 0; c < kGrid; ++c) {
          const CorrectionPoint x{node(box_.delta_star[0], d_hi, a), node(box_.ratio[0], r_hi, b),
                                  node(box_.alpha_s[0], a_hi, c)};
          const double w = form.value(theta_, x);
          if (w > 0.0 && std::isfinite(w)) continue;
          std::ostringstream msg;
          msg.precision(15);
          msg << "correction model: omega = " << w << " at delta_star = " << x.delta_star << ", ratio = " << x.ratio
              << ", alpha_s = " << x.alpha_s << " inside the validity box (form '" << form.name()
              << "'): omega must be positive and finite wherever the model is used; shrink the box (delta_star "
                 ">= 1 keeps every form's omega positive within its bounds) or change the parameters";
          throw InvalidArgument(msg.str());
        }
  }
  if (coverage_) {
    coverage_->validate();
    // Inside the box, so that a covered point is not clamped (beyond the 1e-9 node tolerance of Coverage).
    const Coverage& c = *coverage_;
    for (std::size_t j = 0; j < c.delta_star.size(); ++j) {
      auto outside = [&](const char* name, double v, const std::array<double, 2>& iv, const char* box_name) {
        if (v >= iv[0] && v <= iv[1]) return;
        std::ostringstream msg;
        msg.precision(15);
        // counted from 1, as Coverage::validate and the model-file messages count entries
        msg << "coverage: " << name << " entry " << j + 1 << " of " << c.delta_star.size() << " = " << v
            << " lies outside the validity box's " << box_name << " = [" << iv[0] << ", " << iv[1] << "]";
        throw InvalidArgument(msg.str());
      };
      outside("delta_star", c.delta_star[j], box_.delta_star, "delta_star");
      outside("alpha_s_min", c.alpha_s_min[j], box_.alpha_s, "alpha_s");
      outside("alpha_s_max", c.alpha_s_max[j], box_.alpha_s, "alpha_s");
      outside("ratio_min", c.ratio_min[j], box_.ratio, "ratio");
      outside("ratio_max", c.ratio_max[j], box_.ratio, "ratio");
    }
  }
}

namespace {

void check_point(const CorrectionPoint& x) {
  if (!(x.delta_star > 0.0 && x.delta_star < 1.0e300)) reject_point("delta_star", x.delta_star, "finite, > 0");
  if (!(x.ratio >= 1.0 && x.ratio < 1.0e300)) reject_point("ratio d_b/d_s", x.ratio, "finite, >= 1");
  if (!(x.alpha_s >= 0.0 && x.alpha_s < 1.0)) reject_point("alpha_s", x.alpha_s, "[0, 1)");
}

}  // namespace

bool CorrectionModel::covers(const CorrectionPoint& x) const {
  check_point(x);
  // With a coverage it decides alone: it lies inside the box, and its node tolerance also applies at the
  // first and last node (a cell of exactly d_s + d_b computes Delta* = 1 - 1 ulp from some diameters).
  return coverage_ ? coverage_->covers(x) : box_.contains(x);
}

double CorrectionModel::omega(const CorrectionPoint& x, bool* clamped) const {
  check_point(x);
  bool moved = false;
  const CorrectionPoint c = box_.clamp(x, &moved);
  if (moved && policy_ == ValidityPolicy::strict) {
    throw OutOfValidity("correction model '" + std::string(form_->name()) +
                        "' (strict): point outside its validity box: " + box_.outside(x));
  }
  if (clamped != nullptr) *clamped = moved;
  return form_->value(theta_, c);
}

}  // namespace ssdrag
