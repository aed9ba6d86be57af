/// \file calibrate.cpp
/// \brief ssdrag-calibrate: fit omega(Delta*, r, alpha_s) to DEM run files and write the closure's model file.
///
///   ssdrag-calibrate fit RUN.h5... [--form NAME]... -o MODEL.toml [--report DIR] [--seed N] [--spec FIT.toml]
///   ssdrag-calibrate report MODEL.toml RUN.h5... --out DIR
///   ssdrag-calibrate synthetic -o DIR [--form NAME] [--param V]... [--noise X] [--seed N] ...
///   ssdrag-calibrate forms
///
/// Exit codes (calibrate/README.md): 0 success (also --help, --version); 1 unexpected failure; 2 bad command line,
/// data, spec, fit or output path; 3 figures failed (model and tables written).
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <optional>

#include "calibrate/calibration.hpp"
#include "calibrate/dataset.hpp"
#include "calibrate/error.hpp"
#include "calibrate/fit_spec.hpp"
#include "calibrate/output.hpp"
#include "calibrate/report.hpp"
#include "calibrate/synthetic.hpp"
#include "ssdrag/correction_registry.hpp"
#include "ssdrag/error.hpp"
#include "ssdrag/model_file.hpp"
#include "unknown_command.hpp"

namespace cal = ssdrag::calibrate;

namespace {

constexpr int exit_unexpected = 1;
constexpr int exit_usage = 2;  // bad command line, data, spec, fit or output path
constexpr int exit_figures = 3;

struct ExcludeFlags {
  std::vector<std::string> runs;
  std::vector<double> ratios;
  std::optional<double> dmin, dmax, amin, amax, max_rel_sem, max_edge_over_width, sem_floor;
  std::optional<std::size_t> min_windows;
  bool allow_mixed = false;
  bool skip_invalid = false;
};

void add_exclude_flags(CLI::App* app, ExcludeFlags& x) {
  app->add_option("--exclude-run", x.runs, "exclude runs whose path contains this text (repeatable)");
  app->add_option("--exclude-ratio", x.ratios, "exclude runs with this size ratio (repeatable)");
  app->add_option("--delta-min", x.dmin, "exclude points with Delta* below");
  app->add_option("--delta-max", x.dmax, "exclude points with Delta* above");
  app->add_option("--alpha-min", x.amin, "exclude points with <alpha_s> below");
  app->add_option("--alpha-max", x.amax, "exclude points with <alpha_s> above");
  app->add_option("--max-rel-sem", x.max_rel_sem, "exclude points with sem/omega above");
  app->add_option("--max-edge-over-stream-width", x.max_edge_over_width,
                  "exclude points whose CV edge exceeds this multiple of the stream's width (case [stream].width)")
      ->check(CLI::PositiveNumber);
  app->add_option("--min-steady-windows", x.min_windows, "steady windows a run needs (default 2)");
  app->add_option("--sem-floor", x.sem_floor, "raise each sem to at least this fraction of its omega");
  app->add_flag("--allow-mixed-materials", x.allow_mixed, "accept runs with different materials");
  app->add_flag("--skip-invalid-points", x.skip_invalid,
                "exclude (and report) points with NaN or non-positive omega/sem instead of stopping");
}

void apply(const ExcludeFlags& x, cal::ExclusionRules& r) {
  r.runs.insert(r.runs.end(), x.runs.begin(), x.runs.end());
  r.ratios.insert(r.ratios.end(), x.ratios.begin(), x.ratios.end());
  if (x.dmin) r.delta_star_min = x.dmin;
  if (x.dmax) r.delta_star_max = x.dmax;
  if (x.amin) r.alpha_s_min = x.amin;
  if (x.amax) r.alpha_s_max = x.amax;
  if (x.max_rel_sem) r.max_relative_sem = x.max_rel_sem;
  if (x.max_edge_over_width) r.max_edge_over_stream_width = x.max_edge_over_width;
  if (x.min_windows) r.min_steady_windows = *x.min_windows;
  if (x.sem_floor) r.sem_floor_relative = x.sem_floor;
  if (x.allow_mixed) r.require_same_materials = false;
  if (x.skip_invalid) r.skip_invalid_points = true;
}

void print_exclusions(const cal::Dataset& data) {
  for (const auto& n : data.notes) std::cout << "  note: " << n << "\n";
  for (const auto& a : data.adjustments) {
    std::cout << "  adjusted " << a.run << " edge " << *a.edge << " (Delta* = " << a.delta_star << "): " << a.reason
              << "\n";
  }
  std::cout << data.points.size() << " points from " << data.runs.size() << " runs";
  if (data.exclusions.empty()) {
    std::cout << ", no exclusions\n";
    return;
  }
  std::cout << ", " << data.exclusions.size() << " exclusions:\n";
  for (const auto& e : data.exclusions) {
    std::cout << "  excluded " << e.run;
    if (e.edge) std::cout << " edge " << *e.edge << " (Delta* = " << e.delta_star << ")";
    std::cout << ": " << e.reason << "\n";
  }
}

void print_fit(const cal::FormOutcome& o) {
  const auto& f = o.fit;
  std::cout << "form " << f.name() << ": chi2 = " << f.chi2 << " (n = " << f.n << ", p = " << f.p
            << ", reduced " << f.reduced_chi2 << "), AIC " << f.aic << ", BIC " << f.bic << ", " << f.evaluations
            << " evaluations\n";
  for (std::size_t k = 0; k < f.p; ++k) {
    std::cout << "  " << std::setw(10) << f.form->parameter_names()[k] << " = " << std::setw(12) << f.theta[k]
              << " +- " << f.sigma[k];
    if (o.bootstrap.theta.size() >= 2) std::cout << " (bootstrap +- " << o.bootstrap.sigma[k] << ")";
    if (f.at_bound[k]) std::cout << "  [at bound]";
    std::cout << "\n";
  }
  for (const auto& s : f.stages) {
    std::cout << "  " << s.stage << ": " << s.algorithm << " -> " << s.termination << ", " << s.evaluations
              << " evals, chi2 " << s.chi2 << "\n";
  }
  if (!f.covariance_note.empty()) std::cout << "  note: " << f.covariance_note << "\n";
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"ssdrag-calibrate: fit the coarse-grid correction omega(Delta*, r, alpha_s) of Syamlal's solid-solid "
               "drag to DEM run files and write the closure's model file"};
  // At most one command: a missing one is reported after parsing (with the list of commands), an unknown
  // first word before it (ssdrag::apps::reject_unknown_command, worded as in ssdrag-dem).
  app.require_subcommand(0, 1);
  app.set_version_flag("--version", "ssdrag " + cal::software_version());

  // fit
  auto* fit = app.add_subcommand("fit", "fit forms to run files and write the best model");
  std::vector<std::string> runs;
  std::vector<std::string> forms;
  std::string out_model, report_dir, spec_file, rank_by, models_dir;
  std::optional<std::uint64_t> seed;
  std::optional<std::size_t> starts, replicates;
  std::optional<std::string> global_algo, local_algo, campaign;
  bool no_cv = false, no_figures = false, no_scale = false, quiet = false;
  ExcludeFlags xf;
  fit->add_option("runs", runs, "run files (HDF5, issue-4 layout)")->required()->check(CLI::ExistingFile);
  fit->add_option("--form", forms, "form to fit (repeatable; default: every registered form)");
  fit->add_option("-o,--output", out_model, "model file to write (the best form)")->required();
  fit->add_option("--report", report_dir, "write the report (figures, summary.md) into this directory");
  fit->add_option("--models-dir", models_dir, "also write every fitted form's model file here as <form>.toml");
  fit->add_option("--spec", spec_file, "fit spec (TOML); command-line options override it")->check(CLI::ExistingFile);
  fit->add_option("--seed", seed, "random seed (starts, bootstrap)");
  fit->add_option("--campaign", campaign, "campaign name written to the model's provenance");
  fit->add_option("--starts", starts, "local starts per form");
  fit->add_option("--bootstrap", replicates, "block-bootstrap replicates (0: none)");
  fit->add_option("--global", global_algo, "NLopt global algorithm (GN_DIRECT_L, GN_MLSL_LDS, none)");
  fit->add_option("--local", local_algo, "NLopt local algorithm (LD_SLSQP, LD_LBFGS, LN_BOBYQA)");
  fit->add_option("--rank-by", rank_by, "ranking criterion")
      ->check(CLI::IsMember({"aic", "aicc", "bic", "cv_run", "cv_ratio"}));
  fit->add_flag("--no-cv", no_cv, "skip cross-validation");
  fit->add_flag("--no-scale-covariance", no_scale, "take the sems as exact (do not scale by reduced chi2)");
  fit->add_flag("--no-figures", no_figures, "report tables and summary only");
  fit->add_flag("-q,--quiet", quiet, "print only the ranking");
  add_exclude_flags(fit, xf);

  // report
  auto* rep = app.add_subcommand("report", "report of an existing model file on run files (no refit)");
  std::string rep_model, rep_out;
  std::vector<std::string> rep_runs;
  ExcludeFlags rxf;
  rep->add_option("model", rep_model, "model file")->required()->check(CLI::ExistingFile);
  rep->add_option("runs", rep_runs, "run files")->required()->check(CLI::ExistingFile);
  rep->add_option("--out", rep_out, "report directory")->required();
  rep->add_flag("--no-figures", no_figures, "tables and summary only");
  std::string rep_spec;
  rep->add_option("--spec", rep_spec, "fit spec (TOML) whose [exclude] rules apply; options below override it")
      ->check(CLI::ExistingFile);
  add_exclude_flags(rep, rxf);

  // synthetic
  auto* syn = app.add_subcommand("synthetic", "write synthetic run files drawn from a known form");
  cal::SyntheticSpec ss;
  std::string syn_dir;
  syn->add_option("-o,--output", syn_dir, "directory for the run files")->required();
  syn->add_option("--form", ss.form, "form to draw from")->capture_default_str();
  syn->add_option("--param", ss.theta, "parameters of the form, in order (default: its initial guess)");
  syn->add_option("--ratios", ss.ratios, "size ratios")->capture_default_str();
  syn->add_option("--stream-fraction", ss.stream_fraction, "stream solid fraction per ratio");
  syn->add_option("--delta", ss.delta_star, "CV edges in units of d_s + d_b");
  syn->add_option("--replicates", ss.replicates, "runs per ratio")->capture_default_str();
  syn->add_option("--windows", ss.windows, "windows per run")->capture_default_str();
  syn->add_option("--transient", ss.transient_windows, "transient windows at the start")->capture_default_str();
  syn->add_option("--noise", ss.relative_noise, "relative noise of one window's omega")->capture_default_str();
  syn->add_option("--phi", ss.phi, "lag-one correlation of window noise")->capture_default_str();
  syn->add_option("--seed", ss.seed, "seed")->capture_default_str();
  syn->add_flag("--exact-sem", ss.exact_sem, "store the exact sem instead of the block-averaging estimate");

  auto* lst = app.add_subcommand("forms", "list the registered correction forms");

  if (ssdrag::apps::reject_unknown_command(app, "ssdrag-calibrate", argc, argv)) return exit_usage;
  try {
    app.parse(argc, argv);
    if (app.get_subcommands().empty()) throw CLI::RequiredError("a command (fit, report, synthetic, forms)");
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);  // prints the help, the version or CLI11's message
    return code == 0 ? 0 : exit_usage;  // CLI11's own codes (105, 106, ...) are not ours
  }

  try {
    if (lst->parsed()) {
      for (const auto* f : ssdrag::correction_forms()) {
        std::cout << f->name() << " (" << f->parameter_count() << " parameters:";
        for (auto n : f->parameter_names()) std::cout << " " << n;
        std::cout << ")\n  " << f->formula() << "\n";
      }
      return 0;
    }
    if (syn->parsed()) {
      // the run files too: one its user may not write, or a directory or device where one goes, is refused
      // before any is written (write_run_file truncates what is there)
      std::vector<cal::NamedPath> outputs{{syn_dir, "-o", true}};
      for (const auto& f : cal::synthetic_run_files(ss, syn_dir)) outputs.push_back({f, "-o"});
      cal::check_outputs(outputs, {});
      const auto paths = cal::write_synthetic_runs(ss, syn_dir);
      for (const auto& p : paths) std::cout << p << "\n";
      return 0;
    }
    if (rep->parsed()) {
      cal::FitSpec spec;
      if (!rep_spec.empty()) cal::load_fit_spec(rep_spec, spec);
      apply(rxf, spec.exclude);
      {  // before any work: no output may be an input
        std::vector<cal::NamedPath> inputs{{rep_model, "model file"}};
        for (const auto& r : rep_runs) inputs.push_back({r, "run file"});
        if (!rep_spec.empty()) inputs.push_back({rep_spec, "--spec file"});
        std::vector<cal::NamedPath> outputs{{rep_out, "--out", true}};
        for (const auto& f : cal::report_files(rep_out, !no_figures)) outputs.push_back({f, "--out"});
        cal::check_outputs(outputs, inputs);
      }
      const ssdrag::CorrectionModel model = ssdrag::load_model(rep_model);
      const cal::Dataset data = cal::load_dataset(rep_runs, spec.exclude);
      print_exclusions(data);
      const cal::Calibration c = cal::evaluate_model(model, data);
      cal::ReportOptions ro;
      ro.figures = !no_figures;
      ro.model_file = rep_model;
      const auto st = cal::write_report(rep_out, data, c, spec, ro);
      std::cout << cal::ranking_table(c);
      if (const std::string floor = cal::sem_floor_summary(data, c); !floor.empty()) std::cout << floor << "\n";
      std::size_t covered = 0;
      for (const cal::DataPoint& p : data.points) covered += model.covers(p.x) ? 1 : 0;
      std::cout << "the model covers " << covered << " of the " << data.points.size() << " points"
                << (model.coverage() ? "" : " (it has no [coverage]: its whole validity box counts)")
                << (covered < data.points.size() ? "; at the others its omega is an extrapolation or clamped to its box"
                                                 : "")
                << "\n";
      // A model fitted to one material evaluated on runs of another (the built-in glass model on a user's
      // sand runs): said, since omega depends on the contact law too (data/models/README.md).
      // Said when some run's material is none the model was fitted to (order and subsets do not count).
      const std::vector<std::string>& fitted_to = model.provenance().materials;
      const std::vector<std::string> runs_are = data.materials();
      const auto fitted = [&](const std::string& m) {
        return std::find(fitted_to.begin(), fitted_to.end(), m) != fitted_to.end();
      };
      if (!fitted_to.empty() && !std::all_of(runs_are.begin(), runs_are.end(), fitted)) {
        std::cout << "the model was fitted to other materials than these runs':\n";
        for (const std::string& m : fitted_to) std::cout << "  fitted to: " << m << "\n";
        for (const std::string& m : runs_are) std::cout << "  these runs" << (fitted(m) ? " (fitted): " : ": ") << m << "\n";
      }
      std::cout << "report written to " << rep_out << (st.figures_ok || no_figures ? "" : " (figures failed: " + st.figures_message + ")") << "\n";
      return st.figures_ok || no_figures ? 0 : exit_figures;
    }
    // fit
    cal::FitSpec spec;
    if (!spec_file.empty()) cal::load_fit_spec(spec_file, spec);
    if (!forms.empty()) spec.forms = forms;
    if (campaign) spec.campaign = *campaign;
    if (seed) spec.fit.seed = spec.bootstrap.seed = *seed;
    if (starts) spec.fit.starts = *starts;
    if (replicates) spec.bootstrap.replicates = *replicates;
    if (global_algo) spec.fit.global_algorithm = *global_algo;
    if (local_algo) spec.fit.local_algorithm = *local_algo;
    if (!rank_by.empty()) spec.rank_by = cal::rank_by_from_string(rank_by);
    if (no_cv) spec.cross_validation = false;
    if (no_scale) spec.fit.scale_covariance = false;
    apply(xf, spec.exclude);
    {  // before any work: no output may be an input or another output, and each must be writable
      std::vector<cal::NamedPath> inputs;
      for (const auto& r : runs) inputs.push_back({r, "run file"});
      if (!spec_file.empty()) inputs.push_back({spec_file, "--spec file"});
      std::vector<cal::NamedPath> outputs{{out_model, "-o"}};
      if (!models_dir.empty()) {
        outputs.push_back({models_dir, "--models-dir", true});
        std::vector<std::string> names = spec.forms;
        if (names.empty()) {
          for (const auto* f : ssdrag::correction_forms()) names.emplace_back(f->name());
        }
        for (const auto& n : names) outputs.push_back({std::filesystem::path(models_dir) / (n + ".toml"), "--models-dir"});
      }
      if (!report_dir.empty()) {
        outputs.push_back({report_dir, "--report", true});
        for (const auto& f : cal::report_files(report_dir, !no_figures)) outputs.push_back({f, "--report"});
      }
      cal::check_outputs(outputs, inputs);
    }

    const cal::Dataset data = cal::load_dataset(runs, spec.exclude);
    print_exclusions(data);
    const cal::Calibration c = cal::calibrate(data, spec);
    if (!quiet) {
      for (const auto& o : c.ranked) print_fit(o);
    }
    std::cout << cal::ranking_table(c);
    if (!c.rank_note.empty()) std::cout << c.rank_note << "\n";
    if (const std::string floor = cal::sem_floor_summary(data, c); !floor.empty()) std::cout << floor << "\n";
    const std::string ranks = cal::ranking_summary(c);
    if (!c.best().unusable.empty()) {  // every form: nothing to write
      throw cal::FitError("no fitted form is usable as a closure model; " + c.best().fit.name() + ": " +
                          c.best().unusable + " (exclude points with --delta-min 1, or fit other forms)");
    }
    const ssdrag::CorrectionModel model = cal::make_model(c.best(), data, spec, ranks);
    cal::write_model_file(model, out_model);
    std::cout << "wrote " << out_model << " (form " << c.best().fit.name() << ")\n";
    if (!models_dir.empty()) {
      std::vector<std::string> not_written = c.not_fitted;
      for (const auto& o : c.ranked) {
        if (!o.unusable.empty()) {
          std::cout << "not written: " << o.fit.name() << " (" << o.unusable << ")\n";
          not_written.push_back(o.fit.name());
          continue;
        }
        const auto path = std::filesystem::path(models_dir) / (o.fit.name() + ".toml");
        cal::write_model_file(cal::make_model(o, data, spec, ranks), path);
        std::cout << "wrote " << path.string() << "\n";
      }
      // A model file of a form this fit did not write is from an earlier fit on other data: left there it
      // would read as this fit's.
      for (const std::string& name : not_written) {
        if (cal::remove_earlier_model_file(std::filesystem::path(models_dir) / (name + ".toml"))) {
          std::cout << "removed " << (std::filesystem::path(models_dir) / (name + ".toml")).string()
                    << " (an earlier fit's; this one did not write " << name << ")\n";
        }
      }
    }
    if (!report_dir.empty()) {
      cal::ReportOptions ro;
      ro.figures = !no_figures;
      ro.model_file = out_model;
      const auto st = cal::write_report(report_dir, data, c, spec, ro);
      std::cout << "report written to " << report_dir << "\n";
      if (!st.figures_ok && !no_figures) {
        std::cerr << "warning: figures failed: " << st.figures_message << "\n";
        return exit_figures;
      }
    }
    return 0;
  } catch (const cal::DataError& e) {
    std::cerr << "ssdrag-calibrate: data error: " << e.what() << "\n";
    return exit_usage;
  } catch (const cal::SpecError& e) {
    std::cerr << "ssdrag-calibrate: spec error: " << e.what() << "\n";
    return exit_usage;
  } catch (const cal::FitError& e) {
    std::cerr << "ssdrag-calibrate: fit error: " << e.what() << "\n";
    return exit_usage;
  } catch (const cal::OutputError& e) {
    std::cerr << "ssdrag-calibrate: output error: " << e.what() << "\n";
    return exit_usage;
  } catch (const ssdrag::Error& e) {
    std::cerr << "ssdrag-calibrate: " << e.what() << "\n";
    return exit_usage;
  } catch (const std::exception& e) {
    std::cerr << "ssdrag-calibrate: unexpected error: " << e.what() << "\n";
    return exit_unexpected;
  }
}
