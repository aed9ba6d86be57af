/// \file test_run_file.cpp
/// \brief Run writer and reader round trip on synthetic data (no engine): force samples and interval means,
/// several fixed particles, snapshots sorted by id, attributes and units, XDMF, spool cut back on resume.
#include "dem/io/run_writer.hpp"

#include <gtest/gtest.h>

#include <filesystem>

#include "../case/case_text.hpp"
#include "dem/io/run_reader.hpp"

namespace ssdrag::dem::io {
namespace {

namespace fs = std::filesystem;

/// Synthetic step forces: distinct, exactly representable values.
Vec3 force_at(std::uint64_t step, std::size_t k) {
  return {static_cast<double>(step) + 0.25 * static_cast<double>(k), -0.5 * static_cast<double>(step),
          static_cast<double>(k)};
}

ParticleState particles(std::size_t n, double shift) {
  ParticleState p;
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t id = (i * 7 + 3) % n;  // shuffled ids
    p.id.push_back(id);
    p.material.push_back(id % 2);
    p.diameter_m.push_back(1e-3 * static_cast<double>(id + 1));
    p.density_kg_m3.push_back(2500.0);
    p.fixed.push_back(id == 0 ? 1 : 0);
    p.position_m.push_back({static_cast<double>(id), shift, 0.0});
    p.velocity_m_s.push_back({0.0, 0.0, -static_cast<double>(id)});
    p.angular_velocity_rad_s.push_back({static_cast<double>(id), 0.0, 1.0});
  }
  return p;
}

RunMetadata meta(std::uint64_t steps, std::uint64_t every) {
  RunMetadata m;
  m.software_version = "test";
  m.case_text = "[time]\nstep = 1.0\n";
  m.case_file = "case.toml";
  m.created_utc = "2026-01-01T00:00:00Z";
  m.time_step_s = 1.0;
  m.steps = steps;
  m.force_every = every;
  m.fixed_names = {"big", "particles[2]"};
  m.fixed_ids = {0, 2};
  m.initial_count = 11;
  m.stream_count = 9;
  m.stream_target_fraction = 0.16;
  m.stream_achieved_fraction = 0.1599;
  return m;
}

/// Writes `steps` steps with 2 fixed particles; snapshots at steps 0 and `steps`.
void write_run(RunWriter& w, std::uint64_t first, std::uint64_t last) {
  const std::vector<std::size_t> contacts_base{1, 2};
  for (std::uint64_t s = first; s <= last; ++s) {
    const std::vector<Vec3> f{force_at(s, 0), force_at(s, 1)};
    const std::vector<std::size_t> c{s % 3, s % 5};
    w.add_step(static_cast<double>(s), f, c);
  }
}

TEST(RunFile, RoundTripWithIntervalMeans) {
  const test::ScratchDir dir;
  const RunPaths paths = RunPaths::for_output(dir.file("run.h5"));
  EXPECT_EQ(paths.xdmf, dir.file("run.xmf"));
  const std::uint64_t steps = 10, every = 3;
  RunWriter w(paths, 2, every);
  w.start_fresh();
  w.write_snapshot(0, 0.0, particles(11, 0.0));
  write_run(w, 1, steps);
  w.flush_interval(static_cast<double>(steps));
  w.write_snapshot(steps, static_cast<double>(steps), particles(10, 1.0));
  RunTotals totals{3, {1.0, 2.0, -3.0}, 8};
  w.finalize(meta(steps, every), totals);

  EXPECT_TRUE(fs::exists(paths.output));
  EXPECT_TRUE(fs::exists(paths.xdmf));
  EXPECT_FALSE(fs::exists(paths.partial));
  EXPECT_FALSE(fs::exists(paths.spool_dir));

  const RunReader r(paths.output);
  EXPECT_EQ(r.string_attribute("/", "software_version"), "test");
  EXPECT_EQ(r.string_attribute("/", "case_toml"), "[time]\nstep = 1.0\n");
  EXPECT_EQ(r.string_attribute("/", "created"), "2026-01-01T00:00:00Z");
  // 10 steps in intervals of 3: samples at steps 3, 6, 9 and a last one of 1 step at 10.
  EXPECT_EQ(r.doubles("/force/time"), (std::vector<double>{3, 6, 9, 10}));
  EXPECT_EQ(r.dims("/force/big"), (std::vector<std::size_t>{4, 3}));
  EXPECT_EQ(r.dims("/force/fixed"), (std::vector<std::size_t>{4, 2, 3}));
  const std::vector<double> big = r.doubles("/force/big"), fixed = r.doubles("/force/fixed");
  // Interval (1, 2, 3): mean of x = 2; (4, 5, 6): 5; (7, 8, 9): 8; (10): 10.
  EXPECT_EQ(big[0], 2.0);
  EXPECT_EQ(big[3], 5.0);
  EXPECT_EQ(big[9], 10.0);
  EXPECT_EQ(big[1], -1.0);
  EXPECT_EQ(fixed[3], 2.25);  // sample 0, particle 1, x
  for (std::size_t i = 0; i < 4; ++i) {
    for (std::size_t a = 0; a < 3; ++a) EXPECT_EQ(big[3 * i + a], fixed[6 * i + a]);
  }
  const std::vector<double> contacts = r.doubles("/force/contacts");
  EXPECT_DOUBLE_EQ(contacts[0], (1.0 + 2.0 + 0.0) / 3.0);
  EXPECT_EQ(r.u64s("/force/fixed_id"), (std::vector<std::uint64_t>{0, 2}));
  EXPECT_EQ(r.string_attribute("/force", "fixed_names"), "big,particles[2]");
  EXPECT_EQ(r.string_attribute("/force/big", "units"), "N");
  EXPECT_EQ(r.string_attribute("/force/time", "units"), "s");

  EXPECT_EQ(r.u64s("/particles/removed"), (std::vector<std::uint64_t>{3}));
  EXPECT_EQ(r.doubles("/particles/removed_momentum"), (std::vector<double>{1.0, 2.0, -3.0}));
  EXPECT_EQ(r.string_attribute("/particles/removed_momentum", "units"), "kg m/s");
  EXPECT_EQ(r.doubles("/particles/initial_solid_fraction"), (std::vector<double>{0.1599}));

  EXPECT_EQ(r.members("/snapshots"), (std::vector<std::string>{"0", "1"}));
  EXPECT_EQ(r.double_attribute("/snapshots/1", "time"), 10.0);
  const std::vector<std::uint64_t> ids = r.u64s("/snapshots/0/id");
  ASSERT_EQ(ids.size(), 11U);
  for (std::size_t i = 0; i < ids.size(); ++i) EXPECT_EQ(ids[i], i);  // sorted by id
  const std::vector<double> pos = r.doubles("/snapshots/0/position");
  EXPECT_EQ(pos[3 * 5], 5.0);  // the row of id 5 holds id 5's data
  EXPECT_EQ(r.doubles("/snapshots/0/diameter")[4], 5e-3);
  EXPECT_EQ(r.u64s("/snapshots/0/fixed")[0], 1U);
  EXPECT_EQ(r.dims("/snapshots/1/velocity"), (std::vector<std::size_t>{10, 3}));
  for (const char* ds : {"position", "velocity", "angular_velocity", "diameter", "density", "fixed", "id"}) {
    EXPECT_TRUE(r.has(std::string("/snapshots/1/") + ds)) << ds;
    EXPECT_FALSE(r.string_attribute(std::string("/snapshots/1/") + ds, "units").empty()) << ds;
  }
  EXPECT_FALSE(r.has("/averaging"));
  EXPECT_FALSE(r.has("/nothing/here"));

  const std::string x = test::read_text(paths.xdmf);
  EXPECT_NE(x.find("CollectionType=\"Temporal\""), std::string::npos);
  EXPECT_NE(x.find("run.h5:/snapshots/1/position"), std::string::npos);
  EXPECT_NE(x.find("<Time Value=\"10\"/>"), std::string::npos);
  // every per-particle dataset of a snapshot is an attribute ParaView can colour by, the material too
  for (const char* ds : {"velocity", "angular_velocity", "diameter", "density", "fixed", "id", "material"}) {
    EXPECT_NE(x.find("<Attribute Name=\"" + std::string(ds) + "\""), std::string::npos) << ds;
    EXPECT_NE(x.find("run.h5:/snapshots/1/" + std::string(ds) + "<"), std::string::npos) << ds;
    EXPECT_TRUE(r.has(std::string("/snapshots/1/") + ds)) << ds;
  }
  EXPECT_NE(x.find("NumberOfElements=\"10\""), std::string::npos);
}

// Snapshot times in the XDMF file are the shortest text that reads back as the time (ParaView shows them).
TEST(RunFile, XdmfTimesAreTheirShortestExactText) {
  const test::ScratchDir dir;
  const std::string path = dir.file("t.xmf");
  write_xdmf(path, "t.h5", {{0, 0.04, 1}, {1, 0.1 + 0.2, 1}, {2, 2.5e-7, 1}});
  const std::string x = test::read_text(path);
  EXPECT_NE(x.find("<Time Value=\"0.04\"/>"), std::string::npos) << x;
  EXPECT_NE(x.find("<Time Value=\"0.30000000000000004\"/>"), std::string::npos) << x;  // 0.1 + 0.2 is not 0.3
  EXPECT_NE(x.find("<Time Value=\"2.5e-07\"/>"), std::string::npos) << x;
}

TEST(RunFile, ExtraWriterLandsInTheSameFile) {
  const test::ScratchDir dir;
  RunWriter w(RunPaths::for_output(dir.file("x.h5")), 1, 1);
  w.start_fresh();
  const std::vector<Vec3> f{{1.0, 2.0, 3.0}};
  const std::vector<std::size_t> c{1};
  w.add_step(1.0, f, c);
  bool called = false;
  w.finalize(meta(1, 1), {}, [&called](std::int64_t file) { called = file >= 0; });
  EXPECT_TRUE(called);
  const RunReader r(dir.file("x.h5"));
  EXPECT_FALSE(r.has("/force/fixed"));  // one fixed particle: /force/big only
  EXPECT_EQ(r.doubles("/force/big"), (std::vector<double>{1.0, 2.0, 3.0}));
}

TEST(RunFile, ResumeCutsTheSpoolBackToTheCheckpoint) {
  const test::ScratchDir dir;
  const std::uint64_t steps = 200, every = 7;
  // Uninterrupted.
  {
    RunWriter w(RunPaths::for_output(dir.file("a.h5")), 2, every);
    w.start_fresh();
    w.write_snapshot(0, 0.0, particles(5, 0.0));
    write_run(w, 1, steps);
    w.flush_interval(static_cast<double>(steps));
    w.finalize(meta(steps, every), {});
  }
  // Interrupted after step 150, position taken at step 100 (mid-interval), then resumed.
  WriterPosition pos;
  const RunPaths pb = RunPaths::for_output(dir.file("b.h5"));
  {
    RunWriter w(pb, 2, every);
    w.start_fresh();
    w.write_snapshot(0, 0.0, particles(5, 0.0));
    write_run(w, 1, 100);
    w.sync();
    pos = w.position();
    EXPECT_EQ(pos.interval_steps, 100U % every);
    write_run(w, 101, 150);
    w.write_snapshot(150, 150.0, particles(5, 9.0));  // after the checkpoint: must disappear
    w.abandon_as_if_killed();
  }
  EXPECT_FALSE(fs::exists(pb.output));
  {
    RunWriter w(pb, 2, every);
    w.resume(pos);
    EXPECT_FALSE(fs::exists(pb.snapshot(1)));
    write_run(w, 101, steps);
    w.flush_interval(static_cast<double>(steps));
    w.finalize(meta(steps, every), {});
  }
  const RunReader a(dir.file("a.h5")), b(dir.file("b.h5"));
  ASSERT_EQ(a.datasets(), b.datasets());
  for (const std::string& ds : a.datasets()) EXPECT_EQ(a.raw(ds), b.raw(ds)) << ds;
}

TEST(RunFile, ResumeRefusesAShortSpool) {
  const test::ScratchDir dir;
  const RunPaths p = RunPaths::for_output(dir.file("c.h5"));
  {
    RunWriter w(p, 1, 1);
    w.start_fresh();
  }
  RunWriter w(p, 1, 1);
  EXPECT_THROW(w.resume(WriterPosition{10, 0, 0, {0, 0, 0, 0}}), RunFileError);
}

TEST(RunFile, ReaderRejectsMissingFile) {
  EXPECT_THROW(RunReader("/nonexistent/run.h5"), RunFileError);
}

}  // namespace
}  // namespace ssdrag::dem::io
