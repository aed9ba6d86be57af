/// \file run_driver.cpp
/// \brief The run loop: build the case, start or resume, step, record, checkpoint, finish the run file.
#include "dem/io/run_driver.hpp"

#include "dem/fast/fast_simulation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <memory>
#include <vector>

#include "dem/case/case_error.hpp"
#include "dem/case/case_file.hpp"
#include "dem/io/bytes.hpp"
#include "dem/io/checkpoint.hpp"
#include "dem/io/run_writer.hpp"
#include "dem/simulation.hpp"

#include "ssdrag/detail/atomic_file.hpp"
#include "ssdrag/error.hpp"

#if __has_include("ssdrag/version.hpp")
#include "ssdrag/version.hpp"
#define SSDRAG_DEM_HAVE_VERSION_HPP 1
#endif

namespace ssdrag::dem::io {

std::string software_version() {
#if defined(SSDRAG_DEM_HAVE_VERSION_HPP)
  return std::string("ssdrag ") + std::string(ssdrag::version_string);
#elif defined(SSDRAG_DEM_VERSION)
  return std::string("ssdrag ") + SSDRAG_DEM_VERSION;
#else
  return "ssdrag (unknown version)";
#endif
}

namespace {

std::string g(double v, int digits = 4) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}
std::string vec(const Vec3& v) {
  std::string s(1, '[');
  s += g(v.x);
  s += ", ";
  s += g(v.y);
  s += ", ";
  s += g(v.z);
  s += ']';
  return s;
}

}  // namespace

void print_case_summary(std::FILE* out, const CaseSpec& c, const BuiltCase& b) {
  if (out == nullptr) return;
  const std::size_t n = b.setup.particles.size();
  std::fprintf(out, "case %s\n", c.file.c_str());
  std::fprintf(out, "  particles: %zu (fixed %zu, explicit %zu, stream %llu)\n", n, b.fixed_ids.size(),
               c.particles.size(), static_cast<unsigned long long>(b.stream_count));
  if (c.stream) {
    const Vec3 e = b.stream_hi_m - b.stream_lo_m;
    const std::string how = c.stream->placement == StreamSpec::Placement::relaxed
                                ? ", relaxed, " + std::to_string(c.stream->sweeps) + " Monte Carlo sweeps"
                                : std::string();
    std::fprintf(out, "  stream: box %s x %s x %s m from z = %s m, target solid fraction %s, achieved %.6f (seed %llu%s)\n",
                 g(e.x).c_str(), g(e.y).c_str(), g(e.z).c_str(), g(b.stream_lo_m.z).c_str(),
                 g(c.stream->solid_fraction).c_str(), b.stream_achieved_fraction,
                 static_cast<unsigned long long>(c.stream->seed), how.c_str());
  }
  const TimeStepCheck& t = b.time_step;
  std::fprintf(out, "  contact time: %s s (Hertz, %s at the largest expected impact speed %s m/s)\n",
               g(t.contact_time_s).c_str(), t.pair.c_str(), g(t.impact_speed_m_s).c_str());
  std::fprintf(out, "  time step: %s s = contact time / %.1f (limit %s s = %s of the contact time): %s\n",
               g(c.time.step_s).c_str(), t.contact_time_s / c.time.step_s, g(t.allowed_step_s).c_str(),
               g(c.time.dt_fraction).c_str(), t.ok ? "ok" : "TOO LARGE");
  const std::uint64_t samples = (b.steps + c.output.force_every - 1) / c.output.force_every;
  std::fprintf(out, "  steps: %llu (end %s s), force samples %llu (every %llu steps), snapshots %zu\n",
               static_cast<unsigned long long>(b.steps), g(c.time.end_s).c_str(),
               static_cast<unsigned long long>(samples), static_cast<unsigned long long>(c.output.force_every),
               b.snapshot_steps.size());
  if (b.setup.bounds.hi.x < 1e299) {
    std::fprintf(out, "  removal box: %s .. %s m\n", vec(b.setup.bounds.lo).c_str(), vec(b.setup.bounds.hi).c_str());
  } else {
    std::fprintf(out, "  removal box: none (unbounded)\n");
  }
  const double snapshot_bytes = static_cast<double>(n) * 81.0 * static_cast<double>(b.snapshot_steps.size());
  const double force_bytes = static_cast<double>(samples) * 8.0 * static_cast<double>(1 + 4 * b.fixed_ids.size());
  // "~0 MiB" read as nothing: below 1 MiB in KiB
  const auto size = [](double bytes) {
    char buf[32];
    if (bytes < 1024.0 * 1024.0) {
      std::snprintf(buf, sizeof buf, "~%.0f KiB", std::max(1.0, bytes / 1024.0));
    } else {
      std::snprintf(buf, sizeof buf, "~%.0f MiB", bytes / (1024.0 * 1024.0));
    }
    return std::string(buf);
  };
  std::fprintf(out, "  memory estimate: %s; run file %s before compression\n",
               size(estimate_memory_bytes(n)).c_str(), size(snapshot_bytes + force_bytes).c_str());
  // stdout to a file is block-buffered: without this a killed run's log would not even hold its summary.
  std::fflush(out);
}

namespace {

/// The particles of `all` that may reach into the cube (see EngineView::particles_near), in order.
ParticleState near_subset(const ParticleState& all, const Vec3& centre, double half_m) {
  ParticleState out;
  for (std::size_t i = 0; i < all.id.size(); ++i) {
    const Vec3 d = all.position_m[i] - centre;
    if (std::max({std::abs(d.x), std::abs(d.y), std::abs(d.z)}) >= half_m + 0.5 * all.diameter_m[i]) continue;
    out.id.push_back(all.id[i]);
    out.material.push_back(all.material[i]);
    out.diameter_m.push_back(all.diameter_m[i]);
    out.density_kg_m3.push_back(all.density_kg_m3[i]);
    out.fixed.push_back(all.fixed[i]);
    out.position_m.push_back(all.position_m[i]);
    out.velocity_m_s.push_back(all.velocity_m_s[i]);
    out.angular_velocity_rad_s.push_back(all.angular_velocity_rad_s[i]);
  }
  return out;
}

/// What -o names must be writable as a file and must not be an input: refused before the run (a directory
/// was found only at the final rename, after the whole run; the case file itself was overwritten silently).
void check_output_paths(const std::string& requested, const RunPaths& paths, const std::string& case_path) {
  namespace fs = std::filesystem;
  for (const std::string& out : {paths.output, paths.xdmf, paths.partial}) {
    std::error_code ec;
    const fs::file_status st = fs::status(out, ec);
    // a device, FIFO or socket, or a file its user may not write: the final rename would replace it by the run
    // file (-o /dev/null did)
    if (const ssdrag::detail::OutputTarget t = ssdrag::detail::output_target(out);
        !t.refusal.empty() && !fs::is_directory(st)) {
      const bool the_output = out == paths.output;  // named as given: "-o n.h5 leads to '/dev/null', ..."
      const ssdrag::detail::OutputTarget named = the_output ? ssdrag::detail::output_target(requested) : t;
      throw ssdrag::InvalidArgument("-o/--output: " + (the_output ? requested : out) + " " + named.refusal +
                                    (the_output ? "" : " (a file the run writes beside " + requested + ")"));
    }
    if (fs::is_directory(st)) {
      throw ssdrag::InvalidArgument("-o/--output: " + out + " is a directory" +
                                    (out == paths.output ? "; give the run file's path, e.g. " +
                                                               (fs::path(out) / "run.h5").string()
                                                         : " (a file the run writes beside " + paths.output + ")"));
    }
    if (fs::exists(st) && fs::equivalent(out, case_path, ec)) {
      throw ssdrag::InvalidArgument("-o/--output: " + out + " is the case file " + case_path +
                                    "; the run would overwrite it: give another path, e.g. run.h5");
    }
  }
}

/// EngineView over either engine.
template <class Sim>
class View final : public EngineView {
 public:
  explicit View(const Sim& sim) : sim_(sim) {}
  std::uint64_t step_count() const override { return sim_.step_count(); }
  double time_s() const override { return sim_.time_s(); }
  std::size_t fixed_count() const override { return sim_.fixed_count(); }
  Vec3 fixed_force_N(std::size_t k) const override { return sim_.fixed_force_N(k); }
  std::size_t fixed_contacts(std::size_t k) const override { return sim_.fixed_contacts(k); }
  ParticleState particles() const override { return sim_.particles(); }
  ParticleState particles_near(const Vec3& centre, double half_m) const override {
    if constexpr (requires { sim_.particles_near(centre, half_m); }) {
      return sim_.particles_near(centre, half_m);
    } else {
      return near_subset(sim_.particles(), centre, half_m);
    }
  }
  void particles_near(const Vec3& centre, double half_m, ParticleState& out) const override {
    if constexpr (requires { sim_.particles_near(centre, half_m, out); }) {
      sim_.particles_near(centre, half_m, out);
    } else {
      out = particles_near(centre, half_m);
    }
  }
  std::function<ParticleState()> particles_near_later(const Vec3& centre, double half_m) const override {
    if constexpr (requires { sim_.particles_near_later(centre, half_m); }) {
      return sim_.particles_near_later(centre, half_m);
    } else {
      return EngineView::particles_near_later(centre, half_m);
    }
  }
  bool samples_later() const override { return requires { sim_.particles_near_later(Vec3{}, 0.0); }; }

 private:
  const Sim& sim_;
};

template <class Sim>
RunReport run_with(const RunOptions& o) {
  const auto wall0 = std::chrono::steady_clock::now();
  check_output_paths(o.output_path, RunPaths::for_output(o.output_path), o.case_path);
  const CaseSpec c = load_case(o.case_path);
  const BuiltCase b = build_case(c, o.threads);
  print_case_summary(o.log, c, b);

  const RunPaths paths = RunPaths::for_output(o.output_path);
  const std::size_t k = b.fixed_ids.size();
  // With two threads or more, snapshots and checkpoints are serialised and written on a thread of their own.
  RunWriter writer(paths, k, c.output.force_every, o.threads >= 2);
  const std::uint64_t checkpoint_every = o.checkpoint_every.value_or(c.output.checkpoint_every);
  const std::uint64_t case_hash = fnv1a64(c.text);

  std::optional<Sim> sim;
  std::string created = utc_now_iso8601();
  bool resumed = false;
  std::vector<std::pair<std::string, std::vector<std::byte>>> sections;
  if (o.resume && std::filesystem::exists(paths.checkpoint)) {
    Checkpoint ck = read_checkpoint(paths.checkpoint);
    if (ck.case_hash != case_hash) {
      // A usage error (exit 2 in ssdrag-dem), not a failure of the run.
      throw ssdrag::InvalidArgument(paths.checkpoint + ": this checkpoint belongs to a different case text than " +
                                    c.file + " (the case file changed since the run started); run without --resume "
                                    "to start over");
    }
    if (ck.threads != o.threads && o.log != nullptr) {
      std::fprintf(o.log, "note: the run was started with %d thread%s and resumes with %d: the results are not "
                          "guaranteed to be bit-identical to an uninterrupted run\n",
                   ck.threads, ck.threads == 1 ? "" : "s", o.threads);
    }
    sim.emplace(b.setup, ck.engine);
    writer.resume(ck.writer);
    created = ck.created_utc;
    sections = std::move(ck.sections);
    for (RunObserver* obs : o.observers) {
      const auto it = std::find_if(sections.begin(), sections.end(), [&](const auto& sec) { return sec.first == obs->name(); });
      if (it == sections.end()) {
        throw RunFileError(paths.checkpoint + ": holds no state of '" + obs->name() + "'; run without --resume to start over");
      }
      obs->restore(it->second);
      sections.erase(it);  // written afresh from the observer at every checkpoint
    }
    resumed = true;
    if (o.log != nullptr) {
      std::fprintf(o.log, "resuming from step %llu (t = %s s)\n", static_cast<unsigned long long>(sim->step_count()),
                   g(sim->time_s(), 6).c_str());
    }
  } else {
    if (o.log != nullptr && std::filesystem::exists(paths.checkpoint)) {
      std::fprintf(o.log, "note: discarding the checkpoint of an earlier interrupted run in %s (use --resume to "
                          "continue it)\n", paths.spool_dir.c_str());
    } else if (o.log != nullptr && o.resume) {
      std::fprintf(o.log, "note: no checkpoint in %s: starting from the beginning\n", paths.spool_dir.c_str());
    }
    sim.emplace(b.setup);  // the engine's own checks come before any file is created
    writer.start_fresh();
  }

  if (o.log != nullptr) std::fflush(o.log);  // the notes above, as the summary: in the log even if killed

  const View<Sim> view(*sim);
  RunReport report;
  report.first_step = sim->step_count();
  report.particles = b.setup.particles.size();
  const auto checkpoint = [&]() {
    writer.sync();
    Checkpoint ck;
    ck.case_hash = case_hash;
    ck.threads = o.threads;
    ck.created_utc = created;
    ck.engine = sim->state();
    ck.writer = writer.position();
    ck.sections = sections;
    for (const RunObserver* obs : o.observers) ck.sections.emplace_back(obs->name(), obs->save());
    // After the snapshots handed over before it (the writer keeps the order): never ahead of what it counts.
    writer.write_file(paths.checkpoint, [ck = std::make_shared<const Checkpoint>(std::move(ck))] {
      return serialize_checkpoint(*ck);
    });
  };

  std::size_t next_snapshot = static_cast<std::size_t>(writer.position().snapshots);
  const auto snapshots_due = [&](std::uint64_t step) {
    while (next_snapshot < b.snapshot_steps.size() && b.snapshot_steps[next_snapshot] == step) {
      writer.write_snapshot(step, sim->time_s(), sim->particles());
      ++next_snapshot;
    }
  };
  if (!resumed) {
    for (RunObserver* obs : o.observers) obs->start(c, b, view);
    snapshots_due(0);
    checkpoint();
  }

  Progress progress(report.first_step, b.steps, o.progress, o.progress_out);
  std::vector<Vec3> force(k);
  std::vector<std::size_t> contacts(k);
  for (std::uint64_t s = sim->step_count() + 1; s <= b.steps; ++s) {
    sim->step();
    for (std::size_t j = 0; j < k; ++j) {
      force[j] = sim->fixed_force_N(j);
      contacts[j] = sim->fixed_contacts(j);
    }
    writer.add_step(sim->time_s(), force, contacts);
    for (RunObserver* obs : o.observers) obs->after_step(s, view);
    snapshots_due(s);
    if (s == b.steps) writer.flush_interval(sim->time_s());
    if (s % checkpoint_every == 0 || s == b.steps) checkpoint();
    progress.update(s, sim->time_s());
    if (o.interrupt != nullptr && o.interrupt->load() && s != b.steps) {
      if (s % checkpoint_every != 0) checkpoint();
      writer.wait_for_files();  // the checkpoint is on disk before the run reports itself interrupted
      progress.finish(s, sim->time_s());
      report.result = RunResult::interrupted;
      report.last_step = s;
      report.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
      return report;
    }
    if (o.stop_after_steps != 0 && s == o.stop_after_steps && s != b.steps) {
      writer.abandon_as_if_killed();
      report.result = RunResult::stopped;
      report.last_step = s;
      report.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
      return report;
    }
  }
  progress.finish(sim->step_count(), sim->time_s());

  RunMetadata meta;
  meta.software_version = software_version();
  meta.case_text = c.text;
  meta.case_file = c.file;
  meta.created_utc = created;
  meta.threads = o.threads;
  meta.time_step_s = c.time.step_s;
  meta.steps = b.steps;
  meta.force_every = c.output.force_every;
  meta.fixed_names = b.fixed_names;
  meta.fixed_ids = b.fixed_ids;
  meta.initial_count = b.setup.particles.size();
  meta.stream_count = b.stream_count;
  meta.stream_target_fraction = b.stream_target_fraction;
  meta.stream_achieved_fraction = b.stream_achieved_fraction;
  RunTotals totals;
  totals.removed = sim->removed_count();
  totals.removed_momentum_kg_m_s = sim->removed_momentum_kg_m_s();
  totals.final_count = sim->particle_count();
  try {
    writer.finalize(meta, totals, [&o](std::int64_t file) {
      for (RunObserver* obs : o.observers) obs->write(file);
    });
  } catch (...) {
    std::error_code ec;
    std::filesystem::remove(paths.partial, ec);
    throw;
  }
  report.last_step = sim->step_count();
  report.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  if (o.log != nullptr) {
    std::fprintf(o.log, "wrote %s and %s: %llu steps in %.2f s wall, %llu particles removed\n", paths.output.c_str(),
                 paths.xdmf.c_str(), static_cast<unsigned long long>(report.last_step - report.first_step),
                 report.wall_s, static_cast<unsigned long long>(totals.removed));
  }
  return report;
}

}  // namespace

RunReport run_case(const RunOptions& o) {
  return o.engine == Engine::fast ? run_with<fast::FastSimulation>(o) : run_with<Simulation>(o);
}

}  // namespace ssdrag::dem::io
