#include "calibrate/synthetic.hpp"

#include <cmath>
#include <filesystem>
#include <numbers>
#include <algorithm>
#include <random>
#include <sstream>

#include "calibrate/error.hpp"
#include "calibrate/hash.hpp"
#include "ssdrag/correction_registry.hpp"

namespace ssdrag::calibrate {
namespace {

/// Standard normal by Box-Muller from 53-bit uniforms (reproducible across standard libraries).
class Normal {
 public:
  explicit Normal(std::uint64_t seed) : rng_(seed) {}
  double operator()() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    double u1 = 0.0;
    do {
      u1 = uniform();
    } while (u1 <= 0.0);
    const double u2 = uniform();
    const double rad = std::sqrt(-2.0 * std::log(u1));
    spare_ = rad * std::sin(2.0 * std::numbers::pi * u2);
    has_spare_ = true;
    return rad * std::cos(2.0 * std::numbers::pi * u2);
  }

 private:
  double uniform() { return static_cast<double>(rng_() >> 11) * 0x1.0p-53; }
  std::mt19937_64 rng_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

std::string number(double v) {
  std::ostringstream os;
  os.precision(17);
  os << v;
  return os.str();
}

std::string case_text(const SyntheticSpec& spec, double d_big, double fraction, std::uint64_t seed) {
  std::ostringstream os;
  os << "# synthetic case written by ssdrag-calibrate (no DEM was run)\n"
     << "[materials." << spec.material << "]\ndensity = 2500.0\nyoungs_modulus = 1.0e9\npoisson_ratio = 0.2\n\n"
     << "[contact]\nrestitution = 0.95\nfriction = 0.15\n\n"
     << "[big]\nmaterial = \"" << spec.material << "\"\ndiameter = " << number(d_big)
     << "\nposition = [0.0, 0.0, 0.0]\n\n"
     << "[stream]\nmaterial = \"" << spec.material << "\"\ndiameter = " << number(spec.d_small_m)
     << "\nwidth = 0.02\nheight = 0.06\nsolid_fraction = " << number(fraction)
     << "\nvelocity = [0.0, 0.0, -0.5]\ngap = 5.0e-3\nseed = " << seed << "\n\n"
     << "[time]\nstep = 2.5e-7\nend = " << number(spec.window_s * static_cast<double>(spec.windows)) << "\n\n"
     << "[averaging]\nwindow = " << number(spec.window_s) << "\nedges = [";
  for (std::size_t j = 0; j < spec.delta_star.size(); ++j) os << (j ? ", " : "") << number(spec.delta_star[j]);
  os << "]\n";
  return os.str();
}

/// "synthetic_r5_0.h5": the run file of ratio `r`, replicate `rep`.
std::string run_file_name(double r, std::size_t rep) {
  std::ostringstream name;
  name << "synthetic_r" << r << "_" << rep << ".h5";
  return name.str();
}

/// Two ratios whose run files have the same name (the same ratio twice, or two that print alike) would write
/// one file twice, the second run replacing the first.
void refuse_ratios_of_one_name(const SyntheticSpec& spec) {
  for (std::size_t i = 0; i < spec.ratios.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      if (run_file_name(spec.ratios[i], 0) == run_file_name(spec.ratios[j], 0)) {
        throw SpecError("synthetic: ratios " + number(spec.ratios[j]) + " and " + number(spec.ratios[i]) +
                        " (entries " + std::to_string(j + 1) + " and " + std::to_string(i + 1) + " of " +
                        std::to_string(spec.ratios.size()) + ") give the same run files (" +
                        run_file_name(spec.ratios[i], 0) + ", ...): give each ratio once");
      }
    }
  }
}

}  // namespace

std::vector<std::filesystem::path> synthetic_run_files(const SyntheticSpec& spec,
                                                       const std::filesystem::path& directory) {
  refuse_ratios_of_one_name(spec);
  std::vector<std::filesystem::path> files;
  for (const double r : spec.ratios) {
    for (std::size_t rep = 0; rep < spec.replicates; ++rep) files.push_back(directory / run_file_name(r, rep));
  }
  return files;
}

std::vector<RunData> make_synthetic_runs(const SyntheticSpec& spec) {
  const CorrectionForm& form = correction_form(spec.form);
  std::vector<double> theta = spec.theta;
  if (theta.empty()) theta.assign(form.initial_guess().begin(), form.initial_guess().end());
  if (theta.size() != form.parameter_count()) {
    throw SpecError("synthetic: form '" + spec.form + "' takes " + std::to_string(form.parameter_count()) +
                    " parameters, " + std::to_string(theta.size()) + " given");
  }
  if (spec.ratios.empty() || spec.delta_star.empty()) throw SpecError("synthetic: need at least one ratio and one edge");
  refuse_ratios_of_one_name(spec);
  if (spec.windows <= spec.transient_windows + 1) throw SpecError("synthetic: need at least two steady windows");
  if (!(spec.phi > -1.0 && spec.phi < 1.0)) throw SpecError("synthetic: phi must lie in (-1, 1)");
  if (spec.stream_fraction.empty()) throw SpecError("synthetic: stream_fraction is empty");
  Normal normal(spec.seed);
  std::vector<RunData> runs;
  for (std::size_t ri = 0; ri < spec.ratios.size(); ++ri) {
    const double r = spec.ratios[ri];
    const double fraction = spec.stream_fraction[std::min(ri, spec.stream_fraction.size() - 1)];
    for (std::size_t rep = 0; rep < spec.replicates; ++rep) {
      RunData run;
      run.path = run_file_name(r, rep);
      run.d_small_m = spec.d_small_m;
      run.d_big_m = r * spec.d_small_m;
      const std::uint64_t stream_seed = spec.seed * 1000 + ri * 10 + rep;
      run.case_text = case_text(spec, run.d_big_m, fraction, stream_seed);
      run.metadata_source = "synthetic";
      run.case_hash = "sha256:" + sha256_hex(run.case_text);
      const std::size_t m = spec.delta_star.size(), w = spec.windows;
      run.steady.assign(w, 0);
      for (std::size_t t = spec.transient_windows; t < w; ++t) run.steady[t] = 1;
      run.t_start.resize(w);
      run.t_end.resize(w);
      for (std::size_t t = 0; t < w; ++t) {
        run.t_start[t] = spec.window_s * static_cast<double>(t);
        run.t_end[t] = spec.window_s * static_cast<double>(t + 1);
      }
      run.omega.assign(w * m, 0.0);
      run.alpha_s.assign(w * m, 0.0);
      run.omega_mean.resize(m);
      run.omega_sem.resize(m);
      run.alpha_s_mean.resize(m);
      for (std::size_t j = 0; j < m; ++j) {
        const double dstar = spec.delta_star[j];
        run.edge_m.push_back(dstar * (run.d_small_m + run.d_big_m));
        const double alpha = fraction / (1.0 + spec.alpha_decay * (dstar - 1.0));
        const double truth = form.value(theta, {dstar, r, alpha});
        const double innov = std::sqrt(1.0 - spec.phi * spec.phi);
        double e = normal();
        std::vector<double> steady_values;
        for (std::size_t t = 0; t < w; ++t) {
          const bool transient = t < spec.transient_windows;
          if (t > 0) e = spec.phi * e + innov * normal();
          const double factor = transient ? 1.0 + (spec.transient_factor - 1.0) *
                                                      (1.0 - static_cast<double>(t) / static_cast<double>(spec.transient_windows))
                                          : 1.0;
          const double v = truth * factor * (1.0 + spec.relative_noise * e);
          run.omega[t * m + j] = v;
          run.alpha_s[t * m + j] = alpha * (transient ? static_cast<double>(t + 1) / static_cast<double>(spec.transient_windows + 1) : 1.0);
          if (!transient) steady_values.push_back(v);
        }
        const auto n = static_cast<double>(steady_values.size());
        double mean = 0.0;
        for (double v : steady_values) mean += v / n;
        double sem = 0.0;
        if (spec.exact_sem) {
          // Var(mean of n AR(1) values, unit variance) = [n (1+phi)/(1-phi) - 2 phi (1-phi^n)/(1-phi)^2] / n^2.
          const double ph = spec.phi;
          const double var = (n * (1.0 + ph) / (1.0 - ph) - 2.0 * ph * (1.0 - std::pow(ph, n)) / ((1.0 - ph) * (1.0 - ph))) / (n * n);
          sem = truth * spec.relative_noise * std::sqrt(var);
        } else {
          const std::size_t b = std::max<std::size_t>(1, spec.sem_block);
          const std::size_t nb = steady_values.size() / b;
          std::vector<double> means;
          for (std::size_t k = 0; k < nb; ++k) {
            double s = 0.0;
            for (std::size_t q = 0; q < b; ++q) s += steady_values[k * b + q];
            means.push_back(s / static_cast<double>(b));
          }
          if (means.size() < 2) throw SpecError("synthetic: fewer than two blocks for the sem; lower sem_block");
          double mm = 0.0;
          for (double v : means) mm += v / static_cast<double>(means.size());
          double ss = 0.0;
          for (double v : means) ss += (v - mm) * (v - mm);
          const auto k = static_cast<double>(means.size());
          sem = std::sqrt(ss / (k - 1.0) / k);
        }
        run.omega_mean[j] = mean;
        run.omega_sem[j] = sem;
        run.alpha_s_mean[j] = alpha;
      }
      std::ostringstream mats;
      mats << "synthetic " << spec.material;
      run.materials = mats.str();
      runs.push_back(std::move(run));
    }
  }
  return runs;
}

std::vector<std::string> write_synthetic_runs(const SyntheticSpec& spec, const std::string& directory) {
  std::filesystem::create_directories(directory);
  std::vector<RunData> runs = make_synthetic_runs(spec);
  const CorrectionForm& form = correction_form(spec.form);
  std::ostringstream note;
  note << "drawn from form " << spec.form << " with";
  std::vector<double> theta = spec.theta;
  if (theta.empty()) theta.assign(form.initial_guess().begin(), form.initial_guess().end());
  for (std::size_t k = 0; k < theta.size(); ++k) note << " " << form.parameter_names()[k] << "=" << number(theta[k]);
  note << "; seed " << spec.seed << "; relative_noise " << spec.relative_noise << "; phi " << spec.phi;
  std::vector<std::string> paths;
  for (RunData& run : runs) {
    const std::string path = (std::filesystem::path(directory) / run.path).string();
    RunWriteOptions opt;
    opt.note = note.str();
    opt.diameter_attributes = false;  // the reader takes d_s, d_b from the case text, as for DEM runs
    write_run_file(run, path, opt);
    run.path = path;
    paths.push_back(path);
  }
  return paths;
}

}  // namespace ssdrag::calibrate
