// The one atomic whole-file writer (ssdrag/detail/atomic_file.hpp): content, replacement, and failures that
// name the file and the system's reason, throw the caller's error type and leave no temporary behind.
#include <gtest/gtest.h>
#include <grp.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include "ssdrag/detail/atomic_file.hpp"
#include "ssdrag/error.hpp"

namespace ssdrag::detail {
namespace {

namespace fs = std::filesystem;

/// A fresh directory for one test, removed at the end.
struct ScratchDir {
  // The process id in the name: two builds' suites may run at once.
  explicit ScratchDir(const std::string& name)
      : path(fs::temp_directory_path() / ("ssdrag_atomic_" + name + "_" + std::to_string(::getpid()))) {
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~ScratchDir() {
    std::error_code ignored;
    fs::remove_all(path, ignored);
  }
  fs::path path;
};

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<std::string> entries_of(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

/// The lines `f` returns, computed as an unprivileged user: root may write any file, so a file its user may not
/// write is one only for another user. As root, a child process drops to nobody (65534, as the CLI tests' setpriv
/// does) and hands the text back through a pipe; as anyone else, `f` runs here.
std::vector<std::string> lines_as_unprivileged(const std::function<std::string()>& f) {
  std::string text;
  if (::geteuid() != 0) {
    text = f();
  } else {
    int fds[2];
    if (::pipe(fds) != 0) return {"(no pipe)"};
    const pid_t child = ::fork();
    if (child == 0) {
      ::close(fds[0]);
      if (::setgroups(0, nullptr) != 0 || ::setgid(65534) != 0 || ::setuid(65534) != 0) ::_exit(3);
      const std::string out = f();
      for (std::size_t done = 0; done < out.size();) {
        const ssize_t w = ::write(fds[1], out.data() + done, out.size() - done);
        if (w <= 0) ::_exit(4);
        done += static_cast<std::size_t>(w);
      }
      ::_exit(0);
    }
    ::close(fds[1]);
    char buf[4096];
    for (ssize_t r; (r = ::read(fds[0], buf, sizeof buf)) > 0;) text.append(buf, static_cast<std::size_t>(r));
    ::close(fds[0]);
    int status = 0;
    ::waitpid(child, &status, 0);
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) return {"(the unprivileged child failed: " + std::to_string(status) + ")"};
  }
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

/// An error type of another library, as dem and calibrate have.
class OtherLibrarysError : public Error {
 public:
  using Error::Error;
};

TEST(AtomicFile, WritesAndReplacesLeavingOnlyTheTarget) {
  const ScratchDir dir("writes");
  write_file_atomically(dir.path / "f.txt", std::string_view("first"));
  EXPECT_EQ(slurp(dir.path / "f.txt"), "first");
  const std::vector<std::byte> bytes{std::byte{0}, std::byte{'b'}, std::byte{0xff}};
  write_file_atomically(dir.path / "f.txt", std::span<const std::byte>(bytes));
  EXPECT_EQ(slurp(dir.path / "f.txt"), std::string("\0b\xff", 3));
  EXPECT_EQ(entries_of(dir.path), std::vector<std::string>{"f.txt"}) << "no temporary is left";
}

// A writer killed mid-write (SIGKILL, power loss) leaves PATH.tmp.PID; the next write of PATH removes it when
// that process is gone, and keeps a live writer's and anything else's.
TEST(AtomicFile, ADeadWritersTemporaryIsRemovedByTheNextWrite) {
  const ScratchDir dir("dead_writer");
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) ::_exit(0);
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);  // reaped: its pid names no process now
  const std::string dead = "f.txt.tmp." + std::to_string(child);
  const std::string live = "f.txt.tmp." + std::to_string(::getppid());  // the test runner: alive
  for (const std::string& name : {dead, live, std::string("f.txt.tmp.notapid"), std::string("g.txt.tmp.1")}) {
    std::ofstream(dir.path / name) << "half-written";
  }
  write_file_atomically(dir.path / "f.txt", std::string_view("whole"));
  EXPECT_EQ(slurp(dir.path / "f.txt"), "whole");
  std::vector<std::string> expect{"f.txt", "f.txt.tmp.notapid", "g.txt.tmp.1", live};
  std::sort(expect.begin(), expect.end());
  EXPECT_EQ(entries_of(dir.path), expect);
}

// A link is written through (it keeps pointing at the new file; a dangling one's target is made); a FIFO, a
// device, a directory or a loop of links is refused, and left as it was (a rename replaced /dev/null).
TEST(AtomicFile, WritesThroughLinksAndRefusesWhatIsNotAFile) {
  const ScratchDir dir("targets");
  write_file_atomically(dir.path / "real.txt", std::string_view("old"));
  fs::create_symlink("real.txt", dir.path / "link.txt");
  write_file_atomically(dir.path / "link.txt", std::string_view("new"));
  EXPECT_TRUE(fs::is_symlink(dir.path / "link.txt"));
  EXPECT_EQ(slurp(dir.path / "real.txt"), "new");
  fs::create_directory(dir.path / "sub");
  fs::create_symlink("sub/made.txt", dir.path / "dangling.txt");
  write_file_atomically(dir.path / "dangling.txt", std::string_view("made"));
  EXPECT_EQ(slurp(dir.path / "sub" / "made.txt"), "made");
  EXPECT_TRUE(fs::is_symlink(dir.path / "dangling.txt"));

  ASSERT_EQ(::mkfifo((dir.path / "fifo").c_str(), 0600), 0);
  fs::create_symlink("fifo", dir.path / "to_fifo");
  fs::create_symlink("loop_b", dir.path / "loop_a");
  fs::create_symlink("loop_a", dir.path / "loop_b");
  const auto refusal = [&](const fs::path& p) {
    return write_file_atomically_or_say_why(p, std::as_bytes(std::span(std::string_view("x"))), "model file");
  };
  EXPECT_EQ(refusal(dir.path / "fifo"), "cannot write model file '" + (dir.path / "fifo").string() +
                                            "': it is a FIFO, not a file: give the path of a file to write");
  EXPECT_TRUE(fs::is_fifo(dir.path / "fifo"));
  EXPECT_NE(refusal(dir.path / "to_fifo").find("it leads to '" + (dir.path / "fifo").string() + "', a FIFO"),
            std::string::npos) << refusal(dir.path / "to_fifo");
  EXPECT_NE(refusal(dir.path / "sub").find("it is a directory, not a file"), std::string::npos);
  EXPECT_NE(refusal(dir.path / "loop_a").find("more than 40 symbolic links"), std::string::npos);
  EXPECT_NE(refusal("/dev/null").find("it is a character device, not a file"), std::string::npos);
  EXPECT_TRUE(fs::is_character_file("/dev/null"));
  EXPECT_EQ(output_target(dir.path / "none.txt").path, dir.path / "none.txt");  // nothing there: fine
  EXPECT_TRUE(output_target(dir.path / "none.txt").refusal.empty());
}

// A file its user may not write is refused and left as it was: the rename in a writable directory replaced it
// (the directory's permission decides, not the file's). A link to one is refused naming where it leads; a
// writable file beside it is replaced as before.
TEST(AtomicFile, AFileItsUserMayNotWriteIsRefusedAndLeftAsItWas) {
  const ScratchDir dir("read_only");
  fs::permissions(dir.path, fs::perms::all);  // the directory writable for everyone: only the file's mode protects it
  const fs::path ro = dir.path / "ro.txt", rw = dir.path / "rw.txt";
  write_file_atomically(ro, std::string_view("old"));
  write_file_atomically(rw, std::string_view("old"));
  fs::permissions(ro, fs::perms::owner_read | fs::perms::group_read | fs::perms::others_read);
  fs::permissions(rw, fs::perms::all);
  fs::create_symlink("ro.txt", dir.path / "to_ro.txt");
  const std::vector<std::string> got = lines_as_unprivileged([&] {
    const OutputTarget t = output_target(ro), l = output_target(dir.path / "to_ro.txt"), w = output_target(rw);
    const auto bytes = std::as_bytes(std::span(std::string_view("new")));
    return t.refusal + "\n" + std::to_string(t.not_writable) + "\n" + l.refusal + "\n" + l.path.string() + "\n" +
           "[" + w.refusal + "]" + std::to_string(w.not_writable) + "\n" +
           write_file_atomically_or_say_why(ro, bytes, "model file") + "\n" + "[" +
           write_file_atomically_or_say_why(rw, bytes) + "]\n";
  });
  const std::string why = "not writable: Permission denied: it would be replaced; make it writable or choose another "
                          "output";
  ASSERT_EQ(got.size(), 7u) << (got.empty() ? std::string() : got.front());
  EXPECT_EQ(got[0], "is " + why);
  EXPECT_EQ(got[1], "1");
  EXPECT_EQ(got[2], "leads to '" + ro.string() + "', which is " + why);
  EXPECT_EQ(got[3], ro.string());
  EXPECT_EQ(got[4], "[]0") << "a writable file is no refusal";
  EXPECT_EQ(got[5], "cannot write model file '" + ro.string() + "': it is " + why);
  EXPECT_EQ(got[6], "[]") << "a writable file is replaced";
  EXPECT_EQ(slurp(ro), "old");
  EXPECT_EQ(slurp(rw), "new");
  EXPECT_EQ(entries_of(dir.path), (std::vector<std::string>{"ro.txt", "rw.txt", "to_ro.txt"})) << "no temporary is left";
  // Root passes access() for any file (and may write it): no refusal.
  if (::geteuid() == 0) {
    EXPECT_TRUE(output_target(ro).refusal.empty());
  }
}

// The final rename failing - here onto a non-empty directory that took the file's place after output_target's
// check, as another process may make one - removes the temporary and names the file as given, the temporary,
// where it was to go and the system's reason; what is there is left as it was.
TEST(AtomicFile, AFailedRenameRemovesTheTemporaryAndNamesTheTarget) {
  const ScratchDir dir("rename");
  const fs::path target = dir.path / "f.txt", tmp = dir.path / "f.txt.tmp.12345";
  fs::create_directories(target / "inside");
  std::ofstream(tmp) << "whole";
  EXPECT_EQ(rename_into_place_or_say_why(tmp, target, dir.path / "link.txt", "model file"),
            "cannot write model file '" + (dir.path / "link.txt").string() + "': renaming the temporary file '" +
                tmp.string() + "' onto '" + target.string() + "': " + std::strerror(EISDIR));
  EXPECT_EQ(entries_of(dir.path), std::vector<std::string>{"f.txt"}) << "no temporary is left";
  EXPECT_TRUE(fs::is_directory(target / "inside"));
  // The same step onto a file: the temporary takes its place.
  const fs::path file = dir.path / "g.txt";
  std::ofstream(file) << "old";
  std::ofstream(dir.path / "g.txt.tmp.12345") << "new";
  EXPECT_EQ(rename_into_place_or_say_why(dir.path / "g.txt.tmp.12345", file, file), "");
  EXPECT_EQ(slurp(file), "new");
  EXPECT_EQ(entries_of(dir.path), (std::vector<std::string>{"f.txt", "g.txt"}));
}

TEST(AtomicFile, FailuresNameTheFileAndTheSystemsReasonInTheCallersType) {
  const ScratchDir dir("fails");
  std::ofstream(dir.path / "file") << "x";
  fs::create_directories(dir.path / "adir");
  const auto message = [](const fs::path& path) {
    try {
      write_file_atomically<OtherLibrarysError>(path, std::string_view("text"), "thing");
    } catch (const OtherLibrarysError& e) {
      return std::string(e.what());
    }
    return std::string("(no OtherLibrarysError)");
  };
  // Parent is a regular file: the temporary cannot be created (ENOTDIR, also for root).
  const std::string under_file = message(dir.path / "file" / "t");
  EXPECT_NE(under_file.find("cannot write thing '" + (dir.path / "file" / "t").string() + "'"), std::string::npos)
      << under_file;
  EXPECT_NE(under_file.find(std::strerror(ENOTDIR)), std::string::npos) << under_file;
  // Parent does not exist.
  const std::string missing = message(dir.path / "missing" / "t");
  EXPECT_NE(missing.find(std::strerror(ENOENT)), std::string::npos) << missing;
  // The target is a directory: refused before anything is written (the rename would fail with EISDIR).
  const std::string onto_dir = message(dir.path / "adir");
  EXPECT_NE(onto_dir.find("cannot write thing '" + (dir.path / "adir").string() + "'"), std::string::npos) << onto_dir;
  EXPECT_NE(onto_dir.find("it is a directory, not a file"), std::string::npos) << onto_dir;
  EXPECT_EQ(entries_of(dir.path), (std::vector<std::string>{"adir", "file"})) << "no temporary is left";
  EXPECT_TRUE(fs::is_empty(dir.path / "adir"));
}

}  // namespace
}  // namespace ssdrag::detail
