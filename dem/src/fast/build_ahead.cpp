#include "build_ahead.hpp"

#include <algorithm>

namespace ssdrag::dem::fast {

BuildAhead::BuildAhead(std::size_t particles)
    : x_(particles), y_(particles), z_(particles), r_(particles), h_(particles) {}

BuildAhead::~BuildAhead() = default;

void BuildAhead::start(const Plan& plan, std::vector<Lazy>& lazy, const CruiserGridView& grid) {
  worker_.wait();
  plan_ = plan;
  lazy_.swap(lazy);
  grid_ = grid;
  grid_.live = nullptr;  // the engine drops cruisers meanwhile: every entry, filtered at the build
  have_ = false;
  worker_.push([this] { run(); }, false);
}

void BuildAhead::wait() { worker_.wait(); }

bool BuildAhead::ready_for(std::uint64_t step, double r_min_m) const {
  return have_ && plan_.step == step && plan_.r_min_m == r_min_m;
}

void BuildAhead::run() {
  const Plan& pl = plan_;
  lazy_pairs_.clear();
  with_cruiser_lazy_.clear();
  with_cruiser_cruiser_.clear();
  exit_steps_.resize(lazy_.size());
  small_.clear();
  double r_small_max = 0.0, h_max = 0.0;
  for (std::size_t k = 0; k < lazy_.size(); ++k) {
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
                       with_cruiser_lazy_.push_back(q.id);
                       with_cruiser_cruiser_.push_back(j);
                     });
    if (q.radius_m <= 2.0 * pl.r_min_m) {
      small_.push_back(q.id);
      r_small_max = std::max(r_small_max, q.radius_m);
      h_max = std::max(h_max, q.half_skin_m);
    }
  }
  grid_small_.build(small_, x_.data(), y_.data(), z_.data(), r_.data(), h_.data(), r_small_max, pl.skin_m);
  grid_small_.pairs(lazy_pairs_, nullptr, h_max);
  have_ = true;
}

}  // namespace ssdrag::dem::fast
