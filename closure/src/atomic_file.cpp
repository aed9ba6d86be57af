/// \file atomic_file.cpp
/// \brief The atomic whole-file writer (POSIX: write a temporary, fsync, rename, fsync of the directory).
#include "ssdrag/detail/atomic_file.hpp"

#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <string>

namespace ssdrag::detail {
namespace {

// Built by appending: "'" + p.string() + "'" trips GCC 12's false -Wrestrict warning.
std::string quoted(const std::filesystem::path& p) {
  std::string s(1, '\'');
  s += p.string();
  s += '\'';
  return s;
}

/// "cannot write WHAT 'PATH': ", the start of every failure's message.
std::string cannot_write(std::string_view what, const std::filesystem::path& requested) {
  return "cannot write " + std::string(what) + " " + quoted(requested) + ": ";
}

/// Removes what a writer of `path` that died mid-write left beside it: PATH.tmp.PID of a process that no longer
/// exists on this machine (kill(PID, 0) fails with ESRCH). Best effort, after a successful write only; a live
/// writer's temporary (another process writing the same path) is left alone -- on this machine: a writer of the
/// same path on another host of a shared file system would lose its temporary (and its rename would fail), but
/// two writers of one output file are a conflict anyway.
void remove_dead_writers_temporaries(const std::filesystem::path& path) {
  std::filesystem::path dir = path.parent_path();
  if (dir.empty()) dir = ".";
  const std::string prefix = path.filename().string() + ".tmp.";
  std::error_code ec;
  for (std::filesystem::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.size() <= prefix.size() || name.compare(0, prefix.size(), prefix) != 0) continue;
    const std::string digits = name.substr(prefix.size());
    // as written above: decimal digits without a leading zero
    if (digits.size() > 9 || digits[0] == '0' || digits.find_first_not_of("0123456789") != std::string::npos) continue;
    const pid_t pid = static_cast<pid_t>(std::stol(digits));
    if (pid <= 0 || pid == ::getpid()) continue;
    if (::kill(pid, 0) == 0 || errno != ESRCH) continue;  // alive, or not ours to ask (EPERM): keep it
    std::error_code ignored;
    std::filesystem::remove(it->path(), ignored);
  }
}

const char* kind_of(std::filesystem::file_type t) {
  switch (t) {
    case std::filesystem::file_type::directory: return "a directory";
    case std::filesystem::file_type::character: return "a character device";
    case std::filesystem::file_type::block: return "a block device";
    case std::filesystem::file_type::fifo: return "a FIFO";
    case std::filesystem::file_type::socket: return "a socket";
    default: return "not a regular file";
  }
}

}  // namespace

OutputTarget output_target(const std::filesystem::path& path) {
  namespace fs = std::filesystem;
  OutputTarget t{path, {}};
  // Follow links to their end (at most 40, as the kernel does): the file takes the target's place.
  for (int hops = 0;; ++hops) {
    std::error_code ec;
    const fs::file_status st = fs::symlink_status(t.path, ec);
    if (st.type() != fs::file_type::symlink) break;
    if (hops == 40) {
      t.refusal = "is a chain of more than 40 symbolic links (a loop?)";
      return t;
    }
    fs::path target = fs::read_symlink(t.path, ec);
    if (ec) {
      t.refusal = "is a symbolic link that cannot be read: " + ec.message();
      return t;
    }
    t.path = target.is_absolute() ? target : t.path.parent_path() / target;
  }
  std::error_code ec;
  const fs::file_status st = fs::status(t.path, ec);
  if (fs::exists(st) && !fs::is_regular_file(st)) {
    t.refusal = std::string(t.path == path ? "is " : "leads to " + quoted(t.path) + ", ") + kind_of(st.type()) +
                ", not a file: give the path of a file to write";
    return t;
  }
  // A file its user may not write: the rename would replace it anyway (the directory decides). Root passes.
  if (fs::exists(st) && ::access(t.path.c_str(), W_OK) != 0 && errno == EACCES) {
    t.not_writable = true;
    t.refusal = std::string(t.path == path ? "is" : "leads to " + quoted(t.path) + ", which is") +
                " not writable: " + std::strerror(EACCES) + ": it would be replaced; make it writable or choose "
                "another output";
  }
  return t;
}

void sync_directory_of(const std::filesystem::path& path) {
  std::filesystem::path dir = path.parent_path();
  if (dir.empty()) dir = ".";
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return;  // best effort: some file systems do not allow opening directories
  (void)::fsync(fd);
  ::close(fd);
}

std::string rename_into_place_or_say_why(const std::filesystem::path& tmp, const std::filesystem::path& path,
                                        const std::filesystem::path& requested, std::string_view what) {
  if (std::rename(tmp.c_str(), path.c_str()) == 0) return {};
  const int err = errno;  // before the removal and the message can change it
  std::error_code ignored;
  std::filesystem::remove(tmp, ignored);
  return cannot_write(what, requested) + "renaming the temporary file " + quoted(tmp) + " onto " + quoted(path) +
         ": " + std::strerror(err);
}

std::filesystem::path temporary_path_for(const std::filesystem::path& path) {
  return path.string() + ".tmp." + std::to_string(::getpid());
}

std::string write_file_atomically_or_say_why(const std::filesystem::path& requested,
                                             std::span<const std::byte> bytes, std::string_view what) {
  const std::string failed = cannot_write(what, requested);
  const OutputTarget target = output_target(requested);
  if (!target.refusal.empty()) return failed + "it " + target.refusal;
  const std::filesystem::path& path = target.path;
  const std::filesystem::path tmp = temporary_path_for(path);
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
  if (fd < 0) {
    const int err = errno;  // before anything else can change it
    return failed + "cannot create the temporary file " + quoted(tmp) + ": " + std::strerror(err);
  }
  // Closes (if still open) and removes the temporary, so nothing half-written is left, and says why.
  const auto give_up = [&](const std::string& step, int err, bool close_first) {
    if (close_first) ::close(fd);
    std::error_code ignored;
    std::filesystem::remove(tmp, ignored);
    return failed + step + " " + quoted(tmp) + ": " + std::strerror(err);
  };
  // errno is read into `err` before give_up's string argument is built (an allocation may change it).
  for (std::size_t done = 0; done < bytes.size();) {
    const ssize_t w = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) {  // 0 bytes for a non-empty request would loop for ever: an I/O error
      const int err = w < 0 ? errno : EIO;
      return give_up("writing the temporary file", err, true);
    }
    done += static_cast<std::size_t>(w);
  }
  if (::fsync(fd) != 0) {  // durable before it becomes visible
    const int err = errno;
    return give_up("flushing the temporary file", err, true);
  }
  if (::close(fd) != 0) {
    const int err = errno;
    return give_up("closing the temporary file", err, false);
  }
  if (std::string why = rename_into_place_or_say_why(tmp, path, requested, what); !why.empty()) return why;
  sync_directory_of(path);
  remove_dead_writers_temporaries(path);
  return {};
}

}  // namespace ssdrag::detail
