/// \file background_files.cpp
/// \brief Atomic file writes on a thread of their own (see background_files.hpp).
#include "dem/io/background_files.hpp"

#include <utility>

#include "dem/io/bytes.hpp"

namespace ssdrag::dem::io {

void BackgroundFiles::write(std::string path, std::function<std::vector<std::byte>()> make) {
  if (!threaded_) {
    write_file_atomically(path, make());
    return;
  }
  worker_.wait_below(kMaxPending);
  worker_.push([path = std::move(path), make = std::move(make)] { write_file_atomically(path, make()); }, true);
}

void BackgroundFiles::wait() {
  if (threaded_) worker_.wait();
}

}  // namespace ssdrag::dem::io
