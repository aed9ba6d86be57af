#pragma once
/// \file run_driver.hpp
/// \brief One DEM run from a case file to a run file: the loop behind `ssdrag-dem run`, with checkpoints,
/// resume and progress. Library code: never exits; errors are exceptions (CaseError, RunFileError,
/// ssdrag::InvalidArgument from the engine).
#include <atomic>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "dem/case/build_case.hpp"
#include "dem/case/case_spec.hpp"
#include "dem/io/progress.hpp"
#include "dem/simulation.hpp"

namespace ssdrag::dem::io {

/// Which engine advances the run. Both give bit-identical results (tests/dem/fast/); `fast` (issue 6) skips
/// the work whose result is known to be zero (free flight, the co-moving stream).
enum class Engine { reference, fast };

/// What observers see of the engine, whichever engine runs.
class EngineView {
 public:
  virtual ~EngineView() = default;
  [[nodiscard]] virtual std::uint64_t step_count() const = 0;
  [[nodiscard]] virtual double time_s() const = 0;
  [[nodiscard]] virtual std::size_t fixed_count() const = 0;
  [[nodiscard]] virtual Vec3 fixed_force_N(std::size_t k) const = 0;
  [[nodiscard]] virtual std::size_t fixed_contacts(std::size_t k) const = 0;
  [[nodiscard]] virtual ParticleState particles() const = 0;
  /// The particles whose sphere may reach into the cube of half-edge half_m around centre (every particle with
  /// max |x - centre| < half_m + R, possibly a few more), in the order of particles(). What a sampler of
  /// control volumes needs; the fast engine finds them without bringing the whole stream up to date.
  [[nodiscard]] virtual ParticleState particles_near(const Vec3& centre, double half_m) const = 0;
  /// The same into `out` (its arrays resized; the fast engine keeps their capacity: no allocation per sample).
  virtual void particles_near(const Vec3& centre, double half_m, ParticleState& out) const {
    out = particles_near(centre, half_m);
  }
  /// The same sample for another thread: a function that gives what particles_near gives now, when called
  /// later, while the run goes on (call each once, in the order they were made, one at a time). By default the
  /// sample is taken now; the fast engine leaves most of a large cube's work to the function
  /// (FastSimulation::particles_near_later).
  [[nodiscard]] virtual std::function<ParticleState()> particles_near_later(const Vec3& centre, double half_m) const {
    return [taken = std::make_shared<const ParticleState>(particles_near(centre, half_m))] { return *taken; };
  }
  /// true: particles_near_later leaves most of a sample's work to its function (worth handing to a thread).
  [[nodiscard]] virtual bool samples_later() const { return false; }
};

/// Something that follows a run step by step and writes its results into the same run file (the on-the-fly
/// averaging of issue 4). Its state goes into every checkpoint under name(), so a resumed run continues it.
class RunObserver {
 public:
  virtual ~RunObserver() = default;
  /// Checkpoint section name (unique among the observers).
  [[nodiscard]] virtual std::string name() const = 0;
  /// Called once before the first step of a fresh run (not on resume: restore() is called instead).
  virtual void start(const CaseSpec& c, const BuiltCase& b, const EngineView& sim) = 0;
  /// Called after every step, after the run writer has recorded the step.
  virtual void after_step(std::uint64_t step, const EngineView& sim) = 0;
  /// State for a checkpoint, and its restoration on resume.
  [[nodiscard]] virtual std::vector<std::byte> save() const = 0;
  virtual void restore(const std::vector<std::byte>& state) = 0;
  /// Writes its datasets into the run file (an open HDF5 file id, hid_t) before it is closed.
  virtual void write(std::int64_t h5_file) = 0;
};

struct RunOptions {
  std::string case_path;
  std::string output_path;
  int threads = 1;
  Engine engine = Engine::reference;
  /// Continue from OUT.spool/checkpoint.bin if there is one (else start afresh, with a note).
  bool resume = false;
  /// Tests: stop after this many steps in total as if killed (spool left unsynced, no run file). 0: never.
  std::uint64_t stop_after_steps = 0;
  /// Overrides output.checkpoint_every.
  std::optional<std::uint64_t> checkpoint_every;
  ProgressMode progress = ProgressMode::automatic;
  std::FILE* log = stdout;          ///< case summary and notes (nullptr: silent)
  std::FILE* progress_out = stderr;
  /// Set (e.g. by a SIGINT/SIGTERM handler) to stop cleanly: a checkpoint is written after the current step
  /// and run_case returns RunResult::interrupted. nullptr: never.
  const std::atomic<bool>* interrupt = nullptr;
  /// Followers of the run (not owned); see RunObserver.
  std::vector<RunObserver*> observers;
};

/// completed: the run file is written; stopped: --stop-after-steps (as if killed); interrupted: `interrupt` was
/// set, a checkpoint was written, continue with resume.
enum class RunResult { completed, stopped, interrupted };

struct RunReport {
  RunResult result = RunResult::completed;
  std::uint64_t first_step = 0;  ///< 0, or the step resumed from
  std::uint64_t last_step = 0;
  double wall_s = 0.0;
  std::uint64_t particles = 0;   ///< at the start
};

/// The version string stored in run files.
[[nodiscard]] std::string software_version();

/// Prints what `ssdrag-dem check` prints: particle counts, achieved fraction, contact time and step check,
/// steps, removal box, memory estimate.
void print_case_summary(std::FILE* out, const CaseSpec& c, const BuiltCase& b);

/// Runs (or resumes) the case. The run file appears only when the run completes.
RunReport run_case(const RunOptions& options);

}  // namespace ssdrag::dem::io
