/// \file test_checkpoint_progress.cpp
/// \brief Checkpoint files (round trip, corruption detected, atomic write) and the progress line.
#include <gtest/gtest.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "../case/case_text.hpp"
#include "dem/io/bytes.hpp"
#include "dem/io/checkpoint.hpp"
#include "dem/io/progress.hpp"

namespace ssdrag::dem::io {
namespace {

std::vector<std::string> entries_of(const std::filesystem::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : std::filesystem::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

Checkpoint sample() {
  Checkpoint c;
  c.case_hash = fnv1a64("case text");
  c.threads = 2;
  c.created_utc = "2026-12-13T05:00:00Z";
  for (std::uint64_t i = 0; i < 5; ++i) {
    c.engine.particles.id.push_back(10 - i);
    c.engine.particles.material.push_back(i % 2);
    c.engine.particles.diameter_m.push_back(1e-3 / static_cast<double>(i + 1));
    c.engine.particles.density_kg_m3.push_back(2500.0 + static_cast<double>(i));
    c.engine.particles.fixed.push_back(i == 0 ? 1 : 0);
    c.engine.particles.position_m.push_back({0.1 * static_cast<double>(i), 1.0 / 3.0, -2.0});
    c.engine.particles.velocity_m_s.push_back({0.0, 0.0, -0.5});
    c.engine.particles.angular_velocity_rad_s.push_back({1.0, 2.0, 3.0});
    c.engine.force_N.push_back({1e-3, 0.0, static_cast<double>(i)});
    c.engine.torque_N_m.push_back({0.0, 1e-9, 0.0});
  }
  c.engine.history.push_back({3, 7, {1e-7, -2e-7, 0.0}});
  c.engine.step = 12345;
  c.engine.time_s = 12345 * 2.5e-7;
  c.engine.removed = 4;
  c.engine.removed_momentum_kg_m_s = {0.0, 0.0, -1e-7};
  c.engine.extra = {1.0, 2.0};
  c.writer = {1234, 2, 5, {1.0, 2.0, 3.0, 4.0}};
  c.sections.emplace_back("averaging", std::vector<std::byte>{std::byte{1}, std::byte{2}});
  return c;
}

TEST(Checkpoint, RoundTripIsExact) {
  const test::ScratchDir dir;
  const Checkpoint a = sample();
  write_checkpoint(dir.file("ck.bin"), a);
  EXPECT_EQ(entries_of(dir.path()), std::vector<std::string>{"ck.bin"}) << "no temporary is left";
  const Checkpoint b = read_checkpoint(dir.file("ck.bin"));
  EXPECT_EQ(b.case_hash, a.case_hash);
  EXPECT_EQ(b.threads, 2);
  EXPECT_EQ(b.created_utc, a.created_utc);
  EXPECT_EQ(b.engine.particles.id, a.engine.particles.id);
  EXPECT_EQ(b.engine.particles.material, a.engine.particles.material);
  EXPECT_EQ(b.engine.particles.diameter_m, a.engine.particles.diameter_m);
  EXPECT_EQ(b.engine.particles.density_kg_m3, a.engine.particles.density_kg_m3);
  EXPECT_EQ(b.engine.particles.fixed, a.engine.particles.fixed);
  EXPECT_EQ(b.engine.particles.position_m, a.engine.particles.position_m);
  EXPECT_EQ(b.engine.particles.velocity_m_s, a.engine.particles.velocity_m_s);
  EXPECT_EQ(b.engine.particles.angular_velocity_rad_s, a.engine.particles.angular_velocity_rad_s);
  EXPECT_EQ(b.engine.force_N, a.engine.force_N);
  EXPECT_EQ(b.engine.torque_N_m, a.engine.torque_N_m);
  ASSERT_EQ(b.engine.history.size(), 1U);
  EXPECT_EQ(b.engine.history[0].id_a, 3U);
  EXPECT_EQ(b.engine.history[0].spring_m, a.engine.history[0].spring_m);
  EXPECT_EQ(b.engine.step, 12345U);
  EXPECT_EQ(b.engine.time_s, a.engine.time_s);
  EXPECT_EQ(b.engine.removed, 4U);
  EXPECT_EQ(b.engine.removed_momentum_kg_m_s, a.engine.removed_momentum_kg_m_s);
  EXPECT_EQ(b.engine.extra, a.engine.extra);
  EXPECT_EQ(b.writer.force_records, 1234U);
  EXPECT_EQ(b.writer.snapshots, 2U);
  EXPECT_EQ(b.writer.interval_steps, 5U);
  EXPECT_EQ(b.writer.interval_sum, a.writer.interval_sum);
  ASSERT_EQ(b.sections.size(), 1U);
  EXPECT_EQ(b.sections[0].first, "averaging");
  EXPECT_EQ(b.sections[0].second, a.sections[0].second);
}

TEST(Checkpoint, CorruptionAndTruncationAreDetected) {
  std::vector<std::byte> bytes = serialize_checkpoint(sample());
  std::vector<std::byte> flipped = bytes;
  flipped[flipped.size() / 2] ^= std::byte{0x10};
  EXPECT_THROW((void)deserialize_checkpoint(flipped, "x"), RunFileError);
  std::vector<std::byte> cut(bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(bytes.size() / 2));
  EXPECT_THROW((void)deserialize_checkpoint(cut, "x"), RunFileError);
  EXPECT_THROW((void)deserialize_checkpoint({}, "x"), RunFileError);
  EXPECT_NO_THROW((void)deserialize_checkpoint(bytes, "x"));
}

TEST(Checkpoint, AtomicWriteReplacesWholeFile) {
  const test::ScratchDir dir;
  const std::string p = dir.file("f.bin");
  write_file_atomically(p, std::vector<std::byte>(1000, std::byte{1}));
  write_file_atomically(p, std::vector<std::byte>(10, std::byte{2}));
  const auto back = read_whole_file(p);
  EXPECT_EQ(back, std::vector<std::byte>(10, std::byte{2}));
  EXPECT_THROW(write_file_atomically("/nonexistent-dir/f.bin", {}), RunFileError);
  // A failed write (the target is a directory: refused before anything is written) names the file and why, and
  // leaves no temporary behind.
  std::filesystem::create_directories(dir.file("adir"));
  try {
    write_file_atomically(dir.file("adir"), std::vector<std::byte>(10, std::byte{3}));
    ADD_FAILURE() << "no RunFileError";
  } catch (const RunFileError& e) {
    EXPECT_NE(std::string(e.what()).find("'" + dir.file("adir") + "'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("it is a directory, not a file"), std::string::npos) << e.what();
  }
  EXPECT_EQ(entries_of(dir.path()), (std::vector<std::string>{"adir", "f.bin"})) << "no temporary is left";
}

TEST(Progress, Formatting) {
  EXPECT_EQ(format_duration(42.4), "42s");
  EXPECT_EQ(format_duration(185), "3m 05s");
  EXPECT_EQ(format_duration(3725), "1h 02m");
  EXPECT_EQ(format_duration(-1), "--");
  const std::string line = format_progress(336000, 800000, 0.084, 5123.0);
  EXPECT_NE(line.find(" 42.0 %"), std::string::npos) << line;
  EXPECT_NE(line.find("t = 0.08400 s"), std::string::npos) << line;
  EXPECT_NE(line.find("step 336000/800000"), std::string::npos) << line;
  EXPECT_NE(line.find("5123 steps/s"), std::string::npos) << line;
  EXPECT_NE(line.find("ETA 1m 31s"), std::string::npos) << line;  // 464000 / 5123 = 90.6 s
  EXPECT_NE(format_progress(0, 10, 0.0, 0.0).find("-- steps/s  ETA --"), std::string::npos);
}

TEST(Progress, PlainAndTerminalOutput) {
  std::FILE* plain = std::tmpfile();
  Progress p(0, 100, ProgressMode::plain, plain, 0.0);
  for (std::uint64_t s = 1; s <= 100; ++s) p.update(s, 1e-3 * static_cast<double>(s));
  p.finish(100, 0.1);
  std::rewind(plain);
  char buf[4096] = {};
  const std::size_t n = std::fread(buf, 1, sizeof buf - 1, plain);
  std::fclose(plain);
  const std::string text(buf, n);
  EXPECT_EQ(text.find('\r'), std::string::npos);
  EXPECT_NE(text.find("100.0 %"), std::string::npos) << text;
  EXPECT_EQ(text.back(), '\n');

  std::FILE* tty = std::tmpfile();
  Progress t(0, 10, ProgressMode::terminal, tty);
  t.finish(10, 1.0);
  std::rewind(tty);
  const std::size_t m = std::fread(buf, 1, sizeof buf - 1, tty);
  std::fclose(tty);
  EXPECT_EQ(buf[0], '\r');
  EXPECT_EQ(buf[m - 1], '\n');

  Progress none(0, 10, ProgressMode::automatic, nullptr);
  none.update(1, 0.0);  // no output stream: silent, no crash
  none.finish(1, 0.0);
}

}  // namespace
}  // namespace ssdrag::dem::io
