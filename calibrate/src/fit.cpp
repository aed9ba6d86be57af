#include "calibrate/fit.hpp"

#include <nlopt.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <random>
#include <sstream>

#include "calibrate/error.hpp"

namespace ssdrag::calibrate {
namespace {

struct Objective {
  const CorrectionForm* form;
  std::span<const Observation> data;
  std::vector<double> gradient_buffer;
  int evaluations = 0;
};

double objective(unsigned n, const double* x, double* grad, void* user) {
  auto* obj = static_cast<Objective*>(user);
  ++obj->evaluations;
  const std::span<const double> theta(x, n);
  double chi2 = 0.0;
  if (grad != nullptr) {
    std::fill(grad, grad + n, 0.0);
    std::span<double> g(obj->gradient_buffer.data(), n);
    for (const Observation& o : obj->data) {
      const double w = obj->form->value_and_gradient(theta, o.x, g);
      const double r = (w - o.omega) / o.sem;
      chi2 += r * r;
      const double f = 2.0 * r / o.sem;
      for (unsigned k = 0; k < n; ++k) grad[k] += f * g[k];
    }
  } else {
    for (const Observation& o : obj->data) {
      const double r = (obj->form->value(theta, o.x) - o.omega) / o.sem;
      chi2 += r * r;
    }
  }
  // NLopt handles +inf poorly in some algorithms; a huge finite value steers away from bad regions.
  if (!std::isfinite(chi2)) {
    if (grad != nullptr) std::fill(grad, grad + n, 0.0);
    return 1.0e300;
  }
  return chi2;
}

nlopt_algorithm algorithm_named(const std::string& name, const char* role) {
  const int a = static_cast<int>(nlopt_algorithm_from_string(name.c_str()));
  if (a < 0) {
    throw FitError(std::string("unknown NLopt ") + role + " algorithm '" + name +
                   "' (use an NLopt name such as GN_DIRECT_L, GN_MLSL_LDS, LD_SLSQP, LD_LBFGS, LN_BOBYQA)");
  }
  return static_cast<nlopt_algorithm>(a);
}

using OptPtr = std::unique_ptr<std::remove_pointer_t<nlopt_opt>, decltype(&nlopt_destroy)>;

OptPtr make_local(nlopt_algorithm algo, unsigned n, const FitOptions& options, std::span<const double> lower,
                  std::span<const double> upper) {
  OptPtr opt(nlopt_create(algo, n), nlopt_destroy);
  if (!opt) throw FitError("NLopt could not create the local optimiser");
  nlopt_set_lower_bounds(opt.get(), lower.data());
  nlopt_set_upper_bounds(opt.get(), upper.data());
  nlopt_set_xtol_rel(opt.get(), options.xtol_rel);
  nlopt_set_ftol_rel(opt.get(), options.ftol_rel);
  nlopt_set_maxeval(opt.get(), static_cast<int>(options.local_max_evals));
  return opt;
}

const char* result_name(nlopt_result r) {
  const char* s = nlopt_result_to_string(r);
  return s != nullptr ? s : "UNKNOWN";
}

double uniform01(std::mt19937_64& rng) {
  // 53 random bits -> [0, 1); independent of the standard library's distribution implementation.
  return static_cast<double>(rng() >> 11) * 0x1.0p-53;
}

void clamp_into(std::vector<double>& x, std::span<const double> lo, std::span<const double> hi) {
  for (std::size_t k = 0; k < x.size(); ++k) x[k] = std::clamp(x[k], lo[k], hi[k]);
}

}  // namespace

std::string FitResult::name() const { return form != nullptr ? std::string(form->name()) : std::string{}; }

double FitResult::omega(const CorrectionPoint& x) const {
  return form->value(theta, clamp_to ? clamp_to->clamp(x) : x);
}

double small_sample_aicc(double aic, std::size_t n, std::size_t p) {
  if (n <= p + 1) return std::numeric_limits<double>::infinity();
  const auto nd = static_cast<double>(n), pd = static_cast<double>(p);
  return aic + 2.0 * pd * (pd + 1.0) / (nd - pd - 1.0);
}

std::vector<Observation> observations_of(const std::vector<DataPoint>& points) {
  std::vector<Observation> out;
  out.reserve(points.size());
  for (const DataPoint& p : points) out.push_back({p.x, p.omega, p.sem});
  return out;
}

double chi_square(const CorrectionForm& form, std::span<const Observation> data, std::span<const double> theta) {
  double chi2 = 0.0;
  for (const Observation& o : data) {
    const double r = (form.value(theta, o.x) - o.omega) / o.sem;
    chi2 += r * r;
  }
  return chi2;
}

std::pair<std::vector<double>, double> refine(const CorrectionForm& form, std::span<const Observation> data,
                                              const FitOptions& options, std::span<const double> start,
                                              std::span<const double> lower, std::span<const double> upper) {
  const auto n = static_cast<unsigned>(form.parameter_count());
  Objective obj{&form, data, std::vector<double>(n), 0};
  OptPtr opt = make_local(algorithm_named(options.local_algorithm, "local"), n, options, lower, upper);
  nlopt_set_min_objective(opt.get(), objective, &obj);
  std::vector<double> x(start.begin(), start.end());
  clamp_into(x, lower, upper);
  double f = std::numeric_limits<double>::infinity();
  const nlopt_result r = nlopt_optimize(opt.get(), x.data(), &f);
  if (r < 0 && !std::isfinite(f)) f = chi_square(form, data, x);
  return {x, f};
}

FitResult fit_form(const CorrectionForm& form, std::span<const Observation> data, const FitOptions& options,
                   std::span<const std::vector<double>> extra_starts,
                   std::span<const std::string> extra_start_origins) {
  const std::size_t p = form.parameter_count();
  const auto n = static_cast<unsigned>(p);
  if (data.size() <= p) {
    throw FitError("form '" + std::string(form.name()) + "' has " + std::to_string(p) + " parameters but only " +
                   std::to_string(data.size()) + " data points remain; at least " + std::to_string(p + 1) +
                   " are needed (fewer forms with --form, or more runs/edges)");
  }
  FitResult res;
  res.form = &form;
  res.n = data.size();
  res.p = p;
  res.lower.assign(form.lower_bounds().begin(), form.lower_bounds().end());
  res.upper.assign(form.upper_bounds().begin(), form.upper_bounds().end());
  const auto names = form.parameter_names();
  for (const auto& [pname, range] : options.bounds) {
    const auto it = std::find(names.begin(), names.end(), pname);
    if (it == names.end()) {
      std::string valid;
      for (auto nm : names) valid += (valid.empty() ? "" : ", ") + std::string(nm);
      throw FitError("bound override for unknown parameter '" + pname + "' of form '" + std::string(form.name()) +
                     "' (parameters: " + valid + ")");
    }
    const auto k = static_cast<std::size_t>(it - names.begin());
    const double flo = form.lower_bounds()[k], fhi = form.upper_bounds()[k];
    if (!(range.first < range.second) || range.first < flo || range.second > fhi) {
      std::ostringstream os;
      os << "bound override [" << range.first << ", " << range.second << "] for " << form.name() << "." << pname
         << " must be a non-empty interval inside the form's bounds [" << flo << ", " << fhi << "]";
      throw FitError(os.str());
    }
    res.lower[k] = range.first;
    res.upper[k] = range.second;
  }

  Objective obj{&form, data, std::vector<double>(p), 0};
  std::vector<std::vector<double>> starts;
  std::vector<std::string> origins;  // why a start is there, for its stage label ("" for the usual ones)

  // Global stage.
  if (options.global_algorithm != "none" && !options.global_algorithm.empty()) {
    const nlopt_algorithm galgo = algorithm_named(options.global_algorithm, "global");
    OptPtr g(nlopt_create(galgo, n), nlopt_destroy);
    if (!g) throw FitError("NLopt could not create the global optimiser " + options.global_algorithm);
    nlopt_srand(static_cast<unsigned long>(options.seed));
    nlopt_set_lower_bounds(g.get(), res.lower.data());
    nlopt_set_upper_bounds(g.get(), res.upper.data());
    const std::size_t budget = options.global_max_evals > 0 ? options.global_max_evals : 400 * p;
    nlopt_set_maxeval(g.get(), static_cast<int>(budget));
    nlopt_set_min_objective(g.get(), objective, &obj);
    std::string algo_label = options.global_algorithm;
    OptPtr local(nullptr, nlopt_destroy);
    if (options.global_algorithm.find("MLSL") != std::string::npos) {
      FitOptions lo = options;
      lo.local_max_evals = std::max<std::size_t>(50, options.local_max_evals / 10);
      local = make_local(algorithm_named(options.local_algorithm, "local"), n, lo, res.lower, res.upper);
      nlopt_set_ftol_rel(local.get(), 1.0e-8);
      nlopt_set_local_optimizer(g.get(), local.get());
      algo_label += "+" + options.local_algorithm;
    }
    std::vector<double> x(form.initial_guess().begin(), form.initial_guess().end());
    clamp_into(x, res.lower, res.upper);
    double f = 0.0;
    obj.evaluations = 0;
    const nlopt_result r = nlopt_optimize(g.get(), x.data(), &f);
    res.stages.push_back({"global", algo_label, result_name(r), obj.evaluations, f});
    res.evaluations += obj.evaluations;
    if (r > 0 || r == NLOPT_ROUNDOFF_LIMITED || std::isfinite(f)) {
      starts.push_back(x);
      origins.emplace_back();
    }
  }
  {
    std::vector<double> guess(form.initial_guess().begin(), form.initial_guess().end());
    clamp_into(guess, res.lower, res.upper);
    starts.push_back(guess);
    origins.emplace_back();
  }
  std::size_t extras = 0;
  for (std::size_t e = 0; e < extra_starts.size(); ++e) {
    if (extra_starts[e].size() != p) continue;
    std::vector<double> x = extra_starts[e];
    clamp_into(x, res.lower, res.upper);
    starts.push_back(x);
    origins.push_back(e < extra_start_origins.size() ? extra_start_origins[e] : std::string{});
    if (!origins.back().empty()) res.started_from.push_back(origins.back());
    ++extras;
  }
  std::mt19937_64 rng(options.seed);
  while (starts.size() < std::max<std::size_t>(options.starts, 1) + extras) {
    std::vector<double> x(p);
    for (std::size_t k = 0; k < p; ++k) x[k] = res.lower[k] + uniform01(rng) * (res.upper[k] - res.lower[k]);
    starts.push_back(x);
    origins.emplace_back();
  }

  // Local stage from every start; keep the best.
  const nlopt_algorithm lalgo = algorithm_named(options.local_algorithm, "local");
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t s = 0; s < starts.size(); ++s) {
    OptPtr opt = make_local(lalgo, n, options, res.lower, res.upper);
    nlopt_set_min_objective(opt.get(), objective, &obj);
    std::vector<double> x = starts[s];
    double f = std::numeric_limits<double>::infinity();
    obj.evaluations = 0;
    const nlopt_result r = nlopt_optimize(opt.get(), x.data(), &f);
    if (!std::isfinite(f) || f >= 1.0e300) f = chi_square(form, data, x);
    const std::string label = "local #" + std::to_string(s) + (origins[s].empty() ? "" : " (" + origins[s] + ")");
    res.stages.push_back({label, options.local_algorithm, result_name(r), obj.evaluations, f});
    res.evaluations += obj.evaluations;
    // A gradient method that fails or stops at once (SLSQP does this far from the optimum, where chi^2
    // is huge and badly scaled) is retried derivative-free from the same start.
    if ((r < 0 || obj.evaluations <= 2) && lalgo != NLOPT_LN_BOBYQA) {
      OptPtr fb = make_local(NLOPT_LN_BOBYQA, n, options, res.lower, res.upper);
      nlopt_set_min_objective(fb.get(), objective, &obj);
      std::vector<double> y = starts[s];
      double fy = std::numeric_limits<double>::infinity();
      obj.evaluations = 0;
      const nlopt_result ry = nlopt_optimize(fb.get(), y.data(), &fy);
      if (!std::isfinite(fy) || fy >= 1.0e300) fy = chi_square(form, data, y);
      res.stages.push_back({label + " retry", "LN_BOBYQA", result_name(ry), obj.evaluations, fy});
      res.evaluations += obj.evaluations;
      if (fy < f) {
        f = fy;
        x = y;
      }
    }
    if (std::isfinite(f) && f < best) {
      best = f;
      res.theta = x;
    }
  }
  if (res.theta.empty() || !std::isfinite(best) || best >= 1.0e300) {
    throw FitError("form '" + std::string(form.name()) + "': no local start gave a finite chi^2");
  }

  res.chi2 = best;
  const auto nd = static_cast<double>(res.n), pd = static_cast<double>(p);
  res.dof = nd - pd;
  res.reduced_chi2 = res.chi2 / res.dof;
  res.weighted_rms = std::sqrt(res.chi2 / nd);
  double sq = 0.0;
  for (const Observation& o : data) {
    const double d = form.value(res.theta, o.x) - o.omega;
    sq += d * d;
  }
  res.rms = std::sqrt(sq / nd);
  res.aic = res.chi2 + 2.0 * pd;
  res.aicc = small_sample_aicc(res.aic, res.n, p);
  res.bic = res.chi2 + pd * std::log(nd);
  res.at_bound.assign(p, false);
  for (std::size_t k = 0; k < p; ++k) {
    const double tol = 1.0e-6 * (res.upper[k] - res.lower[k]);
    res.at_bound[k] = (res.theta[k] - res.lower[k] <= tol) || (res.upper[k] - res.theta[k] <= tol);
  }
  compute_covariance(res, data, options.scale_covariance);
  return res;
}

void compute_covariance(FitResult& res, std::span<const Observation> data, bool scale) {
  const std::size_t p = res.p;
  const auto n = static_cast<Eigen::Index>(data.size());
  const auto pi = static_cast<Eigen::Index>(p);
  Eigen::MatrixXd J(n, pi);
  std::vector<double> g(p);
  for (Eigen::Index i = 0; i < n; ++i) {
    const Observation& o = data[static_cast<std::size_t>(i)];
    res.form->value_and_gradient(res.theta, o.x, g);
    for (Eigen::Index k = 0; k < pi; ++k) J(i, k) = g[static_cast<std::size_t>(k)] / o.sem;
  }
  const Eigen::MatrixXd H = J.transpose() * J;
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(H);
  const Eigen::VectorXd ev = eig.eigenvalues();
  const double emax = ev.cwiseAbs().maxCoeff();
  const double cutoff = 1.0e-12 * std::max(emax, 1.0e-300);
  Eigen::VectorXd inv = Eigen::VectorXd::Zero(pi);
  res.covariance_ok = true;
  res.covariance_note.clear();
  for (Eigen::Index k = 0; k < pi; ++k) {
    if (ev(k) > cutoff) {
      inv(k) = 1.0 / ev(k);
    } else {
      res.covariance_ok = false;
      // Name the parameter with the largest weight in the null direction.
      Eigen::Index big = 0;
      eig.eigenvectors().col(k).cwiseAbs().maxCoeff(&big);
      if (!res.covariance_note.empty()) res.covariance_note += "; ";
      res.covariance_note += "J^T J is singular: parameter '" +
                             std::string(res.form->parameter_names()[static_cast<std::size_t>(big)]) +
                             "' is not determined by the data (pseudo-inverse used, its variance is not meaningful)";
    }
  }
  std::vector<std::size_t> undetermined;
  for (Eigen::Index k = 0; k < pi; ++k) {
    if (!(ev(k) > cutoff)) {
      Eigen::Index big = 0;
      eig.eigenvectors().col(k).cwiseAbs().maxCoeff(&big);
      undetermined.push_back(static_cast<std::size_t>(big));
    }
  }
  const Eigen::MatrixXd C0 = eig.eigenvectors() * inv.asDiagonal() * eig.eigenvectors().transpose();
  const double s2 = scale ? res.reduced_chi2 : 1.0;
  const Eigen::MatrixXd C = s2 * C0;
  res.covariance.assign(p * p, 0.0);
  res.sigma.assign(p, 0.0);
  for (Eigen::Index a = 0; a < pi; ++a) {
    for (Eigen::Index b = 0; b < pi; ++b) {
      res.covariance[static_cast<std::size_t>(a * pi + b)] = 0.5 * (C(a, b) + C(b, a));
    }
    res.sigma[static_cast<std::size_t>(a)] = std::sqrt(std::max(0.0, C(a, a)));
  }
  // The pseudo-inverse gives an undetermined parameter a variance it does not have: report it as unknown.
  for (std::size_t k : undetermined) res.sigma[k] = std::numeric_limits<double>::quiet_NaN();
  for (std::size_t k = 0; k < p; ++k) {
    if (res.at_bound.size() == p && res.at_bound[k]) {
      if (!res.covariance_note.empty()) res.covariance_note += "; ";
      res.covariance_note += "parameter '" + std::string(res.form->parameter_names()[k]) +
                             "' is at a bound; its sigma assumes an interior optimum";
    }
  }
}

}  // namespace ssdrag::calibrate
