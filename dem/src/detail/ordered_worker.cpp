/// \file ordered_worker.cpp
/// \brief Tasks run in order on one thread (see ordered_worker.hpp).
#include "dem/detail/ordered_worker.hpp"

#include <utility>

namespace ssdrag::dem::detail {

OrderedWorker::~OrderedWorker() {
  if (!thread_.joinable()) return;
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
  }
  ready_.notify_one();
  thread_.join();
}

void OrderedWorker::push(std::function<void()> task, bool counted, std::size_t wake_at) {
  bool wake = true;
  {
    std::lock_guard lock(mutex_);
    if (error_ != nullptr) std::rethrow_exception(error_);
    if (counted) ++pending_;
    if (wake_at > 0) wake = pending_ >= wake_at;
    unwoken_ = !wake;
    queue_.push_back({std::move(task), counted});
  }
  if (!thread_.joinable()) thread_ = std::thread([this] { work(); });
  if (wake) ready_.notify_one();
}

void OrderedWorker::wait_below(std::size_t limit) {
  std::unique_lock lock(mutex_);
  done_.wait(lock, [&] { return pending_ < (limit > 0 ? limit : 1) || error_ != nullptr; });
  if (error_ != nullptr) std::rethrow_exception(error_);
}

void OrderedWorker::wait() {
  std::unique_lock lock(mutex_);
  // Tasks may be queued without a wake-up (push's wake_at). Only then: waking an idle worker for nothing is a
  // system call and two context switches (the fast engine waits for its build ahead at every epoch build).
  if (unwoken_) {
    unwoken_ = false;
    ready_.notify_one();
  }
  done_.wait(lock, [this] { return (queue_.empty() && !busy_) || error_ != nullptr; });
  if (error_ != nullptr) std::rethrow_exception(error_);
}

void OrderedWorker::rethrow_if_failed() {
  std::lock_guard lock(mutex_);
  if (error_ != nullptr) std::rethrow_exception(error_);
}

std::size_t OrderedWorker::pending() {
  std::lock_guard lock(mutex_);
  return pending_;
}

void OrderedWorker::work() {
  std::unique_lock lock(mutex_);
  for (;;) {
    ready_.wait(lock, [this] { return !queue_.empty() || stop_; });
    if (queue_.empty()) return;  // stop_ and nothing left
    Task task = std::move(queue_.front());
    queue_.pop_front();
    busy_ = true;
    const bool skip = error_ != nullptr;  // after an error nothing more is run
    lock.unlock();
    std::exception_ptr failed;
    if (!skip) {
      try {
        task.run();
      } catch (...) {
        failed = std::current_exception();
      }
    }
    task.run = nullptr;  // free what the task holds outside the lock
    lock.lock();
    if (failed != nullptr && error_ == nullptr) error_ = failed;
    if (task.counted) --pending_;
    busy_ = false;
    done_.notify_all();
  }
}

}  // namespace ssdrag::dem::detail
