#pragma once
/// \file fast_simulation.hpp
/// \brief The fast path of the DEM engine (issue 6): the same physics as Simulation, bit for bit, at a
/// fraction of the cost for dilute streams.
///
/// Idea. Free flight with F = 0 and no body force is x += dt v each step, nothing else. Most particles of a
/// dilute stream are in free flight for most of the run, and most of them move with one common velocity v0
/// ("cruisers"): two cruisers never approach each other (up to rounding, bounded below). So:
///  - cruisers are binned once in a grid in the frame moving with v0 and then left alone: their positions
///    are brought up to date lazily ("catch-up") with exactly the n additions x += dt v that n reference
///    steps do -- a vectorised loop for short gaps, exact jumps within binades (detail/free_flight.hpp) for
///    long ones;
///  - every other particle ("non-cruiser": fixed, scattered, any other velocity) is tracked explicitly. At an
///    epoch build every pair with a non-cruiser whose gap is below h_i + h_j is listed (h: a per-particle
///    half-skin, skin/2 for cruisers, larger for fast non-cruisers and fixed particles, so they do not end
///    epochs early). Listed pairs whose particles fly free and, at constant velocities, stay apart over the
///    longest epoch are "cold": not evaluated; only the particles of "hot" pairs and those about to leave
///    the bounds are stepped ("active"), everything else is lazy;
///  - the epoch ends (rebuild) when a particle has moved h - margin in the co-moving frame (active ones by a
///    per-step check, lazy ones by a deadline from their constant velocity), or after kMaxEpochSteps. An
///    active cruiser whose velocity changed becomes a non-cruiser before its next force evaluation (its pairs
///    with cruisers are added: promote); an active particle that left its constant-velocity path by more than
///    d makes its cold pairs hot before the next force evaluation (re-heat; their lazy partners join).
/// Contacts use the reference contact kernels (contact/contact_model.hpp), kicks and drifts the reference
/// integrator's expressions (integrate/velocity_verlet.hpp), forces are summed per particle in the reference
/// order (ascending partner index), springs follow the reference rule (kept while touching, zero otherwise),
/// so every number equals the reference engine's (the tests compare bit for bit). What is skipped is only
/// work whose result is known: zero forces, additions done later, pairs that cannot touch.
///
/// Rounding bound. A cruiser's co-moving position drifts by rounding only, at most 2^-52 L per axis and step
/// (L: largest coordinate). Cruiser pairs closer than `margin` at the grid build are made non-cruisers, and
/// the grid is rebuilt long before the accumulated bound reaches margin/4, so no cruiser pair can touch
/// unseen. With a body force (gravity) nothing is in free flight: every particle is active (no speed-up).
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <utility>
#include <vector>

#include "dem/setup.hpp"
#include "dem/simulation.hpp"
#include "dem/vec3.hpp"

namespace ssdrag::dem::fast {

/// Counters of the fast path (diagnostics, benchmarks).
struct FastStats {
  std::uint64_t epochs = 0;          ///< epoch builds (pair-list rebuilds)
  std::uint64_t regrids = 0;         ///< co-moving grid builds
  std::uint64_t promotions = 0;      ///< partial builds (deflected cruisers become non-cruisers)
  std::uint64_t reheats = 0;         ///< partial builds (cold pairs made hot: a particle left its path)
  std::uint64_t rereferences = 0;    ///< partial builds (non-cruisers that moved their h get a new reference)
  std::uint64_t exit_activations = 0; ///< steps that made lazy particles active to leave the bounds
  std::uint64_t pair_wakes = 0;       ///< steps that made waking cold pairs hot (approaching pairs)
  std::uint64_t active_steps = 0;    ///< sum over steps of the number of active particles
  std::uint64_t pair_steps = 0;      ///< sum over steps of the number of listed pairs
  std::uint64_t caught_up_steps = 0; ///< particle-steps advanced lazily (catch-up additions)
  std::uint64_t builds_ahead = 0;    ///< epoch builds that took the lazy particles' pairs found ahead (threads >= 2)
  std::uint64_t pairs_ahead = 0;     ///< pairs those builds took from the ones found ahead
  std::uint64_t ahead_helped = 0;    ///< entries and queries of that work the engine's thread did at its builds
  std::size_t cruisers = 0;          ///< cruisers now
  std::size_t non_cruisers = 0;      ///< non-cruisers now (alive)
  std::size_t active = 0;            ///< particles stepped explicitly now
  std::size_t pairs = 0;             ///< listed pairs now
};

/// A pair on the epoch's list (for diagnostics), each once: hot pairs are evaluated every step, cold ones
/// cannot touch before a re-heat (which makes them hot). Positions are the particles' current ones (lazy ones
/// extrapolated, not caught up); the tangential spring is the one the next force evaluation starts from (zero
/// for cold pairs and, by the reference's rule, for every pair that did not touch at the last one).
struct ListedPair {
  std::uint64_t id_a = 0, id_b = 0;
  Vec3 position_a_m{}, position_b_m{};
  bool hot = true;
  Vec3 spring_m{};
};

class FastSimulation {
 public:
  /// Validates the setup exactly as Simulation does and computes the initial forces.
  explicit FastSimulation(const SimulationSetup& setup);
  /// Resumes from a state written by FastSimulation::state() or Simulation::state() (same setup).
  FastSimulation(const SimulationSetup& setup, const EngineState& state);
  ~FastSimulation();
  FastSimulation(FastSimulation&&) noexcept;
  FastSimulation& operator=(FastSimulation&&) noexcept;

  /// One velocity-Verlet step.
  void step();
  /// n steps.
  void advance(std::uint64_t n);

  [[nodiscard]] std::uint64_t step_count() const;
  [[nodiscard]] double time_s() const;
  [[nodiscard]] std::size_t particle_count() const;
  [[nodiscard]] std::size_t fixed_count() const;
  [[nodiscard]] Vec3 fixed_force_N(std::size_t k) const;
  [[nodiscard]] std::size_t fixed_contacts(std::size_t k) const;
  [[nodiscard]] std::uint64_t removed_count() const;
  [[nodiscard]] Vec3 removed_momentum_kg_m_s() const;

  /// Copies of the current state, in the reference engine's internal order (setup order without the removed
  /// particles), so they compare directly with Simulation's. Brings lazy particles up to date (no effect
  /// on the results).
  [[nodiscard]] ParticleState particles() const;
  /// The particles whose sphere may reach into the cube of half-edge half_m around centre (max |x - centre| <
  /// half_m + R), in the order of particles(). Only those are brought up to date: a control-volume sampler
  /// costs what the cube holds, not the whole stream.
  [[nodiscard]] ParticleState particles_near(const Vec3& centre, double half_m) const;
  /// The same into `out`, whatever it held (its arrays are resized: a sampler that passes the same buffers
  /// every time allocates nothing once they hold its largest sample).
  void particles_near(const Vec3& centre, double half_m, ParticleState& out) const;
  /// particles_near in two parts, for a sampler on another thread: what only the engine can give (active
  /// particles, lazy non-cruisers) is copied now; the stream's lazy cruisers, most of a large cube's particles
  /// and of its cost, are left to the returned function, which gives exactly what particles_near gives now
  /// (the same particles, the same bits) whenever it is called, while the engine goes on. The functions share
  /// a copy of the cruisers (made at the first call; src/fast/later_sampler.hpp): call each once, in the
  /// order they were made, one at a time; particles_near and the engine may run meanwhile.
  [[nodiscard]] std::function<ParticleState()> particles_near_later(const Vec3& centre, double half_m) const;
  [[nodiscard]] EngineState state() const;
  [[nodiscard]] std::vector<std::pair<std::uint64_t, std::uint64_t>> contact_pairs() const;
  /// Every pair on the current epoch's list, hot and cold (benchmarks/dem/bench_fast_case.cpp --split-report:
  /// how a spatial split of the stream would cut the pair graph).
  [[nodiscard]] std::vector<ListedPair> listed_pairs() const;
  [[nodiscard]] std::uint64_t neighbor_builds() const;
  [[nodiscard]] FastStats stats() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ssdrag::dem::fast
