/// \file averager.cpp
/// \brief The on-the-fly averager: force bins every step, CV samples every k steps, checkpointable state.
#include "dem/averaging/averager.hpp"

#include <cstring>
#include <string>

#include "dem/averaging/run_file.hpp"
#include "ssdrag/error.hpp"

namespace ssdrag::dem::averaging {
namespace {

constexpr std::uint64_t kMagic = 0x5353415645524731ull;  // "SSAVERG1"

class Writer {
 public:
  template <class T>
  void put(const T& v) {
    const auto* p = reinterpret_cast<const std::byte*>(&v);
    out.insert(out.end(), p, p + sizeof(T));
  }
  template <class T>
  void put_vector(const std::vector<T>& v) {
    put(static_cast<std::uint64_t>(v.size()));
    const auto* p = reinterpret_cast<const std::byte*>(v.data());
    out.insert(out.end(), p, p + v.size() * sizeof(T));
  }
  std::vector<std::byte> out;
};

class Reader {
 public:
  explicit Reader(std::span<const std::byte> b) : bytes(b) {}
  template <class T>
  T get() {
    need(sizeof(T));
    T v;
    std::memcpy(&v, bytes.data() + pos, sizeof(T));
    pos += sizeof(T);
    return v;
  }
  template <class T>
  std::vector<T> get_vector() {
    const auto n = get<std::uint64_t>();
    if (n > bytes.size() / sizeof(T)) fail();
    need(static_cast<std::size_t>(n) * sizeof(T));
    std::vector<T> v(static_cast<std::size_t>(n));
    std::memcpy(v.data(), bytes.data() + pos, v.size() * sizeof(T));
    pos += v.size() * sizeof(T);
    return v;
  }
  void need(std::size_t n) const {
    if (pos + n > bytes.size()) fail();
  }
  [[noreturn]] static void fail() {
    throw ssdrag::InvalidArgument("averaging: the checkpoint section '" + std::string(checkpoint_section) +
                                  "' is truncated or corrupt");
  }
  std::span<const std::byte> bytes;
  std::size_t pos = 0;
};

}  // namespace

Averager::Averager(Config config)
    : config_(std::move(config)), cvs_(config_.centre_m, (validate(config_), config_.edges_m())) {
  scratch_.assign(cvs_.size() * sample_fields, 0.0);
}

void Averager::close_bin(std::uint64_t step) {
  if (open_.steps == 0) return;
  open_.last_step = step;
  raw_.force.push_back(open_);
  open_ = ForceBin{};
}

void Averager::add_step(std::uint64_t step, const Vec3& f, std::size_t contacts) {
  if (step <= last_step_) {
    throw ssdrag::InvalidArgument("averaging: step " + std::to_string(step) + " given after step " +
                                  std::to_string(last_step_) + " (steps must increase)");
  }
  last_step_ = step;
  open_.sum_force_N += f;
  open_.sum_contacts += static_cast<double>(contacts);
  ++open_.steps;
  open_.last_step = step;
  // Bins end on multiples of the sample interval (and never straddle a window when N_t is such a multiple).
  const std::uint64_t nt = config_.window_steps();
  if (step % config_.options.sample_every == 0 || step % nt == 0) close_bin(step);
}

void Averager::add_sample(std::uint64_t step, const ParticleState& p) {
  add_sample(step, p.position_m, p.velocity_m_s, p.diameter_m, p.density_kg_m3, p.fixed);
}

void Averager::add_sample(std::uint64_t step, std::span<const Vec3> position_m, std::span<const Vec3> velocity_m_s,
                          std::span<const double> diameter_m, std::span<const double> density_kg_m3,
                          std::span<const std::uint8_t> fixed) {
  std::fill(scratch_.begin(), scratch_.end(), 0.0);
  cvs_.accumulate(position_m, velocity_m_s, diameter_m, density_kg_m3, fixed, scratch_);
  add_sample_sums(step, scratch_);
}

std::vector<double> Averager::sample_sums(const ParticleState& p) const {
  std::vector<double> sums(cvs_.size() * sample_fields, 0.0);
  cvs_.accumulate(p.position_m, p.velocity_m_s, p.diameter_m, p.density_kg_m3, p.fixed, sums);
  return sums;
}

void Averager::add_sample_sums(std::uint64_t step, std::span<const double> sums) {
  if (sums.size() != scratch_.size()) {
    throw ssdrag::InvalidArgument("averaging: a sample's sums have " + std::to_string(sums.size()) +
                                  " values, expected " + std::to_string(scratch_.size()));
  }
  // A repeated or earlier sample would be counted twice or in the wrong window. The last step is read from the
  // recorded series (part of the checkpoint), so the check holds after restore_state too.
  if (!raw_.sample_step.empty() && step <= raw_.sample_step.back()) {
    throw ssdrag::InvalidArgument("averaging: sample at step " + std::to_string(step) +
                                  " given after the sample at step " + std::to_string(raw_.sample_step.back()) +
                                  " (sample steps must increase)");
  }
  raw_.sample_step.push_back(step);
  raw_.sample_sums.insert(raw_.sample_sums.end(), sums.begin(), sums.end());
}

std::vector<std::byte> Averager::save_state() const {
  Writer w;
  w.put(kMagic);
  w.put(static_cast<std::uint64_t>(cvs_.size()));
  w.put(config_.options.sample_every);
  w.put(config_.window_steps());
  w.put(last_step_);
  w.put(open_);
  w.put_vector(raw_.force);
  w.put_vector(raw_.sample_step);
  w.put_vector(raw_.sample_sums);
  return std::move(w.out);
}

void Averager::restore_state(std::span<const std::byte> bytes) {
  Reader r(bytes);
  if (r.get<std::uint64_t>() != kMagic) Reader::fail();
  const auto m = r.get<std::uint64_t>();
  const auto k = r.get<std::uint64_t>();
  const auto nt = r.get<std::uint64_t>();
  if (m != cvs_.size() || k != config_.options.sample_every || nt != config_.window_steps()) {
    throw ssdrag::InvalidArgument("averaging: the checkpointed averaging used other CVs, sample_every or window "
                                  "than the case now asks for");
  }
  last_step_ = r.get<std::uint64_t>();
  open_ = r.get<ForceBin>();
  RawSeries raw;
  raw.force = r.get_vector<ForceBin>();
  raw.sample_step = r.get_vector<std::uint64_t>();
  raw.sample_sums = r.get_vector<double>();
  if (raw.sample_sums.size() != raw.sample_step.size() * m * sample_fields) Reader::fail();
  raw_ = std::move(raw);
}

RawSeries Averager::series() const {
  RawSeries r = raw_;
  if (open_.steps > 0) r.force.push_back(open_);
  return r;
}

Results Averager::results() const { return compute(config_, cvs_.edges_m(), series()); }

void Averager::write(std::int64_t h5_file) const {
  const RawSeries raw = series();
  write_results(h5_file, config_, compute(config_, cvs_.edges_m(), raw), raw, "on the fly", true);
}

}  // namespace ssdrag::dem::averaging
