// The one atomic whole-file writer (ssdrag/detail/atomic_file.hpp): content, replacement, and failures that
// name the file and the system's reason, throw the caller's error type and leave no temporary behind.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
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
