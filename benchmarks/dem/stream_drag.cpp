// Sanity run of the engine's reference path on a paper-like stream (not a CI test): the quasi-steady mean
// force on the fixed big sphere, as a fraction of the free-stream momentum flux rho_s alpha U^2 pi (d_s+d_b)^2/4,
// to compare with the LIGGGHTS figure in ../shared/reference/liggghts-notes.md (about 0.55 for all three
// size ratios, 20-125 ms, stream 0.02 x 0.02 x 0.06 m starting 5 mm above the sphere).
//
// usage: bench_dem_stream_drag [ratio=5] [width_m=0.02] [solid_fraction=0.16] [height_m=0.06] [t_end_s=0.125]
//                              [threads=1]
// Table 1 glass, d_s = 0.5 mm, U = 0.5 m/s, dt = 2.5e-7 s; particles removed 5 mm below the sphere.
// The stream is placed by random sequential addition (this program's own, not the case generator's).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numbers>
#include <random>
#include <vector>

#include "dem/setup.hpp"
#include "dem/simulation.hpp"

using namespace ssdrag::dem;

int main(int argc, char** argv) {
  auto arg = [&](int i, double dflt) { return argc > i ? std::atof(argv[i]) : dflt; };
  const double ratio = arg(1, 5.0), width = arg(2, 0.02), alpha = arg(3, 0.16), height = arg(4, 0.06);
  const double t1 = arg(5, 0.125);
  const int threads = static_cast<int>(arg(6, 1.0));
  const double ds = 5e-4, db = ratio * ds, gap = 5e-3, speed = 0.5, dt = 2.5e-7, t0 = 0.02;
  const double vs = std::numbers::pi * ds * ds * ds / 6.0;
  const auto n = static_cast<std::size_t>(alpha * width * width * height / vs);

  // Random sequential addition on a cell grid of edge d_s.
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double z0 = 0.5 * db + gap + 0.5 * ds;
  const int nx = static_cast<int>(width / ds) + 1, nz = static_cast<int>(height / ds) + 1;
  std::vector<std::vector<std::size_t>> cells(static_cast<std::size_t>(nx) * static_cast<std::size_t>(nx) *
                                              static_cast<std::size_t>(nz));
  auto cell_index = [&](int ix, int iy, int iz) {
    return (static_cast<std::size_t>(iz) * static_cast<std::size_t>(nx) + static_cast<std::size_t>(iy)) *
               static_cast<std::size_t>(nx) + static_cast<std::size_t>(ix);
  };
  auto coords = [&](const Vec3& p, int& ix, int& iy, int& iz) {
    ix = std::min(nx - 1, static_cast<int>((p.x + 0.5 * width) / ds));
    iy = std::min(nx - 1, static_cast<int>((p.y + 0.5 * width) / ds));
    iz = std::min(nz - 1, static_cast<int>((p.z - z0) / ds));
  };
  std::vector<Vec3> pos;
  for (std::size_t tries = 0; pos.size() < n && tries < 200 * n; ++tries) {
    const Vec3 p{(u(rng) - 0.5) * (width - ds), (u(rng) - 0.5) * (width - ds), z0 + u(rng) * (height - ds)};
    int ix = 0, iy = 0, iz = 0;
    coords(p, ix, iy, iz);
    bool ok = true;
    for (int a = -1; a <= 1 && ok; ++a)
      for (int b = -1; b <= 1 && ok; ++b)
        for (int c = -1; c <= 1 && ok; ++c) {
          const int jx = ix + a, jy = iy + b, jz = iz + c;
          if (jx < 0 || jy < 0 || jz < 0 || jx >= nx || jy >= nx || jz >= nz) continue;
          for (const std::size_t q : cells[cell_index(jx, jy, jz)]) {
            const Vec3 d = p - pos[q];
            if (dot(d, d) < ds * ds) { ok = false; break; }
          }
        }
    if (!ok) continue;
    cells[cell_index(ix, iy, iz)].push_back(pos.size());
    pos.push_back(p);
  }
  const double achieved = static_cast<double>(pos.size()) * vs / (width * width * height);

  SimulationSetup s;
  s.materials = {{"glass", 2500.0, 1.0e9, 0.2}};
  s.pair_contact = {{0.95, 0.15}};
  s.time_step_s = dt;
  s.threads = threads;
  for (std::size_t k = 0; k < pos.size(); ++k) {
    ParticleInit p;
    p.id = k + 2;
    p.diameter_m = ds;
    p.position_m = pos[k];
    p.velocity_m_s = {0.0, 0.0, -speed};
    s.particles.push_back(p);
  }
  ParticleInit big;
  big.id = 1;
  big.diameter_m = db;
  big.fixed = true;
  s.particles.push_back(big);
  s.bounds.lo = {-0.05, -0.05, -(0.5 * db + 5e-3)};
  s.bounds.hi = {0.05, 0.05, 0.2};
  Simulation sim(s);

  const double flux = 2500.0 * achieved * speed * speed * std::numbers::pi * (ds + db) * (ds + db) / 4.0;
  const int window_steps = 10000;  // 2.5 ms, the paper's window
  std::vector<double> windows;
  double wsum = 0.0, total = 0.0;
  std::uint64_t counted = 0;
  int wn = 0;
  const auto wall0 = std::chrono::steady_clock::now();
  const auto steps = static_cast<std::uint64_t>(std::llround(t1 / dt));
  while (sim.step_count() < steps) {
    sim.step();
    if (sim.time_s() <= t0) continue;
    const double f = -sim.fixed_force_N(0).z;
    total += f;
    ++counted;
    wsum += f;
    if (++wn == window_steps) {
      windows.push_back(wsum / wn / flux);
      wsum = 0.0;
      wn = 0;
    }
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  const double mean = total / static_cast<double>(counted) / flux;
  double var = 0.0;
  for (const double w : windows) var += (w - mean) * (w - mean);
  var /= static_cast<double>(windows.size() > 1 ? windows.size() - 1 : 1);
  std::printf("window means / flux:");
  for (const double w : windows) std::printf(" %.3f", w);
  std::printf("\nratio %g, width %g m, height %g m: N %zu, solid fraction %.4f; mean F_z / flux over %.3f-%.3f s = "
              "%.3f +- %.3f (%zu windows of 2.5 ms); removed %llu; wall %.1f s, %.1f ns per particle-step (initial N)\n",
              ratio, width, height, pos.size(), achieved, t0, t1, mean,
              std::sqrt(var / static_cast<double>(windows.size())), windows.size(),
              static_cast<unsigned long long>(sim.removed_count()), wall,
              wall / static_cast<double>(steps) / static_cast<double>(pos.size()) * 1e9);
  return 0;
}
