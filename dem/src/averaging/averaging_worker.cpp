/// \file averaging_worker.cpp
/// \brief The averager on its own thread (see averaging_worker.hpp): a FIFO of jobs, each the steps recorded
/// since the previous one and possibly a sample (a particle state, or sums the run loop computed), applied in
/// order.
#include "dem/averaging/averaging_worker.hpp"

#include <algorithm>
#include <utility>

namespace ssdrag::dem::averaging {

AveragingWorker::AveragingWorker(Averager& averager, std::size_t max_pending_samples)
    : averager_(averager), max_pending_(max_pending_samples), thread_([this] { work(); }) {}

AveragingWorker::~AveragingWorker() {
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
  }
  work_ready_.notify_one();
  thread_.join();
}

void AveragingWorker::add_step(std::uint64_t step, const Vec3& big_force_N, std::size_t big_contacts) {
  steps_.push_back({step, big_force_N, big_contacts});
}

std::vector<AveragingWorker::StepRecord> AveragingWorker::take_steps() {
  std::vector<StepRecord> taken = std::move(steps_);
  steps_.clear();  // a moved-from vector is valid but unspecified
  return taken;
}

void AveragingWorker::rethrow_if_failed() {
  std::lock_guard lock(mutex_);
  if (error_ != nullptr) std::rethrow_exception(error_);
}

void AveragingWorker::add_sample(std::uint64_t step, ParticleState particles) {
  rethrow_if_failed();
  Job job;
  job.sample_step = step;
  bool worker_behind = true;
  {
    std::lock_guard lock(mutex_);
    worker_behind = pending_samples_ >= max_pending_;
  }
  if (worker_behind) {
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
  rethrow_if_failed();
  Job job;
  job.sample_step = step;
  job.kind = Sample::later;
  job.take = std::move(take);
  {
    std::unique_lock lock(mutex_);
    progress_.wait(lock, [this] { return pending_samples_ < std::max<std::size_t>(max_pending_, 1) || error_ != nullptr; });
  }
  job.steps = take_steps();
  hand_over(std::move(job));
}

void AveragingWorker::drain() {
  if (!steps_.empty()) {
    Job job;
    job.steps = take_steps();
    hand_over(std::move(job));
  }
  work_ready_.notify_one();  // samples may be queued without a wake-up (hand_over)
  std::unique_lock lock(mutex_);
  progress_.wait(lock, [this] { return (queue_.empty() && !busy_) || error_ != nullptr; });
  if (error_ != nullptr) std::rethrow_exception(error_);
}

void AveragingWorker::hand_over(Job job) {
  bool wake = true;
  {
    std::lock_guard lock(mutex_);
    if (error_ != nullptr) std::rethrow_exception(error_);
    if (job.kind == Sample::particles || job.kind == Sample::later) ++pending_samples_;
    // Samples the worker takes itself wake it only once half its queue is full: waking a sleeping thread is a
    // system call (~10 us on this VM, measured as 2 % of a 2-thread run when woken for every sample).
    if (job.kind == Sample::later) wake = pending_samples_ >= std::max<std::size_t>(1, max_pending_ / 2);
    queue_.push_back(std::move(job));
  }
  if (wake) work_ready_.notify_one();
}

void AveragingWorker::work() {
  std::unique_lock lock(mutex_);
  for (;;) {
    work_ready_.wait(lock, [this] { return !queue_.empty() || stop_; });
    if (queue_.empty()) return;  // stop_ and nothing left
    Job job = std::move(queue_.front());
    queue_.pop_front();
    busy_ = true;
    const bool skip = error_ != nullptr;  // after an error nothing more is applied
    lock.unlock();
    std::exception_ptr failed;
    if (!skip) {
      try {
        for (const StepRecord& r : job.steps) averager_.add_step(r.step, r.force_N, r.contacts);
        if (job.kind == Sample::particles) averager_.add_sample(job.sample_step, job.particles);
        if (job.kind == Sample::later) averager_.add_sample(job.sample_step, job.take());
        if (job.kind == Sample::sums) averager_.add_sample_sums(job.sample_step, job.sums);
      } catch (...) {
        failed = std::current_exception();
      }
    }
    const bool had_particles = job.kind == Sample::particles || job.kind == Sample::later;
    job = Job{};  // free the sample outside the lock
    lock.lock();
    if (failed != nullptr && error_ == nullptr) error_ = failed;
    if (had_particles) --pending_samples_;
    busy_ = false;
    progress_.notify_all();
  }
}

}  // namespace ssdrag::dem::averaging
