#pragma once
/// \file averaging_worker.hpp
/// \brief The averager on a thread of its own: the run loop hands it the big particle's force every step and
/// the particles near the CVs every `sample_every` steps, and goes on stepping while the worker computes the
/// sphere-cube volumes of the sample (most of a sample's cost). When the worker falls behind (it holds
/// `max_pending_samples` samples, the one in progress included), the run loop computes the next sample's sums
/// itself and hands over only the sums, so the two threads share the averaging whichever is the slower. A
/// sample the worker takes itself (add_sample_later: a function it calls, which gives the particles) cannot be
/// shared that way: the run loop waits for room instead. Everything is applied in the
/// order of the calls, each sample's sums by the same code: the averager ends in the state the same calls made
/// serially give, bit for bit.
///
/// Use from the run loop (one thread; `averager` must not be touched while the worker holds it):
///   AveragingWorker w(averager);
///   w.add_step(s, force, contacts);  if (averager.sample_due(s)) w.add_sample(s, sim.particles_near(...));
///   (or w.add_sample_later(s, sim.particles_near_later(...)): the worker takes the sample too)
///   w.drain();  // before averager.save_state(), write(), results(): waits until every call has been applied
/// Memory stays bounded: at most max_pending_samples particle states (~1 MB each for the paper's largest CV)
/// or sample functions wait; the run loop blocks on a full queue only for the latter.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <vector>

#include "dem/averaging/averager.hpp"
#include "dem/detail/ordered_worker.hpp"
#include "dem/simulation.hpp"
#include "dem/vec3.hpp"

namespace ssdrag::dem::averaging {

class AveragingWorker {
 public:
  /// max_pending_samples = 0: the run loop computes every sample's sums (the worker only applies them).
  /// The thread starts with the first hand-over; destroying the worker finishes what was handed over (errors
  /// are dropped there: call drain() to see them).
  explicit AveragingWorker(Averager& averager, std::size_t max_pending_samples = 2)
      : averager_(averager), max_pending_(max_pending_samples) {}

  /// Averager::add_step, recorded (no synchronisation; handed over with the next sample or drain()).
  void add_step(std::uint64_t step, const Vec3& big_force_N, std::size_t big_contacts);
  /// Averager::add_sample, applied after the steps recorded so far: queued for the worker, or (worker
  /// behind) its sums computed here. Rethrows an exception the worker met since the last call.
  void add_sample(std::uint64_t step, ParticleState particles);
  /// The same with a sample the worker takes itself (EngineView::particles_near_later, for an engine that
  /// leaves most of a sample's work to it): queued, after waiting while the worker holds max_pending_samples
  /// (the caller cannot take such a sample itself: the functions must run in order, on one thread).
  void add_sample_later(std::uint64_t step, std::function<ParticleState()> take);
  /// Waits until every call handed over has been applied to the averager; rethrows the worker's first
  /// exception (later calls are not applied after one).
  void drain();
  /// Samples whose sums the run loop computed itself (the worker was behind).
  [[nodiscard]] std::size_t samples_computed_by_caller() const { return computed_by_caller_; }

 private:
  struct StepRecord {
    std::uint64_t step;
    Vec3 force_N;
    std::size_t contacts;
  };
  enum class Sample { none, particles, later, sums };
  struct Job {
    std::vector<StepRecord> steps;
    Sample kind = Sample::none;
    std::uint64_t sample_step = 0;
    ParticleState particles;    ///< kind == particles: the worker computes the sums
    std::function<ParticleState()> take;  ///< kind == later: the worker takes the sample, then the sums
    std::vector<double> sums;   ///< kind == sums: computed by the run loop
  };
  std::vector<StepRecord> take_steps();  ///< the steps recorded since the last hand-over
  /// Queues job (a sample job is counted: the queue bound) for the thread, which applies it to the averager.
  void hand_over(Job job, std::size_t wake_at = 0);
  void apply(Job& job);

  Averager& averager_;
  std::size_t max_pending_;
  std::size_t computed_by_caller_ = 0;
  std::vector<StepRecord> steps_;  ///< recorded by the run loop since the last hand-over
  detail::OrderedWorker worker_;   ///< last: its thread (applying jobs) ends before the members above go
};

}  // namespace ssdrag::dem::averaging
