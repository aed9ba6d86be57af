/// \file background_files.cpp
/// \brief Atomic file writes on a thread of their own (see background_files.hpp).
#include "dem/io/background_files.hpp"

#include "dem/io/bytes.hpp"

namespace ssdrag::dem::io {

BackgroundFiles::~BackgroundFiles() {
  if (!thread_.joinable()) return;
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
  }
  ready_.notify_one();
  thread_.join();
}

void BackgroundFiles::write(std::string path, std::function<std::vector<std::byte>()> make) {
  if (!threaded_) {
    write_file_atomically(path, make());
    return;
  }
  {
    std::unique_lock lock(mutex_);
    done_.wait(lock, [this] { return queue_.size() + (busy_ ? 1 : 0) < kMaxPending || error_ != nullptr; });
    if (error_ != nullptr) std::rethrow_exception(error_);
    queue_.push_back({std::move(path), std::move(make)});
  }
  if (!thread_.joinable()) thread_ = std::thread([this] { work(); });
  ready_.notify_one();
}

void BackgroundFiles::wait() {
  std::unique_lock lock(mutex_);
  done_.wait(lock, [this] { return (queue_.empty() && !busy_) || error_ != nullptr; });
  if (error_ != nullptr) std::rethrow_exception(error_);
}

void BackgroundFiles::work() {
  std::unique_lock lock(mutex_);
  for (;;) {
    ready_.wait(lock, [this] { return !queue_.empty() || stop_; });
    if (queue_.empty()) return;  // stop_ and nothing left
    File f = std::move(queue_.front());
    queue_.pop_front();
    busy_ = true;
    const bool skip = error_ != nullptr;  // after an error nothing more is written
    lock.unlock();
    std::exception_ptr failed;
    if (!skip) {
      try {
        write_file_atomically(f.path, f.make());
      } catch (...) {
        failed = std::current_exception();
      }
    }
    f = File{};  // free the bytes' source outside the lock
    lock.lock();
    if (failed != nullptr && error_ == nullptr) error_ = failed;
    busy_ = false;
    done_.notify_all();
  }
}

}  // namespace ssdrag::dem::io
