#pragma once
/// \file build_ahead.hpp
/// \brief The lazy half of the next epoch build, done on a second thread while the engine steps through the
/// epoch (FastSimulation with threads >= 2).
///
/// At a build the engine knows the step of the next one (its deadline: the epoch cap and the lazy
/// non-cruisers' constant speeds) and which non-cruisers are lazy. While such a particle stays lazy (not
/// activated, not caught up: its x, v and lazy step unchanged) its position at the next build is a fixed
/// function of what it holds now, and so are its pairs with the other lazy ones, its pairs with the cruisers
/// (the co-moving grid changes only at a regrid) and the step at which it could leave the bounds. Those are
/// found here with the build's own expressions (SmallGrid, cruiser_pairs_of, exit_step_from); at the build
/// the engine searches only for the pairs of the particles that changed and takes the rest from here. The same
/// pairs, so the same run, bit for bit; a build at another step (which stops the work), after a regrid or with
/// another smallest radius uses none of it.
///
/// The work is done in chunks that either thread can claim: an engine that reaches its build before the
/// helper is done takes its share of what is left (help_and_wait) instead of waiting idle for all of it
/// (where the lazy non-cruisers are many, the helper's work per epoch is about the engine's own: at d_b = 15
/// d_s the engine waited ~30 % of a run for it). Which thread finds a pair changes only the order of the
/// results, which the build sorts.
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "cruiser_grid_view.hpp"
#include "dem/detail/ordered_worker.hpp"
#include "small_grid.hpp"

namespace ssdrag::dem::fast {

class BuildAhead {
 public:
  /// What the next build will use: its step, the co-moving shift v0 dt step [m], the smallest non-cruiser
  /// radius of this build (small: r <= 2 r_min), the engine's constants.
  struct Plan {
    std::uint64_t step = 0;
    double shift_m[3] = {0, 0, 0};
    double r_min_m = 0.0, skin_m = 0.0, margin_m = 0.0, r_cruiser_max_m = 0.0, dt_s = 0.0;
    double bounds_lo[3] = {0, 0, 0}, bounds_hi[3] = {0, 0, 0};
  };

  /// One lazy non-cruiser as it is now (not fixed): position at step tp, velocity, radius, half-skin.
  struct Lazy {
    std::uint32_t id = 0;
    std::uint64_t tp = 0;
    double x = 0, y = 0, z = 0, vx = 0, vy = 0, vz = 0, radius_m = 0, half_skin_m = 0;
  };

  explicit BuildAhead(std::size_t particles);
  /// Drops what is left of the work handed over (nothing would use it) and stops the thread, before the grid
  /// it reads goes away.
  ~BuildAhead();
  BuildAhead(const BuildAhead&) = delete;
  BuildAhead& operator=(const BuildAhead&) = delete;

  /// Hands over the next build's lazy half (waits for the one before). `lazy` is swapped with the buffer of the
  /// last hand-over (no allocation per build); `grid` must stay as it is (no regrid) until wait() returns.
  void start(const Plan& plan, std::vector<Lazy>& lazy, const CruiserGridView& grid);
  /// Waits for the work handed over, if any; rethrows its error.
  void wait();
  /// The engine at the build of `step`: if that is the planned one, takes chunks of the work left alongside the
  /// helper (from the calling thread), else tells the helper to stop and drops the result (ready_for is false
  /// for every step until the next start()); then wait().
  void help_and_wait(std::uint64_t step);
  /// Entries and queries the calling thread did in the last help_and_wait.
  [[nodiscard]] std::size_t helped() const { return helped_; }
  /// Whether a result for a build at `step` with smallest radius r_min_m is there (after wait()).
  [[nodiscard]] bool ready_for(std::uint64_t step, double r_min_m) const;

  /// The result, valid after wait(). The particles handed over:
  [[nodiscard]] const std::vector<Lazy>& lazy() const { return lazy_; }
  /// The keys (contact::pair_key) of the pairs of two small ones among them, each once:
  [[nodiscard]] const std::vector<std::uint64_t>& lazy_pairs() const { return lazy_pairs_; }
  /// Their pairs with the cruisers of the grid (dropped ones included), as two columns: lazy id, cruiser id.
  [[nodiscard]] const std::vector<std::uint32_t>& with_cruiser_lazy() const { return with_cruiser_lazy_; }
  [[nodiscard]] const std::vector<std::uint32_t>& with_cruiser_cruiser() const { return with_cruiser_cruiser_; }
  /// Per entry of lazy(): its exit estimate at the build (exit_step_from) [step].
  [[nodiscard]] const std::vector<std::uint64_t>& exit_steps() const { return exit_steps_; }

 private:
  /// What one thread found: pairs with cruisers (two columns), the small ones among its entries, their largest
  /// radius and h, the pairs among the small ones from its queries. A cache line of its own: the two threads
  /// write theirs at once.
  struct alignas(64) Part {
    std::vector<std::uint32_t> with_lazy, with_cruiser, small;
    std::vector<std::uint64_t> pairs;
    double r_small_max = 0.0, h_max = 0.0;
    void clear();
  };
  static constexpr std::size_t kChunk = 64;  ///< entries or queries per claim
  /// kEntries from start() until the helper has binned the small ones found (then kQueries), kIdle when done.
  enum Stage : int { kIdle, kEntries, kQueries };

  void run();
  /// Claims and does chunks of the entries (positions, exits, cruiser pairs) / of the grid's queries.
  /// Both return how many they did.
  std::size_t entry_chunks(Part& out);
  std::size_t query_chunks(Part& out);
  /// Spins until `done` reaches n (a chunk the other thread claimed is being finished: microseconds).
  static void spin_until(const std::atomic<std::size_t>& done, std::size_t n);

  Plan plan_;
  bool have_ = false;
  CruiserGridView grid_;
  std::vector<Lazy> lazy_;
  std::vector<std::uint64_t> lazy_pairs_;
  std::vector<std::uint32_t> with_cruiser_lazy_, with_cruiser_cruiser_;
  std::vector<std::uint64_t> exit_steps_;
  // By particle index (only the handed-over entries are written): positions at the build, radius, h.
  std::vector<double> x_, y_, z_, r_, h_;
  std::vector<std::uint32_t> small_;
  SmallGrid grid_small_;
  Part parts_[2];  ///< [0] the helper's, [1] the engine's (help_and_wait)
  std::size_t helped_ = 0;
  alignas(64) std::atomic<int> stage_{kIdle};
  std::atomic<bool> cancelled_{false};
  alignas(64) std::atomic<std::size_t> entry_next_{0}, entry_done_{0}, query_next_{0}, query_done_{0};
  alignas(64) detail::OrderedWorker worker_;  // last: stopped first; its lock off the counters' line
};

}  // namespace ssdrag::dem::fast
