#pragma once
/// \file background_files.hpp
/// \brief Files written atomically (write_file_atomically: a temporary, fsync, rename) on a thread of their
/// own, in the order handed over, so the run loop steps on while a checkpoint or snapshot is serialised and
/// reaches the disk. What a crash leaves is what it left before: every file is either the old one or the new
/// one, and files reach the disk in the order they were handed over (a checkpoint is never on disk before
/// the snapshots it counts). Without a thread (one-thread runs) each file is written at once on the caller's.
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "dem/detail/ordered_worker.hpp"

namespace ssdrag::dem::io {

class BackgroundFiles {
 public:
  /// threaded: write on a thread of its own (started at the first write), else on the caller's.
  explicit BackgroundFiles(bool threaded) : threaded_(threaded) {}

  /// Writes make()'s bytes to `path`: after everything handed over before, on the thread (waiting while
  /// kMaxPending files are pending, so memory stays bounded) or now. Rethrows the error of an earlier write.
  void write(std::string path, std::function<std::vector<std::byte>()> make);
  /// Waits until every file handed over is on disk; rethrows the first error (no write is attempted after one).
  void wait();

  static constexpr std::size_t kMaxPending = 2;

 private:
  bool threaded_;
  detail::OrderedWorker worker_;  ///< finishes what was handed over when destroyed (errors dropped there)
};

}  // namespace ssdrag::dem::io
