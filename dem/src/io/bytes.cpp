/// \file bytes.cpp
/// \brief FNV-1a and atomic file writes (POSIX: write, fsync, rename, fsync of the directory).
#include "dem/io/bytes.hpp"

#include <cerrno>
#include <cstring>
#include <filesystem>

#include <fcntl.h>
#include <unistd.h>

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

void sync_directory_of(const std::string& path) {
  std::filesystem::path dir = std::filesystem::path(path).parent_path();
  if (dir.empty()) dir = ".";
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY);
  if (fd < 0) return;  // best effort: some file systems do not allow opening directories
  (void)::fsync(fd);
  ::close(fd);
}

void write_file_atomically(const std::string& path, const std::vector<std::byte>& bytes) {
  const std::string tmp = path + ".tmp";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) fail("create", tmp);
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t w = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (w < 0) {
      if (errno == EINTR) continue;
      ::close(fd);
      fail("write", tmp);
    }
    done += static_cast<std::size_t>(w);
  }
  if (::fsync(fd) != 0) { ::close(fd); fail("fsync", tmp); }
  if (::close(fd) != 0) fail("close", tmp);
  if (std::rename(tmp.c_str(), path.c_str()) != 0) fail("rename to " + path, tmp);
  sync_directory_of(path);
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
