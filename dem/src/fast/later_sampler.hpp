#pragma once
/// \file later_sampler.hpp
/// \brief Control-volume samples taken on the engine's thread and finished on another
/// (FastSimulation::particles_near_later): most of a large cube's cost -- the lazy particles in it, brought up
/// to date with the reference's additions and copied -- moves off the engine's thread.
///
/// What the engine hands over at the sample's step (NearHandover): the active particles near the cube
/// (final values), the lazy non-cruisers that may be near (index and step; their raw free-flight state only
/// the first time, a copy that the worker catches up and keeps: the engine's own state is untouched), and a
/// bit per particle saying which cruisers are lazy now. The cruisers themselves it never hands over: the
/// sampler keeps its own copy of them (LaterSampler), made once. Why that copy holds the engine's bits at every
/// later step: a cruiser flies at the common velocity v0 with zero force until the engine drops it (deflected,
/// too close to another, removed), and dropping is for good; while it is one, its state at step s is the
/// reference's chain of zero-force kicks and additions x += dt v from any earlier state of it, whoever does the
/// additions and in how many goes (free_flight_catch_up.hpp).
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "dem/simulation.hpp"
#include "dem/vec3.hpp"
#include "free_flight_catch_up.hpp"

namespace ssdrag::dem::fast {

/// max |x - c| over the axes: the cube test of a sample (a sphere of radius R reaches into the cube of
/// half-edge h around c iff this is below h + R), the same for the engine's samples and the sampler's.
inline double cube_distance(double x, double y, double z, const Vec3& c) {
  return std::max({std::abs(x - c.x), std::abs(y - c.y), std::abs(z - c.z)});
}
inline double cube_distance(const Vec3& x, const Vec3& c) { return cube_distance(x.x, x.y, x.z, c); }

/// Every array of a sample resized to n: a sample filled by index into the buffers of an earlier one (capacity
/// kept, no allocation once the buffers hold the largest sample).
inline void resize_sample(ParticleState& s, std::size_t n) {
  s.id.resize(n); s.material.resize(n); s.diameter_m.resize(n); s.density_kg_m3.resize(n); s.fixed.resize(n);
  s.position_m.resize(n); s.velocity_m_s.resize(n); s.angular_velocity_rad_s.resize(n);
}

/// Particles in free flight by position in these arrays: state valid at step tp, with their engine (setup)
/// index and what a sample reports of them.
struct FreeFlightCopies {
  std::vector<std::uint32_t> index;
  std::vector<std::uint64_t> id;
  std::vector<std::size_t> material;
  std::vector<std::uint8_t> fixed;
  std::vector<double> radius_m, density_kg_m3;
  std::vector<double> x, y, z, vx, vy, vz, wx, wy, wz;
  std::vector<std::uint64_t> tp;

  [[nodiscard]] std::size_t size() const { return index.size(); }
  void resize(std::size_t n);
  [[nodiscard]] FreeFlightArrays arrays() {
    return {x.data(), y.data(), z.data(), vx.data(), vy.data(), vz.data(), wx.data(), wy.data(), wz.data(), tp.data()};
  }
};

/// One sample as the engine hands it over.
struct NearHandover {
  std::uint64_t step = 0;
  Vec3 centre_m{};
  double half_m = 0.0;
  std::vector<std::uint32_t> active_index;  ///< active particles near the cube, ascending index
  ParticleState active;                     ///< their values at `step`
  /// Lazy non-cruisers that may be near, ascending index, with the step their engine state is valid at; the
  /// state itself only in `lazy_new` when it was not handed over before (same particle, same tp: same state).
  std::vector<std::uint32_t> lazy_index;
  std::vector<std::uint64_t> lazy_tp;
  FreeFlightCopies lazy_new;
  std::vector<std::uint64_t> lazy_cruisers; ///< bit i of word i / 64: setup index i is a lazy cruiser now
};

class LaterSampler {
 public:
  /// cruisers: every cruiser as the engine holds it now (sorted here); particles: the engine's particle count
  /// (indices < particles); v0: the cruisers' common velocity; margin_m: the engine's rounding margin.
  LaterSampler(FreeFlightCopies cruisers, std::size_t particles, const Vec3& v0_m_s, double dt_s, double margin_m);

  /// The sample: the particles whose sphere reaches into the cube (max |x - centre| < half + R, exactly), at
  /// the hand-over's step, in ascending index -- what FastSimulation::particles_near gave at that step.
  /// Hand-overs must come in the order of their steps (the copy of the cruisers only moves forward).
  [[nodiscard]] ParticleState finish(const NearHandover& h);

 private:
  /// kept_ := the lazy cruisers near the cube at step s (bits by index), brought to step s.
  void near_cruisers(std::uint64_t s, const Vec3& c, double half, const std::vector<std::uint64_t>& lazy);
  /// lazy_kept_ := the handed-over lazy non-cruisers in the cube at step s (entries of seen_, ascending
  /// index), brought to step s from where the last sample left them (~sample_every additions each, not all
  /// since the engine's last catch-up of them).
  void near_lazy(const NearHandover& h);

  std::size_t particles_ = 0;
  Vec3 v0_{};
  double dt_ = 0.0, margin_ = 0.0, r_max_ = 0.0, x_max_ = 0.0;
  int axis_ = 2;               ///< the axis of the largest |v0| component: the copy is sorted along it
  std::uint64_t tp_min_ = 0;   ///< the oldest state in the copy (bounds the extrapolation's rounding)
  std::uint64_t last_step_ = 0;
  FreeFlightCopies c_;         ///< the cruisers, by their co-moving coordinate q along axis_
  std::vector<double> q_;      ///< q = x_axis - v0_axis dt tp at the copy (ascending)
  /// The same across the stream: u_[t] along axis cross_[t] (the other two), by entry. A cube narrower than the
  /// stream skips most of its slab's entries on these two arrays alone.
  int cross_[2] = {0, 1};
  std::vector<double> u_[2];
  std::vector<std::uint32_t> entry_of_;  ///< setup index -> entry of c_
  // The lazy non-cruisers handed over so far, by setup index through seen_of_: the step of the engine state
  // handed over (ref_tp_) and where this copy got it to (seen_).
  FreeFlightCopies seen_;
  std::vector<std::uint64_t> ref_tp_;
  std::vector<std::uint32_t> seen_of_;
  // Scratch.
  std::vector<std::uint32_t> candidates_, behind_, lazy_kept_;
  std::vector<std::uint64_t> kept_;
};

}  // namespace ssdrag::dem::fast
