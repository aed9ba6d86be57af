#pragma once
// A synthetic run for the averaging tests: particles placed and forces given (no DEM), with window means,
// Syamlal's prediction and omega known in closed form.
#include <cmath>
#include <cstdint>
#include <numbers>
#include <string>
#include <vector>

#include "dem/averaging/averager.hpp"
#include "dem/simulation.hpp"

namespace synthetic {

using ssdrag::dem::Vec3;
namespace av = ssdrag::dem::averaging;

inline constexpr double pi = std::numbers::pi;
inline constexpr double d_s = 5.0e-4, d_b = 2.5e-3, rho = 2500.0, e = 0.95, mu = 0.15;
inline constexpr double dt = 1.0e-6;
inline constexpr std::uint64_t steps = 10000;  // 10 windows of 1 ms
inline constexpr double window = 1.0e-3;
inline constexpr double speed = 0.5;           // small particles move at -z
/// Small particles in the CVs per window: entry ramp, plateau, exit.
inline const std::vector<int> count{0, 2, 4, 8, 8, 8, 8, 8, 4, 0};

/// The mean force on the big particle in window w [N]: (0.3 G, 0, -G).
inline double G(std::size_t w) { return 1.0e-3 * (1.0 + 0.1 * static_cast<double>(w)); }

inline const char* case_text = R"(
[materials.glass]
density = 2500.0
youngs_modulus = 1.0e9
poisson_ratio = 0.2

[contact]
restitution = 0.95
friction = 0.15

[big]
material = "glass"
diameter = 2.5e-3
position = [0.0, 0.0, 0.0]

[[particles]]
material = "glass"
diameter = 5.0e-4
position = [0.0, 0.0, 5.0e-3]
velocity = [0.0, 0.0, -0.5]

[time]
step = 1.0e-6
end = 0.01

[averaging]
window = 1.0e-3
edges = [1.0, 2.0]
)";

inline av::Config config() {
  av::Config c;
  c.options.window_s = window;
  c.options.edges = {1.0, 2.0};
  c.options.sample_every = 100;
  c.mixture.d_s_m = d_s;
  c.mixture.d_b_m = d_b;
  c.mixture.rho_s_kg_m3 = rho;
  c.mixture.rho_b_kg_m3 = rho;
  c.mixture.restitution = e;
  c.mixture.friction = mu;
  c.centre_m = {0.0, 0.0, 0.0};
  c.time_step_s = dt;
  c.total_steps = steps;
  return c;
}

/// The particle state during window w: the big particle at the centre, count[w] small ones inside the smallest CV.
inline ssdrag::dem::ParticleState state(std::size_t w) {
  ssdrag::dem::ParticleState p;
  const auto add = [&](Vec3 x, Vec3 v, double d, bool fixed) {
    p.id.push_back(p.id.size());
    p.material.push_back(0);
    p.diameter_m.push_back(d);
    p.density_kg_m3.push_back(rho);
    p.fixed.push_back(fixed ? 1 : 0);
    p.position_m.push_back(x);
    p.velocity_m_s.push_back(v);
    p.angular_velocity_rad_s.push_back({});
  };
  add({0, 0, 0}, {0, 0, 0}, d_b, true);
  const double a = 1.1e-3;
  for (int i = 0; i < count[w]; ++i) {
    const Vec3 x{(i & 1) ? a : -a, (i & 2) ? a : -a, (i & 4) ? a : -a};
    add(x, {(i & 1) ? 0.1 : -0.1, 0.0, -speed}, d_s, false);
  }
  // Far away particles that must not count.
  add({0.02, 0.0, 0.0}, {0, 0, 1.0}, d_s, false);
  add({0.0, 0.0, -0.03}, {0, 0, 1.0}, d_s, false);
  return p;
}

/// Feeds steps [from, to] to the averager (or anything with its add_step and add_sample, e.g. an
/// AveragingWorker): odd steps carry twice the mean force with 4 contacts, even ones none.
template <class Sink>
void feed(Sink& a, std::uint64_t from, std::uint64_t to) {
  const std::uint64_t every = config().options.sample_every;  // a worker samples at the default interval
  for (std::uint64_t s = from; s <= to; ++s) {
    const std::size_t w = static_cast<std::size_t>((s - 1) / 1000);
    const double g = w < count.size() ? G(w) : 0.0;
    if (s % 2 == 1) {
      a.add_step(s, {0.6 * g, 0.0, -2.0 * g}, 4);
    } else {
      a.add_step(s, {0.0, 0.0, 0.0}, 0);
    }
    bool due = s % every == 0;
    if constexpr (requires { a.sample_due(s); }) due = a.sample_due(s);
    if (due) a.add_sample(s, state(w));
  }
}

/// Syamlal's K_sb, eq. (10) of Shah & Jalali (2020) with the Lebowitz g0, typed in independently.
inline double syamlal_K(double as, double ab, double slip) {
  const double ag = 1.0 - as - ab;
  const double g0 = 1.0 / ag + 3.0 * d_s * d_b / (ag * ag * (d_s + d_b)) * (as / d_s + ab / d_b);
  return 3.0 * (1.0 + e) * (pi / 2.0 + mu * pi * pi / 8.0) * as * ab * rho * rho * (d_s + d_b) * (d_s + d_b) * g0 *
         slip / (2.0 * pi * (rho * d_s * d_s * d_s + rho * d_b * d_b * d_b));
}

inline double particle_volume(double d) { return pi * d * d * d / 6.0; }

}  // namespace synthetic
