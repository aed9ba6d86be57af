/// \file test_background_files.cpp
/// \brief Files written on a thread of their own (BackgroundFiles): each complete and in the order handed
/// over, the caller's thread free meanwhile; a failed write surfaces at the next call with the path, and
/// nothing after it is written; without a thread each file is written at once.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cstddef>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "../case/case_text.hpp"
#include "dem/io/background_files.hpp"
#include "dem/io/bytes.hpp"
#include "ssdrag/error.hpp"

namespace ssdrag::dem::io {
namespace {

/// "f" followed by k (built by appending: GCC 12 warns falsely about "literal" + std::string here).
std::string name_of(int k) {
  std::string n = "f";
  n += std::to_string(k);
  return n;
}

std::vector<std::byte> bytes_of(const std::string& s) {
  std::vector<std::byte> b(s.size());
  for (std::size_t i = 0; i < s.size(); ++i) b[i] = static_cast<std::byte>(s[i]);
  return b;
}

TEST(BackgroundFiles, WritesEveryFileInOrderWhileTheCallerGoesOn) {
  const ssdrag::dem::test::ScratchDir dir;
  BackgroundFiles files(true);
  std::atomic<int> order{0};
  std::vector<int> seen(4, -1);
  std::atomic<bool> release{false};
  for (int k = 0; k < 4; ++k) {
    files.write(dir.file(name_of(k)), [&, k] {
      if (k == 0) {
        while (!release.load()) std::this_thread::sleep_for(std::chrono::milliseconds(1));
      }
      seen[static_cast<std::size_t>(k)] = order++;
      return bytes_of(name_of(k));
    });
    // The first write is held back: the caller got here anyway, for as many as may wait (kMaxPending).
    if (k + 1 == static_cast<int>(BackgroundFiles::kMaxPending)) {
      EXPECT_FALSE(std::filesystem::exists(dir.file("f0")));
      release = true;
    }
  }
  files.wait();
  for (int k = 0; k < 4; ++k) {
    EXPECT_EQ(seen[static_cast<std::size_t>(k)], k) << "files are made and written in the order handed over";
    EXPECT_EQ(read_whole_file(dir.file(name_of(k))), bytes_of(name_of(k)));
  }
}

TEST(BackgroundFiles, AFailedWriteReachesTheCallerAndStopsTheRest) {
  for (const bool threaded : {true, false}) {
    const ssdrag::dem::test::ScratchDir dir;
    BackgroundFiles files(threaded);
    const std::string bad = dir.file("no/such/dir/checkpoint.bin");
    try {
      files.write(bad, [] { return bytes_of("x"); });
      files.write(dir.file("after"), [] { return bytes_of("y"); });
      files.wait();
      FAIL() << "the failed write must be reported (threaded " << threaded << ")";
    } catch (const std::exception& e) {
      EXPECT_NE(std::string(e.what()).find("checkpoint.bin"), std::string::npos) << e.what();
    }
    EXPECT_FALSE(std::filesystem::exists(dir.file("after"))) << "nothing is written after a failure";
    if (threaded) {
      EXPECT_THROW(files.wait(), std::exception);  // the thread's error stays (else: thrown at write)
    }
  }
}

TEST(BackgroundFiles, WithoutAThreadEachFileIsWrittenAtOnce) {
  const ssdrag::dem::test::ScratchDir dir;
  BackgroundFiles files(false);
  const auto caller = std::this_thread::get_id();
  files.write(dir.file("now"), [&] {
    EXPECT_EQ(std::this_thread::get_id(), caller);
    return bytes_of("now");
  });
  EXPECT_EQ(read_whole_file(dir.file("now")), bytes_of("now"));
}

}  // namespace
}  // namespace ssdrag::dem::io
