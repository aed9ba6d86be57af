/// \file averaging_worker.cpp
/// \brief The averager on its own thread (see averaging_worker.hpp): a FIFO of jobs, each the steps recorded
/// since the previous one and possibly a sample (a particle state, or sums the run loop computed), applied in
/// order.
#include "dem/averaging/averaging_worker.hpp"

#include <algorithm>
#include <memory>
#include <utility>

namespace ssdrag::dem::averaging {

void AveragingWorker::add_step(std::uint64_t step, const Vec3& big_force_N, std::size_t big_contacts) {
  steps_.push_back({step, big_force_N, big_contacts});
}

std::vector<AveragingWorker::StepRecord> AveragingWorker::take_steps() {
  std::vector<StepRecord> taken = std::move(steps_);
  steps_.clear();  // a moved-from vector is valid but unspecified
  return taken;
}

void AveragingWorker::add_sample(std::uint64_t step, ParticleState particles) {
  worker_.rethrow_if_failed();
  Job job;
  job.sample_step = step;
  if (worker_.pending() >= max_pending_) {
    // Averager::sample_sums reads only the configuration: safe while the worker feeds the averager.
    job.kind = Sample::sums;
    job.sums = averager_.sample_sums(particles);  // before the steps are taken: a throw here loses nothing
    ++computed_by_caller_;
  } else {
    job.kind = Sample::particles;
    job.particles = std::move(particles);
  }
  job.steps = take_steps();
  hand_over(std::move(job));
}

void AveragingWorker::add_sample_later(std::uint64_t step, std::function<ParticleState()> take) {
  worker_.rethrow_if_failed();
  Job job;
  job.sample_step = step;
  job.kind = Sample::later;
  job.take = std::move(take);
  worker_.wait_below(max_pending_);
  job.steps = take_steps();
  // Woken only once half its queue is full: waking a sleeping thread is a system call (~10 us on this VM,
  // measured as 2 % of a 2-thread run when woken for every sample).
  hand_over(std::move(job), std::max<std::size_t>(1, max_pending_ / 2));
}

void AveragingWorker::drain() {
  if (!steps_.empty()) {
    Job job;
    job.steps = take_steps();
    hand_over(std::move(job));
  }
  worker_.wait();
}

void AveragingWorker::hand_over(Job job, std::size_t wake_at) {
  const bool counted = job.kind == Sample::particles || job.kind == Sample::later;
  auto held = std::make_shared<Job>(std::move(job));
  worker_.push([this, held] { apply(*held); }, counted, wake_at);
}

void AveragingWorker::apply(Job& job) {
  for (const StepRecord& r : job.steps) averager_.add_step(r.step, r.force_N, r.contacts);
  if (job.kind == Sample::particles) averager_.add_sample(job.sample_step, job.particles);
  if (job.kind == Sample::later) averager_.add_sample(job.sample_step, job.take());
  if (job.kind == Sample::sums) averager_.add_sample_sums(job.sample_step, job.sums);
}

}  // namespace ssdrag::dem::averaging
