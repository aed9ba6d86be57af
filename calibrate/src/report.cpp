#include "calibrate/report.hpp"

#include <sys/wait.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <map>
#include <optional>
#include <sstream>

#include "calibrate/error.hpp"

namespace ssdrag::calibrate {
namespace {

std::string fmt(double v, int prec = 4) {
  if (!std::isfinite(v)) return "n/a";
  std::ostringstream os;
  os << std::setprecision(prec) << v;
  return os.str();
}

std::ofstream open_out(const std::filesystem::path& p) {
  errno = 0;
  std::ofstream out(p);
  if (!out) {
    const int err = errno;  // set by the open(2) behind the stream
    throw OutputError("cannot write report file " + p.string() + ": " +
                      (err != 0 ? std::strerror(err) : "the stream could not be opened"));
  }
  out << std::setprecision(10);
  return out;
}

/// Mean <alpha_s> at each distinct Delta* of one ratio, sorted by Delta*.
std::vector<std::pair<double, double>> alpha_profile(const Dataset& data, double ratio) {
  std::map<double, std::pair<double, int>> acc;
  for (const DataPoint& p : data.points) {
    if (!same_ratio(p.x.ratio, ratio)) continue;
    auto& a = acc[p.x.delta_star];
    a.first += p.x.alpha_s;
    a.second += 1;
  }
  std::vector<std::pair<double, double>> out;
  for (const auto& [d, a] : acc) out.push_back({d, a.first / a.second});
  return out;
}

double interpolate(const std::vector<std::pair<double, double>>& prof, double d) {
  if (prof.size() == 1 || d <= prof.front().first) return prof.front().second;
  if (d >= prof.back().first) return prof.back().second;
  for (std::size_t i = 1; i < prof.size(); ++i) {
    if (d <= prof[i].first) {
      const double t = (d - prof[i - 1].first) / (prof[i].first - prof[i - 1].first);
      return prof[i - 1].second * (1.0 - t) + prof[i].second * t;
    }
  }
  return prof.back().second;
}

/// A CSV field in double quotes, inner quotes doubled (RFC 4180): paths and labels may hold commas and quotes.
std::string csv_field(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"') out += "\"\"";
    else out.push_back(c);
  }
  return out + "\"";
}

std::string shell_quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) {
    if (c == '\'') out += "'\\''";
    else out.push_back(c);
  }
  return out + "'";
}

std::string find_script(const ReportOptions& options) {
  if (!options.script.empty()) return options.script;
  if (const char* env = std::getenv("SSDRAG_REPORT_SCRIPT")) return env;
  // Installed layout: <prefix>/bin/ssdrag-calibrate and <prefix>/share/ssdrag/plot_report.py.
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const std::filesystem::path beside = exe.parent_path().parent_path() / "share" / "ssdrag" / "plot_report.py";
    if (std::filesystem::exists(beside, ec)) return beside.string();
  }
#ifdef SSDRAG_REPORT_SCRIPT_INSTALLED
  if (std::filesystem::exists(SSDRAG_REPORT_SCRIPT_INSTALLED)) return SSDRAG_REPORT_SCRIPT_INSTALLED;
#endif
#ifdef SSDRAG_REPORT_SCRIPT_SOURCE
  return SSDRAG_REPORT_SCRIPT_SOURCE;
#else
  return "plot_report.py";
#endif
}

constexpr const char* figure_names[] = {"omega_vs_delta", "omega_vs_alpha", "residuals", "parity", "coverage"};
constexpr const char* table_names[] = {"points.csv", "curves.csv", "forms.csv", "parameters.csv", "coverage.csv",
                                       "summary.md"};

/// What std::system's status says about the plotting command (the raw status is the exit code times 256): the
/// shell exits with 127 when it could not run the interpreter (not found), 126 when it is not executable.
std::string describe_status(int status, const std::string& python) {
  if (status == -1) return std::string("the shell could not be started: ") + std::strerror(errno);
  if (WIFEXITED(status)) {
    const int code = WEXITSTATUS(status);
    if (code == 127) return "exit 127: the interpreter '" + python + "' could not be run (not found)";
    if (code == 126) return "exit 126: the interpreter '" + python + "' could not be run (not executable)";
    // The shell gives 128 + N for a command killed by signal N.
    if (code > 128 && code < 128 + NSIG) {
      return "exit " + std::to_string(code) + ": killed by signal " + std::to_string(code - 128) + " (" +
             strsignal(code - 128) + ")";
    }
    return "exit " + std::to_string(code);
  }
  if (WIFSIGNALED(status)) {
    const int sig = WTERMSIG(status);
    return "killed by signal " + std::to_string(sig) + " (" + strsignal(sig) + ")";
  }
  return "status " + std::to_string(status);
}

std::string criterion_name(RankBy r) {
  switch (r) {
    case RankBy::aic: return "AIC";
    case RankBy::aicc: return "AICc";
    case RankBy::bic: return "BIC";
    case RankBy::cv_run: return "leave-one-run-out CV weighted RMS";
    case RankBy::cv_ratio: return "leave-one-ratio-out CV weighted RMS";
  }
  return "?";
}

}  // namespace

std::vector<std::filesystem::path> report_files(const std::filesystem::path& directory, bool figures) {
  std::vector<std::filesystem::path> out;
  for (const char* t : table_names) out.push_back(directory / t);
  if (figures) {
    out.push_back(directory / "plot.log");
    for (const char* f : figure_names) {
      for (const char* ext : {".png", ".svg"}) out.push_back(directory / (std::string(f) + ext));
    }
  }
  return out;
}

std::string ranking_table(const Calibration& cal) {
  std::ostringstream os;
  os << "| rank | form | p | chi2 | chi2/dof | AIC | dAIC | AICc | BIC | CV run (w-RMS) | CV ratio (w-RMS) |\n"
     << "|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  std::string undefined;  // forms whose AICc has no value, with the reason
  for (std::size_t i = 0; i < cal.ranked.size(); ++i) {
    const FormOutcome& o = cal.ranked[i];
    const bool aicc_defined = std::isfinite(o.fit.aicc);
    if (!aicc_defined) {
      undefined += (undefined.empty() ? "" : ", ") + o.fit.name() + " (n = " + std::to_string(o.fit.n) +
                   ", p = " + std::to_string(o.fit.p) + ")";
    }
    os << "| " << i + 1 << " | " << o.fit.name() << " | " << o.fit.p << " | " << fmt(o.fit.chi2) << " | "
       << fmt(o.fit.reduced_chi2) << " | " << fmt(o.fit.aic) << " | " << fmt(o.delta_aic) << " | "
       << (aicc_defined ? fmt(o.fit.aicc) : "inf (n <= p + 1)") << " | " << fmt(o.fit.bic) << " | "
       << (o.cv_run.available ? fmt(o.cv_run.weighted_rms) : "n/a") << " | "
       << (o.cv_ratio.available ? fmt(o.cv_ratio.weighted_rms) : "n/a") << " |\n";
  }
  if (!undefined.empty()) {
    os << "\nAICc = AIC + 2p(p + 1)/(n - p - 1) is undefined (infinite) with n <= p + 1 points: " << undefined
       << (cal.rank_by == RankBy::aicc ? "; ranked last by AICc" : "") << ".\n";
  }
  return os.str();
}

std::string ranking_summary(const Calibration& cal) {
  std::string s = "ranked by " + to_string(cal.rank_by) + ":";
  // The held-out points of the form(s) that predicted the most: what a form with skipped folds is short of
  // (the rank note's count, calibration.cpp).
  std::size_t most_predicted = 0;
  for (const FormOutcome& o : cal.ranked) {
    const CvResult& cv = cal.rank_by == RankBy::cv_run ? o.cv_run : o.cv_ratio;
    if (cv.available) most_predicted = std::max(most_predicted, cv.n_predicted);
  }
  for (const FormOutcome& o : cal.ranked) {
    s += ' ';
    s += o.fit.name();
    if (!std::isinf(o.score)) continue;
    if (!o.unusable.empty()) {
      s += " (not usable as a closure model)";
    } else if (cal.rank_by == RankBy::aicc) {
      s += " (AICc undefined: n = " + std::to_string(o.fit.n) + " <= p + 1 = " + std::to_string(o.fit.p + 1) + ")";
    } else if (cal.rank_by == RankBy::cv_run || cal.rank_by == RankBy::cv_ratio) {
      const CvResult& cv = cal.rank_by == RankBy::cv_run ? o.cv_run : o.cv_ratio;
      s += " (CV incomplete: " + std::to_string(cv.n_predicted) + " of the " + std::to_string(most_predicted) +
           " held-out points others predicted)";
    }
  }
  if (!cal.not_fitted.empty()) {  // so that a model file says which registered forms were never tried
    s += "; not fitted (too few points):";
    for (const std::string& name : cal.not_fitted) s += " " + name;
  }
  return s;
}

std::string sem_floor_summary(const Dataset& data, const Calibration& cal) {
  std::size_t raised = 0;
  for (const DataPoint& p : data.points) raised += p.sem > p.sem_measured ? 1 : 0;
  if (raised == 0 || cal.ranked.empty()) return "";
  const FitResult& f = cal.best().fit;
  double chi2 = 0.0;
  for (const DataPoint& p : data.points) chi2 += std::pow((f.omega(p.x) - p.omega) / p.sem_measured, 2);
  const double dof = f.dof > 0.0 ? f.dof : static_cast<double>(f.n);
  // A model file evaluated on runs (the report command) was not fitted here: its chi2 is on these runs, per
  // point on runs it was not fitted to (evaluate_model's dof = n), and its sems are the raised ones, not "as fitted".
  const bool evaluated = f.clamp_to.has_value();
  const char* per = evaluated && dof == static_cast<double>(f.n) ? "chi2/n" : "chi2/dof";
  std::ostringstream os;
  os << "The sem floor raised " << raised << " of " << data.points.size() << " points' sems; with the measured sems "
     << f.name() << " has chi2 = " << fmt(chi2) << ", " << per << " = " << fmt(chi2 / dof)
     << (evaluated ? " on these runs (against " + fmt(f.reduced_chi2) + " with the raised sems): "
                   : " (against " + fmt(f.reduced_chi2) + " as fitted): ");
  // Beyond 3 standard deviations of chi2/dof (sqrt(2/dof)) the form misses the points by more than their own
  // errors, and a floor that raised most sems stands in for that misfit; within it, the floor is the larger.
  if (chi2 / dof > 1.0 + 3.0 * std::sqrt(2.0 / dof)) {
    os << (2 * raised > data.points.size() ? "the floor acts as a model-discrepancy term on most points."
                                           : "the floor matters on a few points.");
  } else {
    os << (evaluated ? "the model is" : "the fit is")
       << " within the measured errors, so the floor is larger than the misfit and only keeps the most precise "
          "points from dominating.";
  }
  return os.str();
}

Calibration evaluate_model(const CorrectionModel& model, const Dataset& data) {
  const std::vector<Observation> obs = observations_of(data.points);
  FormOutcome o;
  FitResult& f = o.fit;
  f.form = &model.form();
  f.theta.assign(model.parameters().begin(), model.parameters().end());
  f.lower.assign(f.form->lower_bounds().begin(), f.form->lower_bounds().end());
  f.upper.assign(f.form->upper_bounds().begin(), f.form->upper_bounds().end());
  f.n = obs.size();
  f.p = f.form->parameter_count();
  f.clamp_to = model.validity();  // the model as a solver gets it: clamped into its box
  f.chi2 = 0.0;
  for (const Observation& x : obs) f.chi2 += std::pow((f.omega(x.x) - x.omega) / x.sem, 2);
  const auto nd = static_cast<double>(f.n), pd = static_cast<double>(f.p);
  // Degrees of freedom: n - p on the runs the model was fitted to (same file names and case hashes, wherever
  // the files are now and however they are named on the command line), n on others (nothing was fitted to them).
  const auto names_and_hashes = [](const std::vector<std::string>& runs) {  // "PATH sha256:HEX" -> "NAME HEX"
    std::vector<std::string> out;
    for (const std::string& run : runs) {
      const std::size_t space = run.rfind(" sha256:");
      const std::string path = space == std::string::npos ? run : run.substr(0, space);
      out.push_back(std::filesystem::path(path).filename().string() +
                    (space == std::string::npos ? "" : run.substr(space)));
    }
    std::sort(out.begin(), out.end());
    return out;
  };
  const bool own_data = names_and_hashes(data.provenance_runs()) == names_and_hashes(model.provenance().runs);
  f.dof = own_data ? nd - pd : nd;
  f.reduced_chi2 = f.dof > 0.0 ? f.chi2 / f.dof : std::nan("");
  f.weighted_rms = std::sqrt(f.chi2 / nd);
  double sq = 0.0;
  for (const Observation& x : obs) sq += std::pow(f.omega(x.x) - x.omega, 2);
  f.rms = std::sqrt(sq / nd);
  f.aic = f.chi2 + 2.0 * pd;
  f.aicc = small_sample_aicc(f.aic, f.n, f.p);
  f.bic = f.chi2 + pd * std::log(nd);
  f.covariance.assign(model.covariance().begin(), model.covariance().end());
  f.sigma.assign(f.p, std::nan(""));
  if (f.covariance.size() == f.p * f.p) {
    for (std::size_t k = 0; k < f.p; ++k) f.sigma[k] = std::sqrt(std::max(0.0, f.covariance[k * f.p + k]));
  }
  f.at_bound.assign(f.p, false);
  f.covariance_note = "model file evaluated without refitting";
  Calibration cal;
  cal.rank_note = own_data ? "One model evaluated from its file, without refitting, on the runs it was fitted to "
                             "(chi2/dof with n - p)"
                           : "One model evaluated from its file, without refitting, on runs it was not fitted to "
                             "(chi2/dof = chi2/n)";
  cal.ranked.push_back(std::move(o));
  return cal;
}

ReportStatus write_report(const std::filesystem::path& directory, const Dataset& data, const Calibration& cal,
                          const FitSpec& spec, const ReportOptions& options) {
  std::error_code ec;
  std::filesystem::create_directories(directory, ec);
  if (ec) throw OutputError("cannot create report directory " + directory.string() + ": " + ec.message());
  ReportStatus status;
  const std::vector<double> ratios = data.ratios();
  // Where in the box the points are: the coverage a fit of them writes (ssdrag/coverage.hpp).
  const Coverage coverage = [&] {
    std::vector<CorrectionPoint> xs;
    for (const DataPoint& p : data.points) xs.push_back(p.x);
    return Coverage::of_points(xs);
  }();

  {  // points.csv
    auto out = open_out(directory / "points.csv");
    out << std::setprecision(17);  // the data themselves: round-trip exact (a refit from them gives the same model)
    out << "run,edge,ratio,delta_star,alpha_s,omega,sem,windows";
    for (const auto& o : cal.ranked) out << ",pred_" << o.fit.name() << ",z_" << o.fit.name();
    out << "\n";
    for (const DataPoint& p : data.points) {
      out << csv_field(data.runs[p.run].path) << "," << p.edge << "," << p.x.ratio << "," << p.x.delta_star << ","
          << p.x.alpha_s << "," << p.omega << "," << p.sem << "," << p.window_omega.size();
      for (const auto& o : cal.ranked) {
        const double w = o.fit.omega(p.x);
        out << "," << w << "," << (p.omega - w) / p.sem;
      }
      out << "\n";
    }
    status.files.push_back((directory / "points.csv").string());
  }
  {  // curves.csv
    auto out = open_out(directory / "curves.csv");
    out << "form,ratio,delta_star,alpha_s,omega,lo,hi,band\n";
    for (const auto& o : cal.ranked) {
      for (double r : ratios) {
        const auto prof = alpha_profile(data, r);
        const double d0 = prof.front().first, d1 = prof.back().first;
        std::vector<CorrectionPoint> xs;
        const std::size_t g = std::max<std::size_t>(options.grid, 2);
        for (std::size_t i = 0; i < g; ++i) {
          const double d = (d1 > d0) ? d0 + (d1 - d0) * static_cast<double>(i) / static_cast<double>(g - 1) : d0;
          xs.push_back({d, r, interpolate(prof, d)});
          if (!(d1 > d0)) break;
        }
        // A model evaluated from its file is clamped into its box (FitResult::clamp_to): its band as well.
        std::vector<CorrectionPoint> at = xs;
        if (o.fit.clamp_to) {
          for (CorrectionPoint& x : at) x = o.fit.clamp_to->clamp(x);
        }
        const bool boot = o.bootstrap.theta.size() >= 2;
        const std::vector<Band> band = boot ? omega_band(o.fit, o.bootstrap, at)
                                            : omega_band_delta(*o.fit.form, o.fit.theta, o.fit.covariance, at,
                                                               spec.bootstrap.level);
        for (std::size_t i = 0; i < xs.size(); ++i) {
          out << o.fit.name() << "," << r << "," << xs[i].delta_star << "," << xs[i].alpha_s << ","
              << o.fit.omega(xs[i]) << "," << band[i].lo << "," << band[i].hi << ","
              << (boot ? "bootstrap" : "delta-method") << "\n";
        }
      }
    }
    status.files.push_back((directory / "curves.csv").string());
  }
  {  // forms.csv
    auto out = open_out(directory / "forms.csv");
    // label: what the figures call the form's omega -- the form for a fit, the model file for an evaluated
    // model (the built-in default's report must not read as a fit of these runs).
    out << "rank,form,p,chi2,reduced_chi2,aic,aicc,bic,cv_run_wrms,cv_ratio_wrms,label\n";
    for (std::size_t i = 0; i < cal.ranked.size(); ++i) {
      const auto& o = cal.ranked[i];
      const std::string label = o.fit.clamp_to && !options.model_file.empty()
                                    ? std::filesystem::path(options.model_file).filename().string() + ": " + o.fit.name()
                                    : o.fit.name();
      out << i + 1 << "," << o.fit.name() << "," << o.fit.p << "," << o.fit.chi2 << "," << o.fit.reduced_chi2 << ","
          << o.fit.aic << "," << o.fit.aicc << "," << o.fit.bic << ","
          << (o.cv_run.available ? o.cv_run.weighted_rms : std::nan("")) << ","
          << (o.cv_ratio.available ? o.cv_ratio.weighted_rms : std::nan("")) << "," << csv_field(label) << "\n";
    }
    status.files.push_back((directory / "forms.csv").string());
  }

  {  // parameters.csv
    auto out = open_out(directory / "parameters.csv");
    out << "form,parameter,value,sigma_jacobian,sigma_bootstrap,lower,upper,at_bound\n";
    for (const auto& o : cal.ranked) {
      const FitResult& f = o.fit;
      for (std::size_t k = 0; k < f.p; ++k) {
        out << f.name() << "," << f.form->parameter_names()[k] << "," << f.theta[k] << ","
            << (k < f.sigma.size() ? f.sigma[k] : std::nan("")) << ","
            << (o.bootstrap.theta.size() >= 2 ? o.bootstrap.sigma[k] : std::nan("")) << "," << f.lower[k] << ","
            << f.upper[k] << "," << (f.at_bound[k] ? 1 : 0) << "\n";
      }
    }
    status.files.push_back((directory / "parameters.csv").string());
  }
  {  // coverage.csv (the summary's table and the coverage figure)
    auto out = open_out(directory / "coverage.csv");
    out << std::setprecision(17) << "delta_star,alpha_s_min,alpha_s_max,ratio_min,ratio_max\n";
    for (std::size_t k = 0; k < coverage.delta_star.size(); ++k) {
      out << coverage.delta_star[k] << "," << coverage.alpha_s_min[k] << "," << coverage.alpha_s_max[k] << ","
          << coverage.ratio_min[k] << "," << coverage.ratio_max[k] << "\n";
    }
    status.files.push_back((directory / "coverage.csv").string());
  }

  // Figures first, so the summary can say whether they exist.
  if (options.figures) {
    std::string python = options.python;
    if (python.empty()) {
      const char* env = std::getenv("SSDRAG_PYTHON");
      python = env != nullptr ? env : "/usr/bin/python3";
    }
    const std::string script = find_script(options);
    const std::string cmd = shell_quote(python) + " " + shell_quote(script) + " " + shell_quote(directory.string()) +
                            " > " + shell_quote((directory / "plot.log").string()) + " 2>&1";
    const int rc = std::system(cmd.c_str());
    status.figures_ok = (rc == 0);
    status.figures_message = "ran: " + cmd + (rc == 0 ? "" : " -> failed (" + describe_status(rc, python) + "), see plot.log");
    if (status.figures_ok) {
      for (const char* f : figure_names) {
        for (const char* ext : {".png", ".svg"}) status.files.push_back((directory / (std::string(f) + ext)).string());
      }
    }
  }

  {  // summary.md
    auto md = open_out(directory / "summary.md");
    md << std::setprecision(5);
    md << "# ssdrag-calibrate report\n\n"
       << "Created " << utc_now() << " by ssdrag-calibrate " << software_version() << ".";
    if (!options.model_file.empty()) md << " Model file: `" << options.model_file << "` (form `"
                                        << cal.best().fit.name() << "`).";
    md << "\n\n## Data\n\n" << data.points.size() << " points from " << data.runs.size() << " runs; size ratios:";
    for (double r : ratios) md << " " << fmt(r);
    const ValidityBox box = data.range();
    // A fit's validity box is the data's range; a model evaluated from its file (clamp_to) has its own.
    const std::optional<ValidityBox>& model_box = cal.best().fit.clamp_to;
    md << (model_box ? ". Range of the data: " : ". Range (validity box): ") << "Delta* [" << fmt(box.delta_star[0])
       << ", " << fmt(box.delta_star[1]) << "], r [" << fmt(box.ratio[0]) << ", " << fmt(box.ratio[1])
       << "], <alpha_s> [" << fmt(box.alpha_s[0]) << ", " << fmt(box.alpha_s[1]) << "]";
    if (model_box) {
      md << "; the model's validity box: Delta* [" << fmt(model_box->delta_star[0]) << ", "
         << fmt(model_box->delta_star[1]) << "], r [" << fmt(model_box->ratio[0]) << ", " << fmt(model_box->ratio[1])
         << "], alpha_s [" << fmt(model_box->alpha_s[0]) << ", " << fmt(model_box->alpha_s[1]) << "]";
    }
    md << ".\n\n| run | case hash | d_s [m] | d_b [m] | r | diameters from | points |\n"
       << "|---|---|---:|---:|---:|---|---:|\n";
    for (std::size_t r = 0; r < data.runs.size(); ++r) {
      std::size_t np = 0;
      for (const auto& p : data.points) np += (p.run == r) ? 1 : 0;
      const RunData& run = data.runs[r];
      md << "| `" << run.path << "` | `" << run.case_hash.substr(0, 19) << "…` | " << fmt(run.d_small_m) << " | "
         << fmt(run.d_big_m) << " | " << fmt(run.ratio()) << " | " << run.metadata_source << " | " << np << " |\n";
    }
    {  // one line per distinct material description, as a fit's model file records them
      const std::vector<std::string> materials = data.materials();
      if (materials.empty()) {
        md << "\nMaterials: the run files do not say.\n";
      } else {
        md << "\nMaterials"
           << (materials.size() == 1
                   ? " (the same in every run):"
                   : ": " + std::to_string(materials.size()) +
                         " different descriptions (runs of different materials were allowed):")
           << "\n\n";
        for (const std::string& m : materials) {
          const auto runs = std::count_if(data.runs.begin(), data.runs.end(), [&](const RunData& r) {
            return material_description(r) == m;
          });
          md << "- `" << m << "` (" << runs << (runs == 1 ? " run" : " runs") << ")\n";
        }
      }
    }
    {
      const Coverage& c = coverage;
      md << "\n### Coverage\n\nThe points do not fill the box. Per Delta* the range of <alpha_s> and r they "
            "span — what a fit of them writes as its model file's `[coverage]`"
         << (cal.best().fit.clamp_to ? " (these are the runs' points, not the evaluated model's coverage)" : "")
         << ": between two columns the ranges are linear in Delta*, and outside them the closure says omega is "
            "an extrapolation (`covers`, `uncovered_cells_n`, `ssdrag_covered_n`).\n\n| Delta* |";
      for (double d : c.delta_star) md << " " << fmt(d) << " |";
      md << "\n|---|";
      for (std::size_t k = 0; k < c.delta_star.size(); ++k) md << "---|";
      md << "\n| <alpha_s> |";
      for (std::size_t k = 0; k < c.delta_star.size(); ++k) md << " " << fmt(c.alpha_s_min[k]) << "–" << fmt(c.alpha_s_max[k]) << " |";
      md << "\n| r |";
      for (std::size_t k = 0; k < c.delta_star.size(); ++k) {
        md << " " << fmt(c.ratio_min[k]);
        if (c.ratio_max[k] != c.ratio_min[k]) md << "–" << fmt(c.ratio_max[k]);
        md << " |";
      }
      md << "\n";
    }
    md << "\n### Exclusions\n\n";
    if (data.exclusions.empty()) md << "None.\n";
    for (const Exclusion& e : data.exclusions) {
      md << "- `" << e.run << "`";
      if (e.edge) md << " edge " << *e.edge << " (Delta* = " << fmt(e.delta_star) << ")";
      md << ": " << e.reason << "\n";
    }
    if (!data.notes.empty()) {
      md << "\n### Rules not applied\n\n";
      for (const std::string& n : data.notes) md << "- " << n << "\n";
    }
    if (!data.adjustments.empty()) {
      md << "\n### Adjustments\n\n";
      for (const Exclusion& a : data.adjustments) {
        md << "- `" << a.run << "` edge " << *a.edge << " (Delta* = " << fmt(a.delta_star) << "): " << a.reason << "\n";
      }
    }
    // One model evaluated from its file is scored, not ranked (its rank note says so).
    const bool evaluated = !cal.ranked.empty() && cal.ranked.front().fit.clamp_to.has_value();
    md << (evaluated ? "\n## Score\n\n"
                     : "\n## Ranking\n\nRanked by " + criterion_name(cal.rank_by) + " (lower is better). ");
    if (!cal.rank_note.empty()) {  // a sentence of its own
      std::string note = cal.rank_note;
      note[0] = static_cast<char>(std::toupper(static_cast<unsigned char>(note[0])));
      md << note << ". ";
    }
    md << "AIC = chi2 + 2p and BIC = chi2 + p ln n with chi2 the weighted sum of squares (weights 1/sem^2); "
          "CV scores are the weighted RMS of (omega_pred - omega)/sem over held-out points.\n\n"
       << ranking_table(cal);
    if (const std::string floor = sem_floor_summary(data, cal); !floor.empty()) md << "\n" << floor << "\n";
    for (const auto& o : cal.ranked) {
      const FitResult& f = o.fit;
      md << "\n## Form `" << f.name() << "`\n\n`" << f.form->formula() << "`\n\n"
         << "| parameter | value | sigma (Jacobian" << (spec.fit.scale_covariance ? ", x reduced chi2" : "") << ") | "
         << "sigma (bootstrap) | bounds |\n|---|---:|---:|---:|---|\n";
      for (std::size_t k = 0; k < f.p; ++k) {
        md << "| " << f.form->parameter_names()[k] << " | " << fmt(f.theta[k], 6) << " | "
           << (k < f.sigma.size() ? fmt(f.sigma[k]) : "n/a") << " | "
           << (k < o.bootstrap.sigma.size() && o.bootstrap.theta.size() >= 2 ? fmt(o.bootstrap.sigma[k]) : "n/a")
           << " | [" << fmt(f.lower[k]) << ", " << fmt(f.upper[k]) << "]" << (f.at_bound[k] ? " **at bound**" : "")
           << " |\n";
      }
      md << "\nchi2 = " << fmt(f.chi2) << " for n = " << f.n << ", p = " << f.p << " (reduced " << fmt(f.reduced_chi2)
         << "); weighted RMS " << fmt(f.weighted_rms) << ", RMS " << fmt(f.rms) << ".";
      if (!f.covariance_note.empty()) md << " Note: " << f.covariance_note << ".";
      if (!o.bootstrap.theta.empty()) {
        md << " Block bootstrap: " << o.bootstrap.theta.size() << " replicates (" << o.bootstrap.failed
           << " failed), block length " << o.bootstrap.block_length << " windows, band level " << o.bootstrap.level
           << ".";
      }
      md << "\n";
      if (!f.stages.empty()) {
        md << "\nNLopt: " << f.evaluations << " evaluations in all.\n\n| stage | algorithm | termination | evaluations | chi2 |\n"
           << "|---|---|---|---:|---:|\n";
        for (const auto& s : f.stages) {
          md << "| " << s.stage << " | " << s.algorithm << " | " << s.termination << " | " << s.evaluations << " | "
             << fmt(s.chi2, 8) << " |\n";
        }
      }
      for (const CvResult* cv : {&o.cv_run, &o.cv_ratio}) {
        if (cv->folds.empty()) continue;
        md << "\n" << to_string(cv->grouping) << " cross-validation: weighted RMS "
           << (cv->available ? fmt(cv->weighted_rms) : "n/a") << ", RMS " << (cv->available ? fmt(cv->rms) : "n/a")
           << "\n\n| held out | n test | n train | weighted RMS | RMS | note |\n|---|---:|---:|---:|---:|---|\n";
        for (const auto& fold : cv->folds) {
          md << "| `" << fold.held_out << "` | " << fold.n_test << " | " << fold.n_train << " | "
             << (fold.skipped ? "skipped" : fmt(fold.weighted_rms)) << " | " << (fold.skipped ? "" : fmt(fold.rms))
             << " | " << fold.note << " |\n";
        }
      }
    }
    md << "\n## Figures\n\n";
    if (status.figures_ok) {
      md << "![omega vs Delta*](omega_vs_delta.png)\n\n![omega vs alpha_s](omega_vs_alpha.png)\n\n"
         << "![residuals](residuals.png)\n\n![parity](parity.png)\n\n"
         << "Curves: <alpha_s> along each curve is interpolated between that ratio's points; bands are "
         << (cal.best().bootstrap.theta.size() >= 2 ? "block-bootstrap quantiles" : "delta-method intervals from the covariance")
         << ".\n\nDrawn by: `" << status.figures_message.substr(5) << "`\n";
    } else if (options.figures) {
      md << "Figures could not be drawn: " << status.figures_message << "\n";
    } else {
      md << "Figures not requested.\n";
    }
    status.files.push_back((directory / "summary.md").string());
  }
  return status;
}

}  // namespace ssdrag::calibrate
