#pragma once
/// \file checkpoint.hpp
/// \brief Checkpoints: the engine's state and the run writer's position in one file written atomically.
///
/// Layout (native byte order): magic "SSDRAGCK", u32 format version, payload, u64 FNV-1a checksum of the
/// payload. A checkpoint names the case it belongs to by the FNV-1a hash of the case text; resuming with a
/// different case file is refused.
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "dem/simulation.hpp"

namespace ssdrag::dem::io {

/// Where the run writer stood when the checkpoint was taken (see run_writer.hpp).
struct WriterPosition {
  std::uint64_t force_records = 0;     ///< force samples in the force spool
  std::uint64_t snapshots = 0;         ///< snapshots written
  std::uint64_t interval_steps = 0;    ///< steps summed into the current (unfinished) force interval
  std::vector<double> interval_sum;    ///< their sums: per fixed particle Fx, Fy, Fz, contacts
};

struct Checkpoint {
  std::uint64_t case_hash = 0;   ///< fnv1a64 of the case text
  std::int32_t threads = 1;      ///< thread count of the run (bit-identical resume needs the same)
  std::string created_utc;       ///< creation time of the run (kept across resumes)
  EngineState engine;
  WriterPosition writer;
  /// Named state of other on-the-fly consumers (e.g. the averaging of issue 4), stored and returned as is.
  std::vector<std::pair<std::string, std::vector<std::byte>>> sections;
};

inline constexpr std::uint32_t checkpoint_format_version = 1;

/// Serialises and writes atomically (temporary file, fsync, rename). RunFileError on failure.
void write_checkpoint(const std::string& path, const Checkpoint& c);
/// Reads and verifies magic, version and checksum. RunFileError naming the file on any mismatch.
[[nodiscard]] Checkpoint read_checkpoint(const std::string& path);

/// The serialised form (for tests and for embedding).
[[nodiscard]] std::vector<std::byte> serialize_checkpoint(const Checkpoint& c);
/// Bytes the particle arrays of p take in a checkpoint or snapshot (each array: its length, then its data).
[[nodiscard]] std::size_t serialized_size(const ParticleState& p);
[[nodiscard]] Checkpoint deserialize_checkpoint(const std::vector<std::byte>& bytes, const std::string& what);

}  // namespace ssdrag::dem::io
