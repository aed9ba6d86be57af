/// \file dem_main.cpp
/// \brief `ssdrag-dem`: run and check DEM case files (see dem/README.md, "Command line").
///
/// Exit codes: 0 success; 1 run-time failure (I/O, engine); 2 bad command line or case file;
/// 75 stopped by --stop-after-steps (tests of --resume); 130 interrupted by SIGINT/SIGTERM after writing a
/// checkpoint.
#include <atomic>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <optional>
#include <map>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <omp.h>

#include "averaging_observer.hpp"
#include "unknown_command.hpp"
#include "dem/averaging/run_file.hpp"
#include "dem/case/build_case.hpp"
#include "dem/case/case_error.hpp"
#include "dem/case/case_file.hpp"
#include "dem/io/run_driver.hpp"
#include "dem/io/run_reader.hpp"
#include "dem/simulation.hpp"

namespace {

std::atomic<bool> interrupted{false};
extern "C" void on_signal(int) { interrupted.store(true); }

constexpr int exit_interrupted = 130;
constexpr int exit_runtime = 1;
constexpr int exit_case = 2;
constexpr int exit_stopped = 75;

int report_error(const std::exception& e, int code) {
  std::fprintf(stderr, "ssdrag-dem: error: %s\n", e.what());
  return code;
}

/// A check of an integer >= `least` written as digits (an unsigned option took -1 as 2^64 - 1, and "5.0"
/// passed a check to fail in CLI11's conversion), worded "-1 windows must be an integer >= 0".
CLI::Validator at_least(const std::string& unit, std::uint64_t least) {
  return CLI::Validator(
      [unit, least](std::string& in) -> std::string {
        const bool digits = !in.empty() && in.size() <= 18 && in.find_first_not_of("0123456789") == std::string::npos;
        if (digits && std::stoull(in) >= least) return {};
        return in + (unit.empty() ? "" : " " + unit) + " must be an integer >= " + std::to_string(least);
      },
      "INT>=" + std::to_string(least));
}

/// A check of a number > 0 (an integer >= 1 if `integer`), worded "-1 s must be > 0": CLI11's PositiveNumber
/// says "Value -1 not in range 0.000000 to 1797693134862315..." with the largest double in full.
CLI::Validator positive(const std::string& unit, bool integer = false) {
  if (integer) return at_least(unit, 1);
  return CLI::Validator(
      [unit](std::string& in) -> std::string {
        char* end = nullptr;
        const double v = std::strtod(in.c_str(), &end);
        const bool number = end != in.c_str() && *end == '\0';
        if (number && std::isfinite(v) && v > 0.0) return {};
        return in + (unit.empty() ? "" : " " + unit) + " must be > 0";
      },
      "NUMBER>0");
}

/// The CVs of a case 0.9 times its stream's width or wider, or "" (the stream does not fill them; the shipped fit
/// specs' exclude.max_edge_over_stream_width = 0.9 leaves such CVs out of a fit, as ssdrag-calibrate's rule does).
std::string cvs_wider_than_the_stream(const ssdrag::dem::CaseSpec& c, const ssdrag::dem::averaging::Config& cfg) {
  if (!c.stream) return {};
  constexpr double shipped_limit = 0.9;  // data/campaigns/*/fit.toml
  const std::vector<double> edges = cfg.edges_m();
  std::string wider;
  for (std::size_t m = 0; m < edges.size(); ++m) {
    if (!(edges[m] > shipped_limit * c.stream->width_m)) continue;
    char buf[96];
    std::snprintf(buf, sizeof buf, "%s%.6g (%.4g mm)", wider.empty() ? "" : ", ", cfg.options.edges[m], edges[m] * 1e3);
    wider += buf;
  }
  if (wider.empty()) return {};
  char width[48];
  std::snprintf(width, sizeof width, "%.4g mm", c.stream->width_m * 1e3);
  return "CV edges " + wider + " (x (d_s + d_b)) are wider than 0.9 x the stream (stream.width = " + width +
         "): the stream does not fill those CVs, so their omega is not that of a uniform stream (the shipped fit "
         "specs leave them out: exclude.max_edge_over_stream_width = 0.9)";
}

int info(const std::string& path) {
  const ssdrag::dem::io::RunReader r(path);
  std::printf("%s\n  software: %s\n  created: %s\n  case file: %s\n", path.c_str(),
              r.string_attribute("/", "software_version").c_str(), r.string_attribute("/", "created").c_str(),
              r.string_attribute("/", "case_file").c_str());
  for (const std::string& ds : r.datasets("/")) {
    std::string shape;
    for (const std::size_t d : r.dims(ds)) shape += (shape.empty() ? "" : " x ") + std::to_string(d);
    std::printf("  %-40s [%s]\n", ds.c_str(), shape.empty() ? "scalar" : shape.c_str());
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"ssdrag-dem: the internal DEM of ssdrag (stream of small spheres past fixed big ones); case files "
               "are TOML in SI units (m, s, kg, Pa; keys in dem/README.md)"};
  // At most one command: a missing one is reported after parsing with the list of commands, as the other two
  // programs do (CLI11's own "A subcommand is required" names none).
  app.require_subcommand(0, 1);
  app.set_version_flag("--version", ssdrag::dem::io::software_version());

  ssdrag::dem::io::RunOptions run_opts;
  run_opts.threads = omp_get_max_threads();
  run_opts.engine = ssdrag::dem::io::Engine::fast;
  std::string progress = "auto";
  bool quiet = false;
  std::uint64_t checkpoint_every = 0;
  CLI::App* run = app.add_subcommand("run", "run a case file (TOML, SI units) and write the run file (HDF5) and its "
                                            "XDMF file");
  run->add_option("case", run_opts.case_path, "case file (TOML, SI units: m, s, kg, Pa)")->required();
  run->add_option("-o,--output", run_opts.output_path, "run file to write (HDF5), e.g. run.h5")->required();
  run->add_option("--threads", run_opts.threads, "threads (default: OMP_NUM_THREADS or all cores); 2 or more also "
                                                 "average the CV samples on a thread of their own while the DEM "
                                                 "steps; the run file is the same for 1 and 2")
      ->check(CLI::Range(1, 1024));
  run->add_flag("--resume", run_opts.resume, "continue an interrupted run from its last checkpoint");
  run->add_option("--engine", run_opts.engine,
                  "fast (default; issue 6: skips free flight and the co-moving stream) or reference (the "
                  "straightforward path); both give bit-identical results")
      ->transform(CLI::CheckedTransformer(std::map<std::string, ssdrag::dem::io::Engine>{
          {"fast", ssdrag::dem::io::Engine::fast}, {"reference", ssdrag::dem::io::Engine::reference}}))
      ->default_str("fast");
  run->add_option("--checkpoint-every", checkpoint_every, "steps between checkpoints (overrides output.checkpoint_every)")
      ->check(positive("steps", true));
  run->add_option("--progress", progress, "progress display: auto (a redrawn line on a terminal, periodic lines "
                                          "otherwise), tty, plain, none")
      ->check(CLI::IsMember({"auto", "tty", "plain", "none"}));
  run->add_flag("-q,--quiet", quiet, "no case summary, no progress");
  bool no_averaging = false;
  run->add_flag("--no-averaging", no_averaging, "skip the on-the-fly averaging even if the case has [averaging]");
  run->add_option("--stop-after-steps", run_opts.stop_after_steps,
                  "testing: stop as if killed after this many steps (exit code 75)")
      ->group("");  // hidden

  std::string check_case;
  int check_threads = 1;
  CLI::App* check = app.add_subcommand("check", "validate a case file (TOML, SI units) and print particle count, "
                                                "contact time, time-step check and memory estimate");
  check->add_option("case", check_case, "case file (TOML, SI units: m, s, kg, Pa)")->required();
  check->add_option("--threads", check_threads, "threads to build the case with (stream placement; default 1)")
      ->check(CLI::Range(1, 1024));

  // ssdrag-dem average: the averaging of issue 4 recomputed from a finished run file (docs/averaging.md).
  std::string avg_path, avg_out, avg_norm, avg_source = "auto";
  double avg_window = 0.0, avg_tol = 0.0;
  std::vector<double> avg_edges;
  std::uint64_t avg_sample_every = 0, avg_trim = 0, avg_block_min = 0;
  CLI::App* average = app.add_subcommand("average", "recompute the averaging (control volumes, windows, omega) from "
                                                    "a run file without rerunning the DEM");
  average->add_option("run", avg_path, "run file (HDF5)")->required();
  CLI::Option* o_window = average->add_option("--window", avg_window, "time window D_t [s]")->check(positive("s"));
  CLI::Option* o_edges = average->add_option("--edges", avg_edges, "CV edges in units of d_s + d_b, e.g. 1,1.5,2")
                             ->delimiter(',');
  CLI::Option* o_every = average->add_option("--sample-every", avg_sample_every, "steps between CV samples")
                             ->check(positive("steps", true));
  CLI::Option* o_norm = average->add_option("--normalization", avg_norm, "force normalisation: volume or contacts")
                            ->check(CLI::IsMember({"volume", "contacts"}));
  CLI::Option* o_tol = average->add_option("--steady-tolerance", avg_tol,
                                           "relative steady-period tolerance: a window is steady when alpha_s of the "
                                           "largest CV is within this fraction of its plateau (0.1 = 10 %)")
                           ->check(positive(""));
  CLI::Option* o_trim = average->add_option("--steady-trim", avg_trim, "windows dropped at each end of the steady run")
                            ->check(at_least("windows", 0));
  CLI::Option* o_block = average->add_option("--block-min", avg_block_min, "fewest blocks in block averaging (>= 2)")
                             ->check(at_least("blocks", 2));
  average->add_option("--source", avg_source, "CV fields from: auto, samples (/cv_samples), snapshots")
      ->check(CLI::IsMember({"auto", "samples", "snapshots"}));
  average->add_option("-o,--output", avg_out, "write a copy with the new averaging here instead of in place");

  std::string info_path;
  CLI::App* info_cmd = app.add_subcommand("info", "list the contents of a run file");
  info_cmd->add_option("run", info_path, "run file (HDF5)")->required();

  if (ssdrag::apps::reject_unknown_command(app, "ssdrag-dem", argc, argv)) return exit_case;
  try {
    app.parse(argc, argv);
    if (app.get_subcommands().empty()) throw CLI::RequiredError("a command (run, check, average, info)");
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);  // prints the help, the version or the error
    return code == 0 ? 0 : exit_case;
  }

  try {
    if (*check) {
      const ssdrag::dem::CaseSpec c = ssdrag::dem::load_case(check_case);
      const ssdrag::dem::TimeStepCheck t = ssdrag::dem::check_time_step(c);
      if (!t.ok) throw ssdrag::dem::CaseError(t.message);
      // A relaxed stream is placed without its Monte Carlo sweeps: they only move spheres that stay apart, so
      // whether the case can be placed is known without them (~6 s of ~8 at 165,000 spheres).
      ssdrag::dem::CaseSpec placeable = c;
      if (placeable.stream) placeable.stream->sweeps = 0;
      const ssdrag::dem::BuiltCase b = ssdrag::dem::build_case(placeable, check_threads);
      ssdrag::dem::io::print_case_summary(stdout, c, b);
      const ssdrag::dem::Simulation sim(b.setup);  // the engine's own checks of the setup
      const auto averaging = ssdrag::dem::apps::AveragingObserver::for_case(c, 1);  // and the averaging's options
      if (averaging) {
        const ssdrag::dem::averaging::Config& cfg = averaging->config();
        std::printf("  averaging: on the fly during the run (see [averaging]): %llu windows of %g s = %llu steps "
                    "(rounded to whole time steps), CV samples every %llu steps\n",
                    static_cast<unsigned long long>(cfg.window_count()), cfg.options.window_s,
                    static_cast<unsigned long long>(cfg.window_steps()),
                    static_cast<unsigned long long>(cfg.options.sample_every));
        const std::string wider = cvs_wider_than_the_stream(c, cfg);
        if (!wider.empty()) std::printf("  note: %s\n", wider.c_str());
      }
      std::printf("ok: the engine accepts the setup (%zu particles)\n", sim.particle_count());
      return 0;
    }
    if (*info_cmd) return info(info_path);
    if (*average) {
      namespace av = ssdrag::dem::averaging;
      av::RecomputeOptions ro;
      if (*o_window) ro.window_s = avg_window;
      if (*o_edges) ro.edges = avg_edges;
      if (*o_every) ro.sample_every = avg_sample_every;
      if (*o_norm) ro.normalization = av::parse_normalization(avg_norm);
      if (*o_tol) ro.steady_tolerance = avg_tol;
      if (*o_trim) ro.steady_trim = avg_trim;
      if (*o_block) ro.block_min = avg_block_min;
      ro.source = avg_source == "samples"     ? av::SampleSource::samples
                  : avg_source == "snapshots" ? av::SampleSource::snapshots
                                              : av::SampleSource::automatic;
      ro.output = avg_out;
      ro.refuse_fallback_without_omega = true;  // an error, not a table of NaN with exit 0
      ro.named_as_flags = true;
      const av::RecomputeReport rep = av::recompute_from_run_file(avg_path, ro);
      const av::Results& r = rep.results;
      std::printf("%s: %zu windows of %llu steps, %llu CV samples from %s\n", avg_out.empty() ? avg_path.c_str() : avg_out.c_str(),
                  r.windows, static_cast<unsigned long long>(r.window_steps), static_cast<unsigned long long>(rep.samples),
                  rep.source.c_str());
      std::printf("  %-10s %-8s %-22s %s\n", "L/(ds+db)", "steady", "omega (steady mean)", "<alpha_s>");
      for (std::size_t m = 0; m < r.cvs; ++m) {
        std::printf("  %-10.3g %-8llu %9.4g +- %-9.3g %.4g\n", r.edge_rel[m],
                    static_cast<unsigned long long>(r.steady_windows[m]), r.omega_mean[m], r.omega_sem[m],
                    r.alpha_s_mean[m]);
      }
      for (const std::string& n : rep.notes) std::printf("  note: %s\n", n.c_str());
      return 0;
    }
    if (*run) {
      if (checkpoint_every > 0) run_opts.checkpoint_every = checkpoint_every;
      using ssdrag::dem::io::ProgressMode;
      run_opts.progress = progress == "tty"     ? ProgressMode::terminal
                          : progress == "plain" ? ProgressMode::plain
                          : progress == "none"  ? ProgressMode::none
                                                : ProgressMode::automatic;
      if (quiet) {
        run_opts.log = nullptr;
        run_opts.progress = ProgressMode::none;
      }
      // The averaging (issue 4) follows the run when the case asks for it; its options are checked here,
      // before any file is created.
      std::optional<ssdrag::dem::apps::AveragingObserver> averaging;
      if (!no_averaging)
        averaging = ssdrag::dem::apps::AveragingObserver::for_case(ssdrag::dem::load_case(run_opts.case_path),
                                                                   run_opts.threads);
      if (averaging) run_opts.observers.push_back(&*averaging);
      // Ctrl-C / SIGTERM: finish the step, write a checkpoint, exit; --resume continues.
      static_assert(std::atomic<bool>::is_always_lock_free);
      run_opts.interrupt = &interrupted;
      std::signal(SIGINT, on_signal);
      std::signal(SIGTERM, on_signal);
      const auto rep = ssdrag::dem::io::run_case(run_opts);
      if (rep.result == ssdrag::dem::io::RunResult::interrupted) {
        std::fprintf(stderr, "ssdrag-dem: interrupted after step %llu; a checkpoint was written: continue with --resume\n",
                     static_cast<unsigned long long>(rep.last_step));
        return exit_interrupted;
      }
      if (rep.result == ssdrag::dem::io::RunResult::stopped) {
        std::fprintf(stderr, "ssdrag-dem: stopped after step %llu as asked (--stop-after-steps); continue with --resume\n",
                     static_cast<unsigned long long>(rep.last_step));
        std::fflush(stdout);
        std::_Exit(exit_stopped);  // like a kill: no further cleanup
      }
      return 0;
    }
  } catch (const ssdrag::dem::CaseError& e) {
    return report_error(e, exit_case);
  } catch (const ssdrag::InvalidArgument& e) {
    return report_error(e, exit_case);
  } catch (const std::exception& e) {
    return report_error(e, exit_runtime);
  }
  return 0;
}
