/// \file run_writer.cpp
/// \brief Spool during the run, HDF5 run file and XDMF at the end (see run_writer.hpp).
#include "dem/io/run_writer.hpp"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <memory>
#include <numeric>
#include <optional>
#include <sstream>

#include <fcntl.h>
#include <unistd.h>

#include "dem/io/bytes.hpp"
#include "dem/io/checkpoint.hpp"
#include "ssdrag/detail/atomic_file.hpp"
#include "ssdrag/detail/number_text.hpp"
#include "h5.hpp"

namespace ssdrag::dem::io {

namespace fs = std::filesystem;

namespace {

constexpr char snapshot_magic[8] = {'S', 'S', 'D', 'S', 'N', 'A', 'P', '1'};
constexpr std::size_t block_records = 65536;  // records copied per block at the end (bounded memory)

[[noreturn]] void sys_fail(const std::string& what, const std::string& path) {
  throw RunFileError(path + ": cannot " + what + ": " + std::strerror(errno));
}

struct SnapshotData {
  std::uint64_t step = 0;
  double time_s = 0.0;
  ParticleState p;
};

SnapshotData read_snapshot(const std::string& path) {
  const std::vector<std::byte> bytes = read_whole_file(path);
  if (bytes.size() < sizeof snapshot_magic || std::memcmp(bytes.data(), snapshot_magic, sizeof snapshot_magic) != 0) {
    throw RunFileError(path + ": not an ssdrag-dem snapshot spool file");
  }
  ByteReader r(bytes.data() + sizeof snapshot_magic, bytes.size() - sizeof snapshot_magic, path);
  SnapshotData s;
  s.step = r.get<std::uint64_t>();
  s.time_s = r.get<double>();
  s.p.id = r.get_vector<std::uint64_t>();
  s.p.material = r.get_vector<std::size_t>();
  s.p.diameter_m = r.get_vector<double>();
  s.p.density_kg_m3 = r.get_vector<double>();
  s.p.fixed = r.get_vector<std::uint8_t>();
  s.p.position_m = r.get_vector<Vec3>();
  s.p.velocity_m_s = r.get_vector<Vec3>();
  s.p.angular_velocity_rad_s = r.get_vector<Vec3>();
  return s;
}

void fsync_file(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) sys_fail("open", path);
  if (::fsync(fd) != 0) { ::close(fd); sys_fail("fsync", path); }
  ::close(fd);
}

std::string xml_escape(const std::string& s) {
  std::string o;
  for (const char ch : s) {
    switch (ch) {
      case '&': o += "&amp;"; break;
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '"': o += "&quot;"; break;
      default: o += ch;
    }
  }
  return o;
}

}  // namespace

std::string RunPaths::snapshot(std::uint64_t k) const {
  char buf[32];
  std::snprintf(buf, sizeof buf, "snapshot-%06llu.bin", static_cast<unsigned long long>(k));
  return spool_dir + "/" + buf;
}

RunPaths RunPaths::for_output(const std::string& requested) {
  // A link at -o is written through (the run file takes its target's place; the files beside it go beside
  // the target); what may not be written there at all, check_output_paths refuses before the run.
  const std::string output = ssdrag::detail::output_target(requested).path.string();
  RunPaths p;
  p.output = output;
  p.partial = output + ".partial";
  p.spool_dir = output + ".spool";
  p.force_spool = p.spool_dir + "/force.bin";
  p.checkpoint = p.spool_dir + "/checkpoint.bin";
  const fs::path o(output);
  p.xdmf = o.extension() == ".h5" ? fs::path(o).replace_extension(".xmf").string() : output + ".xmf";
  return p;
}

std::string utc_now_iso8601() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

RunWriter::RunWriter(RunPaths paths, std::size_t fixed_count, std::uint64_t force_every, bool background_files)
    : paths_(std::move(paths)), files_(background_files), fixed_count_(fixed_count),
      force_every_(std::max<std::uint64_t>(force_every, 1)), interval_sum_(4 * fixed_count, 0.0) {}

RunWriter::~RunWriter() {
  if (fd_ >= 0) ::close(fd_);
}

void RunWriter::start_fresh() {
  std::error_code ec;
  fs::remove_all(paths_.spool_dir, ec);
  fs::create_directories(paths_.spool_dir, ec);
  if (ec) throw RunFileError(paths_.spool_dir + ": cannot create the spool directory: " + ec.message());
  fd_ = ::open(paths_.force_spool.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0) sys_fail("create", paths_.force_spool);
  ssdrag::detail::sync_directory_of(paths_.force_spool);
  buffer_.clear();
  records_ = snapshots_ = interval_steps_ = 0;
  std::fill(interval_sum_.begin(), interval_sum_.end(), 0.0);
}

void RunWriter::resume(const WriterPosition& pos) {
  if (pos.interval_sum.size() != interval_sum_.size()) {
    throw RunFileError(paths_.checkpoint + ": the checkpoint records " + std::to_string(pos.interval_sum.size() / 4) +
                       " fixed particles, the case has " + std::to_string(fixed_count_));
  }
  fd_ = ::open(paths_.force_spool.c_str(), O_WRONLY | O_CLOEXEC);
  if (fd_ < 0) sys_fail("open", paths_.force_spool);
  const auto bytes = static_cast<off_t>(pos.force_records * record_doubles() * sizeof(double));
  const off_t size = ::lseek(fd_, 0, SEEK_END);
  if (size < bytes) {
    throw RunFileError(paths_.force_spool + ": holds fewer force records than its checkpoint says were synced");
  }
  if (::ftruncate(fd_, bytes) != 0) sys_fail("truncate", paths_.force_spool);
  if (::lseek(fd_, bytes, SEEK_SET) != bytes) sys_fail("seek", paths_.force_spool);
  for (std::uint64_t k = pos.snapshots;; ++k) {
    std::error_code ec;
    if (!fs::remove(paths_.snapshot(k), ec)) break;
  }
  buffer_.clear();
  records_ = pos.force_records;
  snapshots_ = pos.snapshots;
  interval_steps_ = pos.interval_steps;
  interval_sum_ = pos.interval_sum;
}

void RunWriter::add_step(double time_s, std::span<const Vec3> force_N, std::span<const std::size_t> contacts) {
  for (std::size_t k = 0; k < fixed_count_; ++k) {
    interval_sum_[4 * k + 0] += force_N[k].x;
    interval_sum_[4 * k + 1] += force_N[k].y;
    interval_sum_[4 * k + 2] += force_N[k].z;
    interval_sum_[4 * k + 3] += static_cast<double>(contacts[k]);
  }
  if (++interval_steps_ == force_every_) emit(time_s);
}

void RunWriter::flush_interval(double time_s) {
  if (interval_steps_ > 0) emit(time_s);
}

void RunWriter::emit(double time_s) {
  buffer_.push_back(time_s);
  const double n = static_cast<double>(interval_steps_);
  for (const double s : interval_sum_) buffer_.push_back(interval_steps_ == 1 ? s : s / n);
  std::fill(interval_sum_.begin(), interval_sum_.end(), 0.0);
  interval_steps_ = 0;
  ++records_;
  if (buffer_.size() * sizeof(double) >= (1U << 20)) write_buffer();
}

void RunWriter::write_buffer() {
  const auto* p = reinterpret_cast<const char*>(buffer_.data());
  std::size_t left = buffer_.size() * sizeof(double);
  while (left > 0) {
    const ssize_t w = ::write(fd_, p, left);
    if (w < 0) {
      if (errno == EINTR) continue;
      sys_fail("write", paths_.force_spool);
    }
    p += w;
    left -= static_cast<std::size_t>(w);
  }
  buffer_.clear();
}

void RunWriter::sync() {
  write_buffer();
  if (::fsync(fd_) != 0) sys_fail("fsync", paths_.force_spool);
}

WriterPosition RunWriter::position() const {
  return WriterPosition{records_, snapshots_, interval_steps_, interval_sum_};
}

void RunWriter::write_snapshot(std::uint64_t step, double time_s, ParticleState particles) {
  auto p = std::make_shared<const ParticleState>(std::move(particles));
  files_.write(paths_.snapshot(snapshots_), [p, step, time_s] {
    const std::size_t n = p->id.size();
    std::vector<std::size_t> order(n);
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::sort(order.begin(), order.end(), [&p](std::size_t a, std::size_t b) { return p->id[a] < p->id[b]; });
    const auto sorted = [&order](const auto& v) {
      std::remove_cvref_t<decltype(v)> out(v.size());
      for (std::size_t i = 0; i < v.size(); ++i) out[i] = v[order[i]];
      return out;
    };
    ByteWriter w;
    w.reserve_more(sizeof snapshot_magic + sizeof step + sizeof time_s + serialized_size(*p));
    for (const char c : snapshot_magic) w.put(c);
    w.put(step);
    w.put(time_s);
    w.put_vector(sorted(p->id));
    w.put_vector(sorted(p->material));
    w.put_vector(sorted(p->diameter_m));
    w.put_vector(sorted(p->density_kg_m3));
    w.put_vector(sorted(p->fixed));
    w.put_vector(sorted(p->position_m));
    w.put_vector(sorted(p->velocity_m_s));
    w.put_vector(sorted(p->angular_velocity_rad_s));
    return std::move(w.bytes());
  });
  ++snapshots_;
}

void RunWriter::write_file(std::string path, std::function<std::vector<std::byte>()> make_bytes) {
  files_.write(std::move(path), std::move(make_bytes));
}

void RunWriter::wait_for_files() { files_.wait(); }

void RunWriter::abandon_as_if_killed() {
  files_.wait();  // as if killed after the files handed over reached the disk
  if (fd_ < 0) return;
  // A crash can leave any prefix of the buffered bytes on disk, even a torn record: keep all but half a record.
  const std::size_t rec = record_doubles();
  if (buffer_.size() >= rec) buffer_.resize(buffer_.size() - rec / 2 - 1);
  write_buffer();
  ::close(fd_);
  fd_ = -1;
}

void RunWriter::finalize(const RunMetadata& meta, const RunTotals& totals,
                         const std::function<void(std::int64_t)>& extra) {
  files_.wait();  // the snapshots are read back below
  sync();
  ::close(fd_);
  fd_ = -1;
  std::vector<XdmfSnapshot> xdmf;
  {
    h5::Handle file = h5::create_file(paths_.partial);
    h5::attr_string(file, "format", "ssdrag-dem run file");
    h5::attr_i64(file, "format_version", 1);
    h5::attr_string(file, "software_version", meta.software_version);
    h5::attr_string(file, "case_toml", meta.case_text);
    h5::attr_string(file, "case_file", meta.case_file);
    h5::attr_string(file, "created", meta.created_utc);
    h5::attr_i64(file, "threads", meta.threads);
    h5::attr_double(file, "time_step", meta.time_step_s);
    h5::attr_u64(file, "steps", meta.steps);

    // /force: copied from the spool in blocks into chunked, extendible datasets.
    {
      h5::Handle g = h5::create_group(file, "force");
      h5::attr_u64(g, "force_every", meta.force_every);
      h5::attr_string(g, "sampling",
                      meta.force_every == 1
                          ? "every step: the contact force from the step's force evaluation, stamped with its time"
                          : "interval means over force_every steps, stamped with the time of the interval's last "
                            "step (the last interval may be shorter)");
      std::string names;
      for (std::size_t i = 0; i < meta.fixed_names.size(); ++i) names += (i ? "," : "") + meta.fixed_names[i];
      h5::attr_string(g, "fixed_names", names);
      if (!meta.fixed_ids.empty()) {
        h5::write_dataset(g, "fixed_id", H5T_NATIVE_UINT64, {meta.fixed_ids.size()}, meta.fixed_ids.data(), "1", false);
      }
      const auto k = static_cast<hsize_t>(fixed_count_);
      constexpr hsize_t chunk = 16384;
      const int zt = meta.threads;  // deflate threads (the run's: nothing else runs now)
      h5::Appendable time(g, "time", H5T_NATIVE_DOUBLE, {}, chunk, "s", zt);
      std::optional<h5::Appendable> big, contacts, fixed, fixed_contacts;
      if (k >= 1) {
        big.emplace(g, "big", H5T_NATIVE_DOUBLE, std::vector<hsize_t>{3}, chunk, "N", zt);
        contacts.emplace(g, "contacts", H5T_NATIVE_DOUBLE, std::vector<hsize_t>{}, chunk, "1", zt);
        h5::attr_string(big->id(), "description", "net contact force on the big (first fixed) particle");
        h5::attr_string(contacts->id(), "description",
                        "number of particles touching the big particle (interval mean if force_every > 1)");
      }
      if (k >= 2) {
        fixed.emplace(g, "fixed", H5T_NATIVE_DOUBLE, std::vector<hsize_t>{k, 3}, chunk, "N", zt);
        fixed_contacts.emplace(g, "fixed_contacts", H5T_NATIVE_DOUBLE, std::vector<hsize_t>{k}, chunk, "1", zt);
      }
      const std::size_t rec = record_doubles();
      const int in = ::open(paths_.force_spool.c_str(), O_RDONLY | O_CLOEXEC);
      if (in < 0) sys_fail("open", paths_.force_spool);
      std::vector<double> block, t, b, c, f, fc;
      for (std::uint64_t done = 0; done < records_;) {
        const std::size_t n = static_cast<std::size_t>(std::min<std::uint64_t>(block_records, records_ - done));
        block.resize(n * rec);
        const std::size_t want = block.size() * sizeof(double);
        const ssize_t got = ::pread(in, block.data(), want, static_cast<off_t>(done * rec * sizeof(double)));
        if (got != static_cast<ssize_t>(want)) {
          ::close(in);
          throw RunFileError(paths_.force_spool + ": shorter than the " + std::to_string(records_) + " records expected");
        }
        t.resize(n); b.resize(3 * n); c.resize(n); f.resize(3 * n * k); fc.resize(n * k);
        for (std::size_t i = 0; i < n; ++i) {
          const double* r = block.data() + i * rec;
          t[i] = r[0];
          for (std::size_t j = 0; j < fixed_count_; ++j) {
            for (std::size_t a = 0; a < 3; ++a) f[(i * fixed_count_ + j) * 3 + a] = r[1 + 4 * j + a];
            fc[i * fixed_count_ + j] = r[1 + 4 * j + 3];
          }
          if (k >= 1) {
            for (std::size_t a = 0; a < 3; ++a) b[3 * i + a] = r[1 + a];
            c[i] = r[4];
          }
        }
        time.append(t.data(), n);
        if (big) { big->append(b.data(), n); contacts->append(c.data(), n); }
        if (fixed) { fixed->append(f.data(), n); fixed_contacts->append(fc.data(), n); }
        done += n;
      }
      ::close(in);
    }

    // /particles
    {
      h5::Handle g = h5::create_group(file, "particles");
      h5::write_scalar(g, "removed", H5T_NATIVE_UINT64, &totals.removed, "1");
      const double mom[3] = {totals.removed_momentum_kg_m_s.x, totals.removed_momentum_kg_m_s.y,
                             totals.removed_momentum_kg_m_s.z};
      h5::write_dataset(g, "removed_momentum", H5T_NATIVE_DOUBLE, {3}, mom, "kg m/s", false);
      h5::write_scalar(g, "initial_solid_fraction", H5T_NATIVE_DOUBLE, &meta.stream_achieved_fraction, "1");
      h5::write_scalar(g, "target_solid_fraction", H5T_NATIVE_DOUBLE, &meta.stream_target_fraction, "1");
      h5::write_scalar(g, "initial_count", H5T_NATIVE_UINT64, &meta.initial_count, "1");
      h5::write_scalar(g, "stream_count", H5T_NATIVE_UINT64, &meta.stream_count, "1");
      h5::write_scalar(g, "final_count", H5T_NATIVE_UINT64, &totals.final_count, "1");
    }

    // /snapshots/<k>
    {
      h5::Handle g = h5::create_group(file, "snapshots");
      h5::attr_u64(g, "count", snapshots_);
      for (std::uint64_t k = 0; k < snapshots_; ++k) {
        const SnapshotData s = read_snapshot(paths_.snapshot(k));
        const std::string name = std::to_string(k);
        h5::Handle sg = h5::create_group(g, name);
        h5::attr_double(sg, "time", s.time_s);
        h5::attr_string(sg, "time_units", "s");
        h5::attr_u64(sg, "step", s.step);
        const hsize_t n = s.p.id.size();
        std::vector<std::uint64_t> mat(s.p.material.begin(), s.p.material.end());
        const auto put = [&](const char* ds, hid_t type, const std::vector<hsize_t>& dims, const void* data,
                             const char* units) {
          h5::write_dataset(sg, ds, type, dims, data, units, true, meta.threads);  // deflated on the run's threads
        };
        put("position", H5T_NATIVE_DOUBLE, {n, 3}, s.p.position_m.data(), "m");
        put("velocity", H5T_NATIVE_DOUBLE, {n, 3}, s.p.velocity_m_s.data(), "m/s");
        put("angular_velocity", H5T_NATIVE_DOUBLE, {n, 3}, s.p.angular_velocity_rad_s.data(), "rad/s");
        put("diameter", H5T_NATIVE_DOUBLE, {n}, s.p.diameter_m.data(), "m");
        put("density", H5T_NATIVE_DOUBLE, {n}, s.p.density_kg_m3.data(), "kg/m^3");
        put("fixed", H5T_NATIVE_UINT8, {n}, s.p.fixed.data(), "1");
        put("id", H5T_NATIVE_UINT64, {n}, s.p.id.data(), "1");
        put("material", H5T_NATIVE_UINT64, {n}, mat.data(), "1");
        xdmf.push_back({k, s.time_s, n});
      }
    }
    if (extra) extra(static_cast<std::int64_t>(file.get()));
    h5::check(H5Fflush(file, H5F_SCOPE_GLOBAL), "flush " + paths_.partial);
  }
  fsync_file(paths_.partial);
  if (std::rename(paths_.partial.c_str(), paths_.output.c_str()) != 0) sys_fail("rename to " + paths_.output, paths_.partial);
  ssdrag::detail::sync_directory_of(paths_.output);
  write_xdmf(paths_.xdmf, fs::path(paths_.output).filename().string(), xdmf);
  std::error_code ec;
  fs::remove_all(paths_.spool_dir, ec);
}

void write_xdmf(const std::string& path, const std::string& h5_name, const std::vector<XdmfSnapshot>& snapshots) {
  std::ostringstream x;
  const std::string file = xml_escape(h5_name);
  x << "<?xml version=\"1.0\" ?>\n<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n<Xdmf Version=\"3.0\">\n <Domain>\n"
    << "  <Grid Name=\"snapshots\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (const auto& s : snapshots) {
    const std::string base = file + ":/snapshots/" + std::to_string(s.index) + "/";
    const std::string n = std::to_string(s.count);
    const auto item = [&](const std::string& ds, const char* type, int precision, bool vec) {
      std::ostringstream d;
      d << "<DataItem Dimensions=\"" << n << (vec ? " 3" : "") << "\" NumberType=\"" << type << "\" Precision=\""
        << precision << "\" Format=\"HDF\">" << base << ds << "</DataItem>";
      return d.str();
    };
    x << "   <Grid Name=\"snapshot " << s.index << "\" GridType=\"Uniform\">\n"
      << "    <Time Value=\"" << ssdrag::detail::shortest_round_trip(s.time_s) << "\"/>\n"  // 0.04, as ParaView shows it
      << "    <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << n << "\" NodesPerElement=\"1\"/>\n"
      << "    <Geometry GeometryType=\"XYZ\">\n     " << item("position", "Float", 8, true) << "\n    </Geometry>\n";
    const struct { const char* name; const char* type; int prec; bool vec; } attrs[] = {
        {"velocity", "Float", 8, true}, {"angular_velocity", "Float", 8, true}, {"diameter", "Float", 8, false},
        {"density", "Float", 8, false}, {"fixed", "UChar", 1, false},         {"id", "UInt", 8, false},
        {"material", "UInt", 8, false}};  // the case's material index: colour a sand / biomass mix by it
    for (const auto& a : attrs) {
      x << "    <Attribute Name=\"" << a.name << "\" AttributeType=\"" << (a.vec ? "Vector" : "Scalar")
        << "\" Center=\"Node\">\n     " << item(a.name, a.type, a.prec, a.vec) << "\n    </Attribute>\n";
    }
    x << "   </Grid>\n";
  }
  x << "  </Grid>\n </Domain>\n</Xdmf>\n";
  const std::string s = x.str();
  std::vector<std::byte> bytes(s.size());
  std::memcpy(bytes.data(), s.data(), s.size());
  write_file_atomically(path, bytes);
}

}  // namespace ssdrag::dem::io
