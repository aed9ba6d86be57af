/// \file build_case.cpp
/// \brief CaseSpec -> SimulationSetup: particle order, stream placement, removal box, time-step check.
#include "dem/case/build_case.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include "dem/case/case_error.hpp"
#include "dem/case/case_file.hpp"
#include "dem/case/relaxed_stream.hpp"
#include "dem/case/stream.hpp"
#include "dem/simulation.hpp"

namespace ssdrag::dem {

namespace {

std::string fmt(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

struct Kind {
  std::size_t material;
  double diameter_m;
  bool operator==(const Kind&) const = default;
};

/// Largest initial speed of any free particle, including the surface speed from spin [m/s].
double largest_initial_speed(const CaseSpec& c) {
  double v = 0.0;
  if (c.stream) v = std::max(v, norm(c.stream->velocity_m_s));
  for (const auto& p : c.particles) {
    if (p.fixed) continue;
    v = std::max(v, norm(p.velocity_m_s) + 0.5 * p.diameter_m * norm(p.angular_velocity_rad_s));
  }
  return v;
}

}  // namespace

TimeStepCheck check_time_step(const CaseSpec& c) {
  TimeStepCheck r;
  if (c.time.max_impact_speed_m_s) {
    r.impact_speed_m_s = *c.time.max_impact_speed_m_s;
  } else {
    r.impact_speed_m_s = impact_speed_factor * largest_initial_speed(c);
    if (!(r.impact_speed_m_s > 0.0)) {
      throw CaseError(c.file + ": no particle moves initially, so the largest impact speed cannot be inferred: give "
                               "time.max_impact_speed [m/s] (used for the time-step check)");
    }
  }
  std::vector<Kind> kinds;
  const auto add = [&kinds](std::size_t m, double d) {
    const Kind k{m, d};
    if (std::find(kinds.begin(), kinds.end(), k) == kinds.end()) kinds.push_back(k);
  };
  if (c.big) add(c.material_index(c.big->material), c.big->diameter_m);
  if (c.stream) add(c.material_index(c.stream->material), c.stream->diameter_m);
  for (const auto& p : c.particles) add(c.material_index(p.material), p.diameter_m);

  const auto material = [&c](std::size_t i) {
    const MaterialSpec& m = c.materials[i];
    return Material{m.name, m.density_kg_m3, m.youngs_modulus_Pa, m.poisson_ratio};
  };
  r.contact_time_s = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < kinds.size(); ++i) {
    for (std::size_t j = i; j < kinds.size(); ++j) {
      const double t = Simulation::hertz_contact_time_s(material(kinds[i].material), kinds[i].diameter_m,
                                                        material(kinds[j].material), kinds[j].diameter_m,
                                                        r.impact_speed_m_s);
      if (t < r.contact_time_s) {
        r.contact_time_s = t;
        r.pair = c.materials[kinds[i].material].name + " d = " + fmt(kinds[i].diameter_m) + " m against " +
                 c.materials[kinds[j].material].name + " d = " + fmt(kinds[j].diameter_m) + " m";
      }
    }
  }
  r.allowed_step_s = c.time.dt_fraction * r.contact_time_s;
  r.ok = c.time.step_s <= r.allowed_step_s;
  if (!r.ok) {
    std::string where = c.file;  // FILE:LINE of time.step (built in steps: GCC 12 warns on ":" + to_string)
    if (c.time.step_line > 0) where.append(":").append(std::to_string(c.time.step_line));
    r.message = where + ": time.step = " + fmt(c.time.step_s) + " s is too large: the Hertz contact time of " +
                r.pair + " at the largest expected impact speed " + fmt(r.impact_speed_m_s) + " m/s is " +
                fmt(r.contact_time_s) + " s, and a step may be at most time.dt_fraction = " +
                fmt(c.time.dt_fraction) + " of it; time.step = " + fmt(r.allowed_step_s) +
                " s or less would do (the paper's case uses 2.5e-7 s)";
  }
  return r;
}

BuiltCase build_case(const CaseSpec& c, int threads) {
  BuiltCase out;
  out.time_step = check_time_step(c);
  if (!out.time_step.ok) throw CaseError(out.time_step.message);

  SimulationSetup& s = out.setup;
  for (const auto& m : c.materials) s.materials.push_back({m.name, m.density_kg_m3, m.youngs_modulus_Pa, m.poisson_ratio});
  const std::size_t nm = s.materials.size();
  s.pair_contact.assign(nm * (nm + 1) / 2, PairContact{c.contact.restitution, c.contact.friction});
  for (const auto& p : c.contact.pairs) {
    s.pair_contact[pair_index(c.material_index(p.material_a), c.material_index(p.material_b), nm)] =
        PairContact{p.restitution, p.friction};
  }
  s.time_step_s = c.time.step_s;
  s.body_acceleration_m_s2 = c.body_acceleration_m_s2;
  s.threads = threads;

  std::uint64_t next_id = 0;
  std::vector<std::string> names;  // per explicit particle (and big), for overlap messages
  if (c.big) {
    ParticleInit b;
    b.id = next_id++;
    b.material = c.material_index(c.big->material);
    b.diameter_m = c.big->diameter_m;
    b.position_m = c.big->position_m;
    b.fixed = true;
    s.particles.push_back(b);
    names.emplace_back("big");
  }
  for (std::size_t i = 0; i < c.particles.size(); ++i) {
    const ParticleSpec& p = c.particles[i];
    ParticleInit q;
    q.id = next_id++;
    q.material = c.material_index(p.material);
    q.diameter_m = p.diameter_m;
    q.position_m = p.position_m;
    q.velocity_m_s = p.velocity_m_s;
    q.angular_velocity_rad_s = p.angular_velocity_rad_s;
    q.fixed = p.fixed;
    s.particles.push_back(q);
    names.push_back("particles[" + std::to_string(i) + "]");
  }
  // Explicit particles must not overlap each other or the big one (an initial overlap is an explosion).
  for (std::size_t i = 0; i < s.particles.size(); ++i) {
    for (std::size_t j = i + 1; j < s.particles.size(); ++j) {
      const Vec3 r = s.particles[j].position_m - s.particles[i].position_m;
      const double reach = 0.5 * (s.particles[i].diameter_m + s.particles[j].diameter_m);
      if (dot(r, r) < reach * reach) {
        throw CaseError(c.file + ": " + names[j] + ".position overlaps " + names[i] + ": centre distance " +
                        fmt(norm(r)) + " m < sum of radii " + fmt(reach) + " m");
      }
    }
  }
  for (const auto& p : s.particles) {
    if (p.fixed) {
      out.fixed_ids.push_back(p.id);
      out.fixed_names.push_back(names[p.id]);
    }
  }

  if (c.stream) {
    const StreamSpec& st = *c.stream;
    const BigSpec& big = *c.big;
    const double rb = 0.5 * big.diameter_m;
    StreamBox box;
    box.diameter_m = st.diameter_m;
    box.solid_fraction = st.solid_fraction;
    box.seed = st.seed;
    box.max_attempts = st.max_attempts;
    box.lo_m = {big.position_m.x - 0.5 * st.width_m, big.position_m.y - 0.5 * st.width_m, 0.0};
    box.hi_m = {big.position_m.x + 0.5 * st.width_m, big.position_m.y + 0.5 * st.width_m, 0.0};
    if (st.velocity_m_s.z < 0.0) {  // stream above the big particle, moving down
      box.lo_m.z = big.position_m.z + rb + st.gap_m;
      box.hi_m.z = box.lo_m.z + st.height_m;
    } else {
      box.hi_m.z = big.position_m.z - rb - st.gap_m;
      box.lo_m.z = box.hi_m.z - st.height_m;
    }
    std::vector<Obstacle> obstacles;
    for (const auto& p : s.particles) obstacles.push_back({p.position_m, p.diameter_m});
    if (stream_count(box) > static_cast<std::uint64_t>(std::numeric_limits<int>::max() / 2)) {
      throw CaseError(c.file + ": stream.solid_fraction = " + fmt(st.solid_fraction) + " asks for " +
                      std::to_string(stream_count(box)) + " particles, more than this DEM handles");
    }
    const bool relaxed = st.placement == StreamSpec::Placement::relaxed;
    RelaxationStats how;
    const StreamResult placed =
        relaxed ? place_relaxed_stream(box, obstacles, st.sweeps, &how) : place_stream(box, obstacles);
    if (!placed.complete && relaxed) {
      throw CaseError(c.file + ": stream.solid_fraction = " + fmt(st.solid_fraction) +
                      " could not be placed by the relaxed placement: " + how.failure +
                      "; lower stream.solid_fraction or enlarge the stream box");
    }
    if (!placed.complete) {
      throw CaseError(c.file + ": stream.solid_fraction = " + fmt(st.solid_fraction) +
                      " cannot be reached by the random non-overlapping placement: only " +
                      std::to_string(placed.centres_m.size()) + " of " + std::to_string(placed.requested_count) +
                      " particles (fraction " + fmt(placed.achieved_solid_fraction) + ") were placed before " +
                      std::to_string(st.max_attempts) + " candidates in a row (stream.max_attempts) were rejected; "
                      "lower stream.solid_fraction or enlarge the stream box");
    }
    out.stream_count = placed.centres_m.size();
    out.stream_target_fraction = st.solid_fraction;
    out.stream_achieved_fraction = placed.achieved_solid_fraction;
    out.stream_lo_m = box.lo_m;
    out.stream_hi_m = box.hi_m;
    const std::size_t mat = c.material_index(st.material);
    for (const Vec3& p : placed.centres_m) {
      ParticleInit q;
      q.id = next_id++;
      q.material = mat;
      q.diameter_m = st.diameter_m;
      q.position_m = p;
      q.velocity_m_s = st.velocity_m_s;
      s.particles.push_back(q);
    }
  }

  // Removal box.
  if (c.domain.lo_m) {
    s.bounds.lo = *c.domain.lo_m;
    s.bounds.hi = *c.domain.hi_m;
    for (std::size_t i = 0; i < s.particles.size(); ++i) {
      const Vec3 p = s.particles[i].position_m;
      if (p.x < s.bounds.lo.x || p.y < s.bounds.lo.y || p.z < s.bounds.lo.z || p.x > s.bounds.hi.x ||
          p.y > s.bounds.hi.y || p.z > s.bounds.hi.z) {
        const std::string what = i < names.size() ? names[i] : "a stream particle";
        throw CaseError(c.file + ": " + what + " lies outside the removal box [domain] lo .. hi; enlarge domain.lo / "
                                              "domain.hi");
      }
    }
  } else if (c.stream) {
    const StreamSpec& st = *c.stream;
    const BigSpec& big = *c.big;
    const double margin = c.domain.margin_m.value_or(0.5 * st.width_m);
    double largest_edge = 1.0;
    if (c.averaging && !c.averaging->edges.empty()) largest_edge = c.averaging->edges.back();
    const double cv_half = 0.5 * largest_edge * (st.diameter_m + big.diameter_m);
    const double downstream =
        c.domain.downstream_m.value_or(std::max(0.5 * big.diameter_m + 5.0e-3, cv_half + 2.0 * st.diameter_m));
    s.bounds.lo = {out.stream_lo_m.x - margin, out.stream_lo_m.y - margin, 0.0};
    s.bounds.hi = {out.stream_hi_m.x + margin, out.stream_hi_m.y + margin, 0.0};
    if (st.velocity_m_s.z < 0.0) {
      s.bounds.hi.z = out.stream_hi_m.z + margin;
      s.bounds.lo.z = big.position_m.z - downstream;
    } else {
      s.bounds.lo.z = out.stream_lo_m.z - margin;
      s.bounds.hi.z = big.position_m.z + downstream;
    }
    // Keep the big and every explicit particle inside, with one diameter to spare (a particle outside would be
    // removed at once).
    for (std::size_t i = 0; i < names.size(); ++i) {
      const Vec3 p = s.particles[i].position_m;
      const double pad = s.particles[i].diameter_m;
      s.bounds.lo = {std::min(s.bounds.lo.x, p.x - pad), std::min(s.bounds.lo.y, p.y - pad),
                     std::min(s.bounds.lo.z, p.z - pad)};
      s.bounds.hi = {std::max(s.bounds.hi.x, p.x + pad), std::max(s.bounds.hi.y, p.y + pad),
                     std::max(s.bounds.hi.z, p.z + pad)};
    }
  }

  out.steps = c.step_count();
  for (const double t : c.output.snapshot_times_s) {
    const auto k = static_cast<std::uint64_t>(std::llround(t / c.time.step_s));
    out.snapshot_steps.push_back(std::min(k, out.steps));
  }
  return out;
}

double estimate_memory_bytes(std::uint64_t n_particles) {
  // Engine state (~250 B: positions, velocities, spins, forces, torques, old forces, Verlet reference
  // positions, ids, diameters, materials), neighbour list and cells (~150 B), one snapshot copy sorted by id
  // (~210 B), checkpoint copy (~150 B): about 760 B per particle, plus ~40 MiB for the bare process and the
  // libraries (LIGGGHTS measured 55 MiB + 35 MiB bare for 58.7k particles).
  constexpr double per_particle = 760.0;
  constexpr double base = 40.0 * 1024.0 * 1024.0;
  return base + per_particle * static_cast<double>(n_particles);
}

}  // namespace ssdrag::dem
