#pragma once
/// \file averager.hpp
/// \brief The on-the-fly averaging of a DEM run (issue 4): fed the force on the big particle every step and,
/// every `sample_every` steps, the particle state; its state goes into the run's checkpoints; at the end it
/// writes /averaging, /summary and /cv_samples into the run file (layout: docs/averaging.md).
///
/// Use from the run loop (after each Simulation::step(), s = sim.step_count()):
///   averager.add_step(s, sim.fixed_force_N(0), sim.fixed_contacts(0));
///   if (averager.sample_due(s)) averager.add_sample(s, sim.particles());
/// At a checkpoint: store save_state() as the section "averaging"; on resume restore_state() it.
/// At the end: averager.write(h5_file) from RunWriter::finalize's `extra` callback.
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "dem/averaging/control_volumes.hpp"
#include "dem/averaging/options.hpp"
#include "dem/averaging/windows.hpp"
#include "dem/simulation.hpp"
#include "dem/vec3.hpp"

namespace ssdrag::dem::averaging {

/// Name of the checkpoint section that holds the averager's state.
inline constexpr const char* checkpoint_section = "averaging";

class Averager {
 public:
  /// Validates the configuration (InvalidArgument naming the option).
  explicit Averager(Config config);

  /// One step's net contact force on the big particle [N] and its number of contacts. Steps in order, 1, 2, ...
  /// (InvalidArgument for a step not after the last one).
  void add_step(std::uint64_t step, const Vec3& big_force_N, std::size_t big_contacts);
  /// True when the CV fields are to be sampled after this step (step % sample_every == 0, step > 0).
  [[nodiscard]] bool sample_due(std::uint64_t step) const {
    return step > 0 && step % config_.options.sample_every == 0;
  }
  /// Samples the CV fields from the particle state after `step` (free particles = small phase,
  /// fixed = big phase). Only particles inside the largest CV are visited beyond one box test. Samples in
  /// order: InvalidArgument for a step not after the last sample's (also the one restored from a checkpoint).
  void add_sample(std::uint64_t step, const ParticleState& particles);
  void add_sample(std::uint64_t step, std::span<const Vec3> position_m, std::span<const Vec3> velocity_m_s,
                  std::span<const double> diameter_m, std::span<const double> density_kg_m3,
                  std::span<const std::uint8_t> fixed);

  /// add_sample in two parts, for a sample averaged on another thread (AveragingWorker): the sums of one
  /// particle state (size() x sample_fields, what add_sample appends; reads only the configuration, so it may
  /// run while another thread feeds this averager), and appending them (InvalidArgument for a wrong size or a
  /// step not after the last sample's, as add_sample).
  [[nodiscard]] std::vector<double> sample_sums(const ParticleState& particles) const;
  void add_sample_sums(std::uint64_t step, std::span<const double> sums);
  /// The state as bytes (checkpoint section) and back; restore_state throws InvalidArgument when the bytes do
  /// not come from an averager of the same configuration.
  [[nodiscard]] std::vector<std::byte> save_state() const;
  void restore_state(std::span<const std::byte> bytes);

  /// The raw series so far (the unfinished force bin included).
  [[nodiscard]] RawSeries series() const;
  /// Window results from what has been fed so far.
  [[nodiscard]] Results results() const;
  /// Writes /averaging, /summary, /cv_samples and the root attributes d_s, d_b, ratio into an open HDF5 file
  /// (hid_t), as RunWriter::finalize's `extra` callback does. RunFileError on failure.
  void write(std::int64_t h5_file) const;

  [[nodiscard]] const Config& config() const { return config_; }
  [[nodiscard]] const ControlVolumes& control_volumes() const { return cvs_; }

 private:
  void close_bin(std::uint64_t step);

  Config config_;
  ControlVolumes cvs_;
  RawSeries raw_;
  ForceBin open_{};              ///< the bin being summed
  std::uint64_t last_step_ = 0;  ///< last step given to add_step
  std::vector<double> scratch_;
};

}  // namespace ssdrag::dem::averaging
