/// \file checkpoint.cpp
/// \brief Checkpoint (de)serialisation; see checkpoint.hpp for the layout.
#include "dem/io/checkpoint.hpp"

#include <cstring>

#include "dem/io/bytes.hpp"

namespace ssdrag::dem::io {

namespace {

constexpr char magic[8] = {'S', 'S', 'D', 'R', 'A', 'G', 'C', 'K'};

void put_particles(ByteWriter& w, const ParticleState& p) {
  w.put_vector(p.id);
  w.put_vector(p.material);
  w.put_vector(p.diameter_m);
  w.put_vector(p.density_kg_m3);
  w.put_vector(p.fixed);
  w.put_vector(p.position_m);
  w.put_vector(p.velocity_m_s);
  w.put_vector(p.angular_velocity_rad_s);
}

ParticleState get_particles(ByteReader& r) {
  ParticleState p;
  p.id = r.get_vector<std::uint64_t>();
  p.material = r.get_vector<std::size_t>();
  p.diameter_m = r.get_vector<double>();
  p.density_kg_m3 = r.get_vector<double>();
  p.fixed = r.get_vector<std::uint8_t>();
  p.position_m = r.get_vector<Vec3>();
  p.velocity_m_s = r.get_vector<Vec3>();
  p.angular_velocity_rad_s = r.get_vector<Vec3>();
  return p;
}

}  // namespace

std::size_t serialized_size(const ParticleState& p) {
  return ByteWriter::size_of_vector(p.id) + ByteWriter::size_of_vector(p.material) +
         ByteWriter::size_of_vector(p.diameter_m) + ByteWriter::size_of_vector(p.density_kg_m3) +
         ByteWriter::size_of_vector(p.fixed) + ByteWriter::size_of_vector(p.position_m) +
         ByteWriter::size_of_vector(p.velocity_m_s) + ByteWriter::size_of_vector(p.angular_velocity_rad_s);
}

std::vector<std::byte> serialize_checkpoint(const Checkpoint& c) {
  ByteWriter w;
  for (const char ch : magic) w.put(ch);
  w.put(checkpoint_format_version);
  constexpr std::size_t head = sizeof magic + sizeof(std::uint32_t);
  w.put(c.case_hash);
  w.put(c.threads);
  w.put_string(c.created_utc);
  const EngineState& e = c.engine;
  std::size_t size = serialized_size(e.particles) + ByteWriter::size_of_vector(e.force_N) +
                     ByteWriter::size_of_vector(e.torque_N_m) + ByteWriter::size_of_vector(e.history) +
                     ByteWriter::size_of_vector(e.extra) + ByteWriter::size_of_vector(c.writer.interval_sum) + 256;
  for (const auto& [name, data] : c.sections) size += 2 * sizeof(std::uint64_t) + name.size() + data.size();
  w.reserve_more(size);
  put_particles(w, e.particles);
  w.put_vector(e.force_N);
  w.put_vector(e.torque_N_m);
  w.put_vector(e.history);
  w.put(e.step);
  w.put(e.time_s);
  w.put(e.removed);
  w.put(e.removed_momentum_kg_m_s);
  w.put_vector(e.extra);
  w.put(c.writer.force_records);
  w.put(c.writer.snapshots);
  w.put(c.writer.interval_steps);
  w.put_vector(c.writer.interval_sum);
  w.put<std::uint64_t>(c.sections.size());
  for (const auto& [name, data] : c.sections) {
    w.put_string(name);
    w.put_vector(data);
  }
  const std::uint64_t sum = fnv1a64(w.bytes().data() + head, w.bytes().size() - head);
  w.put(sum);
  return std::move(w.bytes());
}

Checkpoint deserialize_checkpoint(const std::vector<std::byte>& bytes, const std::string& what) {
  constexpr std::size_t head = sizeof magic + sizeof(std::uint32_t);
  if (bytes.size() < head + sizeof(std::uint64_t) || std::memcmp(bytes.data(), magic, sizeof magic) != 0) {
    throw RunFileError(what + ": not an ssdrag-dem checkpoint");
  }
  std::uint32_t version = 0;
  std::memcpy(&version, bytes.data() + sizeof magic, sizeof version);
  if (version != checkpoint_format_version) {
    throw RunFileError(what + ": checkpoint format version " + std::to_string(version) + ", this program reads " +
                       std::to_string(checkpoint_format_version));
  }
  const std::size_t payload_size = bytes.size() - head - sizeof(std::uint64_t);
  std::uint64_t sum = 0;
  std::memcpy(&sum, bytes.data() + head + payload_size, sizeof sum);
  if (sum != fnv1a64(bytes.data() + head, payload_size)) throw RunFileError(what + ": checkpoint checksum mismatch");

  ByteReader r(bytes.data() + head, payload_size, what);
  Checkpoint c;
  c.case_hash = r.get<std::uint64_t>();
  c.threads = r.get<std::int32_t>();
  c.created_utc = r.get_string();
  EngineState& e = c.engine;
  e.particles = get_particles(r);
  e.force_N = r.get_vector<Vec3>();
  e.torque_N_m = r.get_vector<Vec3>();
  e.history = r.get_vector<ContactHistoryEntry>();
  e.step = r.get<std::uint64_t>();
  e.time_s = r.get<double>();
  e.removed = r.get<std::uint64_t>();
  e.removed_momentum_kg_m_s = r.get<Vec3>();
  e.extra = r.get_vector<double>();
  c.writer.force_records = r.get<std::uint64_t>();
  c.writer.snapshots = r.get<std::uint64_t>();
  c.writer.interval_steps = r.get<std::uint64_t>();
  c.writer.interval_sum = r.get_vector<double>();
  const auto n = r.get<std::uint64_t>();
  for (std::uint64_t i = 0; i < n; ++i) {
    std::string name = r.get_string();
    c.sections.emplace_back(std::move(name), r.get_vector<std::byte>());
  }
  if (r.remaining() != 0) throw RunFileError(what + ": trailing data in checkpoint");
  return c;
}

void write_checkpoint(const std::string& path, const Checkpoint& c) {
  write_file_atomically(path, serialize_checkpoint(c));
}

Checkpoint read_checkpoint(const std::string& path) { return deserialize_checkpoint(read_whole_file(path), path); }

}  // namespace ssdrag::dem::io
