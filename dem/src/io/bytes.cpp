/// \file bytes.cpp
/// \brief FNV-1a, whole-file reads, and atomic whole-file writes (through the closure library's one writer).
#include "dem/io/bytes.hpp"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <span>

#include <fcntl.h>
#include <unistd.h>

#include "ssdrag/detail/atomic_file.hpp"

namespace ssdrag::dem::io {

std::uint64_t fnv1a64(const void* data, std::size_t size, std::uint64_t h) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < size; ++i) {
    h ^= p[i];
    h *= 0x100000001b3ULL;  // FNV 64-bit prime
  }
  return h;
}

namespace {
[[noreturn]] void fail(const std::string& what, const std::string& path) {
  throw RunFileError(path + ": cannot " + what + ": " + std::strerror(errno));
}
}  // namespace

void write_file_atomically(const std::string& path, const std::vector<std::byte>& bytes) {
  ssdrag::detail::write_file_atomically<RunFileError>(path, std::span<const std::byte>(bytes));
}

std::vector<std::byte> read_whole_file(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) fail("open", path);
  std::vector<std::byte> out;
  std::byte buf[1 << 16];
  for (;;) {
    const ssize_t r = ::read(fd, buf, sizeof buf);
    if (r < 0) {
      if (errno == EINTR) continue;
      ::close(fd);
      fail("read", path);
    }
    if (r == 0) break;
    out.insert(out.end(), buf, buf + r);
  }
  ::close(fd);
  return out;
}

}  // namespace ssdrag::dem::io
