#pragma once
/// \file run_writer.hpp
/// \brief The run file (HDF5) and how it is produced so that a crash never leaves a half-written one.
///
/// While a run goes on, its data goes to a spool directory beside the run file (RUN.h5.spool/): the force
/// samples to an append-only record file, each snapshot to its own file written atomically, the checkpoint
/// to checkpoint.bin (atomically). A checkpoint records how many force records and snapshots were on disk
/// (fsync'ed) when it was taken; resuming cuts the spool back to that point, so a run killed at any moment and
/// resumed produces the same data as one never interrupted. At the end the run file is written as
/// RUN.h5.partial, fsync'ed and renamed to RUN.h5, the XDMF file RUN.xmf is written beside it, and the spool
/// is removed. Memory stays bounded: records are copied from the spool in blocks into chunked, extendible
/// datasets.
///
/// The layout of the run file is documented in dem/README.md ("Run file").
#include <cstddef>
#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "dem/io/background_files.hpp"
#include "dem/io/checkpoint.hpp"
#include "dem/simulation.hpp"
#include "dem/vec3.hpp"

namespace ssdrag::dem::io {

/// Every file that belongs to the run file OUT.
struct RunPaths {
  std::string output;       ///< OUT (the finished run file)
  std::string partial;      ///< OUT.partial (the run file while it is being assembled)
  std::string spool_dir;    ///< OUT.spool/
  std::string force_spool;  ///< OUT.spool/force.bin
  std::string checkpoint;   ///< OUT.spool/checkpoint.bin
  std::string xdmf;         ///< OUT with .h5 replaced by .xmf (or OUT.xmf)
  [[nodiscard]] std::string snapshot(std::uint64_t k) const;  ///< OUT.spool/snapshot-K.bin
  [[nodiscard]] static RunPaths for_output(const std::string& output);
};

/// What the run file says about the run besides the recorded data.
struct RunMetadata {
  std::string software_version;
  std::string case_text;
  std::string case_file;
  std::string created_utc;  ///< ISO 8601, e.g. 2026-12-13T05:30:00Z
  int threads = 1;
  double time_step_s = 0.0;
  std::uint64_t steps = 0;
  std::uint64_t force_every = 1;
  std::vector<std::string> fixed_names;  ///< recording order: big first
  std::vector<std::uint64_t> fixed_ids;
  std::uint64_t initial_count = 0;
  std::uint64_t stream_count = 0;
  double stream_target_fraction = 0.0;
  double stream_achieved_fraction = 0.0;  ///< /particles/initial_solid_fraction
};

/// Counters known only at the end.
struct RunTotals {
  std::uint64_t removed = 0;
  Vec3 removed_momentum_kg_m_s{};
  std::uint64_t final_count = 0;
};

/// Current UTC time as ISO 8601.
[[nodiscard]] std::string utc_now_iso8601();

class RunWriter {
 public:
  /// `fixed_count` fixed particles are recorded per force sample; `force_every` steps per sample.
  /// background_files: snapshots and write_file() are written on a thread of their own (BackgroundFiles).
  RunWriter(RunPaths paths, std::size_t fixed_count, std::uint64_t force_every, bool background_files = false);
  ~RunWriter();
  RunWriter(const RunWriter&) = delete;
  RunWriter& operator=(const RunWriter&) = delete;

  /// A new run: creates the spool directory and empties it.
  void start_fresh();
  /// Continues from a checkpoint: the force spool is cut back to `pos.force_records` records, snapshot files
  /// from index `pos.snapshots` on are deleted, the interval sums are restored.
  void resume(const WriterPosition& pos);

  /// Adds one step's forces (per fixed particle, [N]) and contact counts; emits a force sample (the interval
  /// mean) every force_every steps, stamped with `time_s` of the interval's last step.
  void add_step(double time_s, std::span<const Vec3> force_N, std::span<const std::size_t> contacts);
  /// Emits the unfinished interval (mean over the steps it holds), if any. Called once at the end.
  void flush_interval(double time_s);
  /// Writes snapshot number position().snapshots (particles sorted by id) atomically (now, or in the
  /// background after the files handed over before).
  void write_snapshot(std::uint64_t step, double time_s, ParticleState particles);
  /// Writes another file of the run (a checkpoint) atomically, in order with the snapshots.
  void write_file(std::string path, std::function<std::vector<std::byte>()> make_bytes);
  /// Waits until every snapshot and file handed over is on disk (rethrows a write's error).
  void wait_for_files();
  /// Makes every force record emitted so far durable (write + fsync). Call before writing a checkpoint.
  void sync();
  [[nodiscard]] WriterPosition position() const;

  /// Assembles the run file from the spool (OUT.partial -> fsync -> rename to OUT), writes the XDMF file and
  /// removes the spool. `extra`, if given, is called with the open HDF5 file id (hid_t) before it is closed,
  /// so that other on-the-fly results (issue 4's /averaging) land in the same file.
  void finalize(const RunMetadata& meta, const RunTotals& totals,
                const std::function<void(std::int64_t h5_file)>& extra = {});

  /// Simulates a kill for tests: writes out part of the buffered records (the last one torn) and closes the
  /// spool without syncing, leaving the spool as a crash would.
  void abandon_as_if_killed();

  [[nodiscard]] const RunPaths& paths() const { return paths_; }
  [[nodiscard]] std::size_t record_doubles() const { return 1 + 4 * fixed_count_; }

 private:
  void emit(double time_s);
  void write_buffer();

  RunPaths paths_;
  BackgroundFiles files_;
  std::size_t fixed_count_;
  std::uint64_t force_every_;
  int fd_ = -1;
  std::vector<double> buffer_;   ///< records not yet written to the spool
  std::uint64_t records_ = 0;    ///< records emitted (written or buffered)
  std::uint64_t snapshots_ = 0;
  std::uint64_t interval_steps_ = 0;
  std::vector<double> interval_sum_;
};

/// Writes the XDMF file that lets ParaView open the run file's snapshots as a time series of points.
/// `h5_name` is the run file's name as seen from the XDMF file's directory.
struct XdmfSnapshot {
  std::uint64_t index = 0;
  double time_s = 0.0;
  std::uint64_t count = 0;
};
void write_xdmf(const std::string& path, const std::string& h5_name, const std::vector<XdmfSnapshot>& snapshots);

}  // namespace ssdrag::dem::io
