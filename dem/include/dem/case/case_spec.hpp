#pragma once
/// \file case_spec.hpp
/// \brief A case file as data: what `load_case` returns after parsing and checking every key. SI units.
///
/// Every key, its unit, default and allowed range is documented in dem/README.md ("Case files").
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "dem/case/relaxed_stream.hpp"
#include "dem/vec3.hpp"

namespace ssdrag::dem {

/// `[materials.NAME]`.
struct MaterialSpec {
  std::string name;
  double density_kg_m3 = 0.0;
  double youngs_modulus_Pa = 0.0;
  double poisson_ratio = 0.0;
};

/// `[[contact.pairs]]`: an override of the `[contact]` values for one unordered material pair.
struct ContactPairSpec {
  std::string material_a, material_b;
  double restitution = 0.0;
  double friction = 0.0;
};

/// `[contact]`: collision parameters of every pair unless overridden.
struct ContactSpec {
  double restitution = 0.0;
  double friction = 0.0;
  std::vector<ContactPairSpec> pairs;
};

/// `[big]`: the fixed big particle (recorded first among the fixed particles).
struct BigSpec {
  std::string material;
  double diameter_m = 0.0;
  Vec3 position_m{};
};

/// `[stream]`: the paper's stream of small particles, a box width x width x height centred laterally (x, y)
/// on the big particle, its near face `gap` from the big particle's surface on the upstream side.
struct StreamSpec {
  std::string material;
  double diameter_m = 0.0;
  double width_m = 0.0;
  double height_m = 0.0;
  double solid_fraction = 0.0;
  Vec3 velocity_m_s{};
  double gap_m = 0.0;
  std::uint64_t seed = 1;
  std::uint64_t max_attempts = 100000;  ///< consecutive failed placements of one particle before giving up
  /// How the spheres are placed: random sequential addition (stream.hpp, fractions up to 0.35) or, for dense
  /// streams, small spheres relaxed apart and shaken by `sweeps` Monte Carlo sweeps (relaxed_stream.hpp).
  enum class Placement { sequential, relaxed };
  Placement placement = Placement::sequential;
  std::uint64_t sweeps = default_relaxed_sweeps;  ///< Monte Carlo sweeps of the relaxed placement
};

/// `[[particles]]`: one explicit particle.
struct ParticleSpec {
  std::string material;
  double diameter_m = 0.0;
  Vec3 position_m{};
  Vec3 velocity_m_s{};
  Vec3 angular_velocity_rad_s{};
  bool fixed = false;
};

/// `[time]`.
struct TimeSpec {
  double step_s = 0.0;
  double end_s = 0.0;
  /// Largest expected impact speed [m/s]; default: impact_speed_factor x the largest initial particle speed.
  std::optional<double> max_impact_speed_m_s;
  double dt_fraction = 0.05;  ///< largest allowed step as a fraction of the Hertz contact time
  int step_line = 0;          ///< line of time.step in the case file (0: unknown), for the time-step check's message
};

/// `[averaging]` (used by the averaging of issue 4; parsed and checked here so that the file is checked once).
struct AveragingSpec {
  double window_s = 2.5e-3;
  std::vector<double> edges;  ///< CV edges in units of d_s + d_b, strictly increasing, > 0
  int window_line = 0;        ///< line of averaging.window in the case file (0: not given), for messages
  int edges_line = 0;         ///< line of averaging.edges (0: not given), for messages
  int sample_every_line = 0;  ///< line of averaging.sample_every (0: not given), for messages
};

/// `[output]`.
struct OutputSpec {
  std::uint64_t force_every = 1;          ///< steps per force sample (> 1: interval means)
  std::vector<double> snapshot_times_s;   ///< ascending, each in [0, end]
  std::uint64_t checkpoint_every = 100000;  ///< steps between checkpoints
};

/// `[domain]`: the removal region. Either an explicit box (lo, hi) or, with a stream, an automatic box.
struct DomainSpec {
  std::optional<Vec3> lo_m, hi_m;
  std::optional<double> margin_m;      ///< lateral and upstream margin around the stream box
  std::optional<double> downstream_m;  ///< distance past the big particle's centre, along the stream direction
};

/// A whole case file.
struct CaseSpec {
  std::string file;  ///< path as given (for messages)
  std::string text;  ///< the file's full text (stored in the run file)
  std::vector<MaterialSpec> materials;  ///< in file order
  ContactSpec contact;
  std::optional<BigSpec> big;
  std::optional<StreamSpec> stream;
  std::vector<ParticleSpec> particles;
  TimeSpec time;
  std::optional<AveragingSpec> averaging;
  OutputSpec output;
  DomainSpec domain;
  Vec3 body_acceleration_m_s2{};  ///< `[physics] body_acceleration`

  /// Index of a material by name, or materials.size() if there is none.
  [[nodiscard]] std::size_t material_index(const std::string& name) const;
  /// Number of time steps: round(end / step).
  [[nodiscard]] std::uint64_t step_count() const;
};

}  // namespace ssdrag::dem
