#include "build_ahead.hpp"

#include <algorithm>
#include <chrono>
#include <thread>

namespace ssdrag::dem::fast {

namespace {
/// Spinning on the other thread's progress: a yield every kYieldEvery polls, and after kSpinPolls polls (a few
/// hundred microseconds; the helper's binning between its two stages takes ~50 us at d_b = 15 d_s, and 4,096
/// polls cut the engine's share by a fifth) no more spinning: the other thread has lost its core, and on a
/// machine with more busy threads than cores a spinning one would only take the time the other needs.
constexpr unsigned kYieldEvery = 64;
constexpr unsigned kSpinPolls = 32768;

/// Adds n to a counter when it goes out of scope: a claimed chunk counts as done even if its work threw, so
/// that the other thread, waiting for the count, does not wait forever.
struct CountOnExit {
  std::atomic<std::size_t>& done;
  std::size_t n;
  CountOnExit(std::atomic<std::size_t>& d, std::size_t count) : done(d), n(count) {}
  CountOnExit(const CountOnExit&) = delete;
  CountOnExit& operator=(const CountOnExit&) = delete;
  ~CountOnExit() { done.fetch_add(n, std::memory_order_release); }
};

/// Claims chunks [b, e) of n items from `next` until none is left, calls work(b, e) on each and counts it in
/// `done`; returns how many items this thread did.
template <class Work>
std::size_t claim_chunks(std::atomic<std::size_t>& next, std::atomic<std::size_t>& done, std::size_t n,
                         std::size_t chunk, Work&& work) {
  std::size_t did = 0;
  for (;;) {
    const std::size_t b = next.fetch_add(chunk, std::memory_order_relaxed);
    if (b >= n) return did;
    const std::size_t e = std::min(n, b + chunk);
    const CountOnExit count{done, e - b};
    work(b, e);
    did += e - b;
  }
}
}  // namespace

BuildAhead::BuildAhead(std::size_t particles)
    : x_(particles), y_(particles), z_(particles), r_(particles), h_(particles) {}

BuildAhead::~BuildAhead() {
  cancelled_.store(true, std::memory_order_relaxed);  // what is left would not be used
}

void BuildAhead::Part::clear() {
  with_lazy.clear();
  with_cruiser.clear();
  small.clear();
  pairs.clear();
  r_small_max = 0.0;
  h_max = 0.0;
}

void BuildAhead::start(const Plan& plan, std::vector<Lazy>& lazy, const CruiserGridView& grid) {
  worker_.wait();
  plan_ = plan;
  lazy_.swap(lazy);
  grid_ = grid;
  grid_.live = nullptr;  // the engine drops cruisers meanwhile: every entry, filtered at the build
  grid_.live_cells = nullptr;
  have_ = false;
  exit_steps_.resize(lazy_.size());
  for (Part& part : parts_) part.clear();
  cancelled_.store(false, std::memory_order_relaxed);
  entry_next_.store(0, std::memory_order_relaxed);
  entry_done_.store(0, std::memory_order_relaxed);
  query_next_.store(0, std::memory_order_relaxed);
  query_done_.store(0, std::memory_order_relaxed);
  stage_.store(kEntries, std::memory_order_release);
  worker_.push([this] { run(); }, false);
}

void BuildAhead::wait() { worker_.wait(); }

void BuildAhead::help_and_wait(std::uint64_t step) {
  helped_ = 0;
  if (step != plan_.step) {
    cancelled_.store(true, std::memory_order_relaxed);
    wait();
    have_ = false;  // done or not: nothing of it is for this build
    return;
  }
  if (stage_.load(std::memory_order_acquire) == kIdle) {
    wait();
    return;
  }
  helped_ = entry_chunks(parts_[1]);
  // The helper bins the small ones between the two stages; then the queries are shared too. If the helper does
  // not get there soon, the rest is left to it (wait() blocks instead of spinning).
  int stage = kEntries;
  for (unsigned polls = 0; (stage = stage_.load(std::memory_order_acquire)) == kEntries; ++polls) {
    if (polls == kSpinPolls) break;
    if (polls % kYieldEvery == kYieldEvery - 1) std::this_thread::yield();
  }
  if (stage == kQueries) helped_ += query_chunks(parts_[1]);
  wait();
}

bool BuildAhead::ready_for(std::uint64_t step, double r_min_m) const {
  return have_ && plan_.step == step && plan_.r_min_m == r_min_m;
}

void BuildAhead::spin_until(const std::atomic<std::size_t>& done, std::size_t n) {
  for (unsigned polls = 0; done.load(std::memory_order_acquire) < n; ++polls) {
    if (polls >= kSpinPolls) {
      std::this_thread::sleep_for(std::chrono::microseconds(20));  // the engine's thread lost its core mid-chunk
    } else if (polls % kYieldEvery == kYieldEvery - 1) {
      std::this_thread::yield();
    }
  }
}

std::size_t BuildAhead::entry_chunks(Part& out) {
  const Plan& pl = plan_;
  return claim_chunks(entry_next_, entry_done_, lazy_.size(), kChunk, [&](std::size_t b, std::size_t e) {
    for (std::size_t k = b; k < e && !cancelled_.load(std::memory_order_relaxed); ++k) {
      const Lazy& q = lazy_[k];
      // The build's positions (set_build_positions) and exit estimate (exit_step) of a lazy particle.
      const double t = pl.dt_s * static_cast<double>(pl.step - q.tp);
      const double x[3] = {q.x + q.vx * t, q.y + q.vy * t, q.z + q.vz * t};
      const double v[3] = {q.vx, q.vy, q.vz};
      x_[q.id] = x[0]; y_[q.id] = x[1]; z_[q.id] = x[2];
      r_[q.id] = q.radius_m;
      h_[q.id] = q.half_skin_m;
      exit_steps_[k] = exit_step_from(x, v, pl.step, pl.bounds_lo, pl.bounds_hi, pl.dt_s);
      const double c[3] = {x[0] - pl.shift_m[0], x[1] - pl.shift_m[1], x[2] - pl.shift_m[2]};
      cruiser_pairs_of(grid_, c, q.radius_m, q.half_skin_m, pl.skin_m, pl.margin_m, pl.r_cruiser_max_m,
                       [&](std::uint32_t j) {
                         out.with_lazy.push_back(q.id);
                         out.with_cruiser.push_back(j);
                       });
      if (q.radius_m <= 2.0 * pl.r_min_m) {
        out.small.push_back(q.id);
        out.r_small_max = std::max(out.r_small_max, q.radius_m);
        out.h_max = std::max(out.h_max, q.half_skin_m);
      }
    }
  });
}

std::size_t BuildAhead::query_chunks(Part& out) {
  const double h_max = std::max(parts_[0].h_max, parts_[1].h_max);
  return claim_chunks(query_next_, query_done_, grid_small_.size(), kChunk, [&](std::size_t b, std::size_t e) {
    if (!cancelled_.load(std::memory_order_relaxed)) grid_small_.pairs(out.pairs, nullptr, h_max, b, e);
  });
}

void BuildAhead::run() {
  // However this ends (an error included), the stage is idle after it: the engine's thread may be spinning on it.
  struct IdleOnExit {
    std::atomic<int>& stage;
    explicit IdleOnExit(std::atomic<int>& s) : stage(s) {}
    IdleOnExit(const IdleOnExit&) = delete;
    IdleOnExit& operator=(const IdleOnExit&) = delete;
    ~IdleOnExit() { stage.store(kIdle, std::memory_order_release); }
  } idle{stage_};
  Part& mine = parts_[0];
  const Part& theirs = parts_[1];
  entry_chunks(mine);
  spin_until(entry_done_, lazy_.size());  // the engine's chunks, if it took any
  if (cancelled_.load(std::memory_order_relaxed)) return;
  const auto join = [](auto& out, const auto& a, const auto& b) {
    out.assign(a.begin(), a.end());
    out.insert(out.end(), b.begin(), b.end());
  };
  join(small_, mine.small, theirs.small);
  const double r_small_max = std::max(mine.r_small_max, theirs.r_small_max);
  grid_small_.build(small_, x_.data(), y_.data(), z_.data(), r_.data(), h_.data(), r_small_max, plan_.skin_m);
  stage_.store(kQueries, std::memory_order_release);
  query_chunks(mine);
  spin_until(query_done_, grid_small_.size());
  if (!cancelled_.load(std::memory_order_relaxed)) {
    join(lazy_pairs_, mine.pairs, theirs.pairs);
    join(with_cruiser_lazy_, mine.with_lazy, theirs.with_lazy);
    join(with_cruiser_cruiser_, mine.with_cruiser, theirs.with_cruiser);
    have_ = true;
  }
}

}  // namespace ssdrag::dem::fast
