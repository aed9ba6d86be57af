#pragma once
/// \file ordered_worker.hpp
/// \brief One thread that runs tasks in the order they were handed over: what the averaging worker
/// (averaging/averaging_worker.hpp) and the background file writer (io/background_files.hpp) are built on.
/// After a task throws, later tasks are dropped and the first error is kept; the owner's next call rethrows
/// it. "Counted" tasks (samples, files) are the ones whose number the owner bounds (wait_below, pending).
/// Use from one owner thread.
#include <condition_variable>
#include <cstddef>
#include <deque>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>

namespace ssdrag::dem::detail {

class OrderedWorker {
 public:
  OrderedWorker() = default;  ///< the thread starts with the first task
  /// Runs what was handed over (errors are dropped here: call wait() to see them), then joins.
  ~OrderedWorker();
  OrderedWorker(const OrderedWorker&) = delete;
  OrderedWorker& operator=(const OrderedWorker&) = delete;

  /// Queues `task` after everything handed over before; rethrows an earlier task's error. The thread is woken
  /// once `wake_at` counted tasks are pending (0: always): waking a sleeping thread is a system call, and
  /// wait() wakes it anyway.
  void push(std::function<void()> task, bool counted, std::size_t wake_at = 0);
  /// Waits until fewer than `limit` (>= 1) counted tasks are queued or running; rethrows a task's error.
  void wait_below(std::size_t limit);
  /// Waits until every task handed over has run; rethrows the first error.
  void wait();
  /// Rethrows the first error of a task, if any.
  void rethrow_if_failed();
  /// Counted tasks queued or running.
  [[nodiscard]] std::size_t pending();

 private:
  struct Task {
    std::function<void()> run;
    bool counted = false;
  };
  void work();

  std::mutex mutex_;
  std::condition_variable ready_, done_;
  std::deque<Task> queue_;
  std::size_t pending_ = 0;
  bool busy_ = false, stop_ = false;
  bool unwoken_ = false;  ///< tasks were queued without a wake-up (push's wake_at) since the last one
  std::exception_ptr error_;
  std::thread thread_;
};

}  // namespace ssdrag::dem::detail
