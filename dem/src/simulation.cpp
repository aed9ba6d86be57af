#include "dem/simulation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>
#include <unordered_map>

#include "dem/contact/contact_model.hpp"
#include "dem/contact/effective.hpp"
#include "dem/contact/history.hpp"
#include "dem/detail/parallel.hpp"
#include "dem/detail/particle_setup.hpp"
#include "dem/detail/validate.hpp"
#include "dem/integrate/velocity_verlet.hpp"
#include "dem/neighbor/verlet_list.hpp"
#include "dem/particles.hpp"
#include "ssdrag/detail/number_text.hpp"
#include "ssdrag/error.hpp"

namespace ssdrag::dem {

namespace detail {
namespace {  // validation helpers

std::string fmt(double v) { return ssdrag::detail::shortest_round_trip(v); }  // reads back as v

[[noreturn]] void fail(const std::string& field, const std::string& value, const std::string& rule) {
  throw InvalidArgument("simulation setup: " + field + " = " + value + " " + rule);
}

void finite(const std::string& field, double v) {
  if (!std::isfinite(v)) fail(field, fmt(v), "must be finite");
}

void finite(const std::string& field, const Vec3& v) {
  finite(field + ".x", v.x);
  finite(field + ".y", v.y);
  finite(field + ".z", v.z);
}

}  // namespace

void validate_setup(const SimulationSetup& s) {
  const std::size_t nm = s.materials.size();
  if (nm == 0) fail("materials.size()", "0", "must be >= 1 (no material defined)");
  for (std::size_t k = 0; k < nm; ++k) {
    const Material& m = s.materials[k];
    const std::string f = "materials[" + std::to_string(k) + "] (" + m.name + ").";
    if (!(m.density_kg_m3 > 0.0) || !std::isfinite(m.density_kg_m3))
      fail(f + "density_kg_m3", fmt(m.density_kg_m3), "must be > 0 and finite");
    if (!(m.youngs_modulus_Pa > 0.0) || !std::isfinite(m.youngs_modulus_Pa))
      fail(f + "youngs_modulus_Pa", fmt(m.youngs_modulus_Pa), "must be > 0 and finite");
    if (!(m.poisson_ratio >= 0.0 && m.poisson_ratio <= 0.5))
      fail(f + "poisson_ratio", fmt(m.poisson_ratio), "must be in [0, 0.5]");
  }
  const std::size_t np_expected = nm * (nm + 1) / 2;
  if (s.pair_contact.size() != np_expected)
    fail("pair_contact.size()", std::to_string(s.pair_contact.size()),
         "must be materials.size() * (materials.size() + 1) / 2 = " + std::to_string(np_expected));
  for (std::size_t k = 0; k < s.pair_contact.size(); ++k) {
    const PairContact& c = s.pair_contact[k];
    const std::string f = "pair_contact[" + std::to_string(k) + "].";
    if (!(c.restitution > 0.05 && c.restitution <= 1.0))
      fail(f + "restitution", fmt(c.restitution), "must be in (0.05, 1]");
    if (!(c.friction >= 0.0) || !std::isfinite(c.friction))
      fail(f + "friction", fmt(c.friction), "must be >= 0 and finite");
  }
  if (!(s.time_step_s > 0.0) || !std::isfinite(s.time_step_s))
    fail("time_step_s", fmt(s.time_step_s), "must be > 0 and finite");
  if (s.threads < 1) fail("threads", std::to_string(s.threads), "must be >= 1");
  finite("body_acceleration_m_s2", s.body_acceleration_m_s2);
  const char* axis[3] = {"x", "y", "z"};
  const double los[3] = {s.bounds.lo.x, s.bounds.lo.y, s.bounds.lo.z};
  const double his[3] = {s.bounds.hi.x, s.bounds.hi.y, s.bounds.hi.z};
  for (int a = 0; a < 3; ++a) {
    if (!(los[a] < his[a]))
      fail(std::string("bounds.lo.") + axis[a], fmt(los[a]),
           std::string("must be < bounds.hi.") + axis[a] + " = " + fmt(his[a]));
  }
  if (s.particles.size() >= std::numeric_limits<std::uint32_t>::max())
    fail("particles.size()", std::to_string(s.particles.size()), "must be < 2^32 - 1");
  std::unordered_map<std::uint64_t, std::size_t> seen;
  seen.reserve(s.particles.size());
  for (std::size_t k = 0; k < s.particles.size(); ++k) {
    const ParticleInit& p = s.particles[k];
    const std::string f = "particles[" + std::to_string(k) + "].";
    if (p.material >= nm)
      fail(f + "material", std::to_string(p.material), "must be < materials.size() = " + std::to_string(nm));
    if (!(p.diameter_m > 0.0) || !std::isfinite(p.diameter_m))
      fail(f + "diameter_m", fmt(p.diameter_m), "must be > 0 and finite");
    finite(f + "position_m", p.position_m);
    finite(f + "velocity_m_s", p.velocity_m_s);
    finite(f + "angular_velocity_rad_s", p.angular_velocity_rad_s);
    if (p.fixed && (p.velocity_m_s != Vec3{} || p.angular_velocity_rad_s != Vec3{}))
      fail(f + "velocity_m_s / angular_velocity_rad_s", "nonzero",
           "must be zero for a fixed particle (fixed particles never move)");
    const auto [it, inserted] = seen.emplace(p.id, k);
    if (!inserted)
      fail(f + "id", std::to_string(p.id), "duplicates particles[" + std::to_string(it->second) + "].id; ids must be unique");
  }
}

}  // namespace detail

namespace {

using Model = contact::HertzMindlin;

/// Verlet skin as a fraction of the smallest particle diameter. The list is rebuilt once any particle has
/// moved skin/2, so this only trades rebuild frequency against list length.
constexpr double kSkinPerMinDiameter = 0.25;

using detail::sphere_mass;

double skin_for(const SimulationSetup& s) {
  double d_min = 0.0;
  for (const auto& p : s.particles) d_min = (d_min == 0.0) ? p.diameter_m : std::min(d_min, p.diameter_m);
  return d_min > 0.0 ? kSkinPerMinDiameter * d_min : 1.0;
}

}  // namespace

struct Simulation::Impl {
  SimulationSetup setup;
  std::size_t n_materials = 0;
  std::vector<contact::PairParameters> pair_table;
  Particles p;
  neighbor::VerletList list;
  contact::ContactHistory history;
  // Per-pair results of the last evaluation (aligned with the pair list).
  std::vector<std::uint8_t> touch;
  std::vector<double> pfx, pfy, pfz, tix, tiy, tiz, tjx, tjy, tjz;
  std::vector<std::uint32_t> fixed_index;  ///< internal index of each fixed particle, setup order
  std::vector<std::uint32_t> fixed_contacts;
  std::uint64_t step = 0;
  std::uint64_t removed = 0;
  Vec3 removed_momentum{};
  // Scratch (reused, no allocation per step once warmed up).
  std::vector<std::uint64_t> old_keys;
  std::vector<std::uint8_t> keep;
  std::vector<std::uint32_t> old_to_new, kept_pairs;

  explicit Impl(const SimulationSetup& s) : setup(s), list(skin_for(s)) {
    detail::validate_setup(s);
    n_materials = s.materials.size();
    pair_table = contact::make_pair_table(s.materials, s.pair_contact);
  }

  void resize_pair_outputs() {
    const std::size_t n = list.size();
    touch.assign(n, 0);
    for (auto* v : {&pfx, &pfy, &pfz, &tix, &tiy, &tiz, &tjx, &tjy, &tjz}) v->resize(n);
  }

  void rebuild() {
    old_keys.assign(list.keys().begin(), list.keys().end());
    list.build(p, setup.threads);
    history.carry_over(old_keys, list.keys());
    resize_pair_outputs();
  }

  /// Pair forces (parallel, each pair independent), then per-particle sums over each particle's pairs in
  /// ascending pair order (parallel over particles). The result depends neither on the thread count nor on
  /// when the list was built: only touching pairs contribute, and their order is canonical.
  void evaluate_forces(double spring_dt) {
    const std::size_t np = list.size();
    const auto& first = list.first();
    const auto& second = list.second();
    auto& spring = history.spring();
    const int nt = setup.threads;
#pragma omp parallel for schedule(static) num_threads(nt) if (detail::go_parallel(nt, np))
    for (std::size_t q = 0; q < np; ++q) {
      const std::uint32_t i = first[q], j = second[q];
      const contact::SphereState si{p.position(i), p.velocity(i), p.angular_velocity(i), p.radius_m[i]};
      const contact::SphereState sj{p.position(j), p.velocity(j), p.angular_velocity(j), p.radius_m[j]};
      contact::ContactGeometry g;
      if (!contact::make_geometry(si, sj, g)) {
        touch[q] = 0;
        spring[q] = Vec3{};  // surfaces apart: the spring is reset (LIGGGHTS)
        continue;
      }
      touch[q] = 1;
      const auto& params = pair_table[pair_index(p.material[i], p.material[j], n_materials)];
      const double m_eff = contact::effective_mass(p.mass_kg[i], p.mass_kg[j]);  // eq. (8)
      const contact::PairForce f = Model::compute(g, m_eff, params, spring_dt, spring[q]);
      pfx[q] = f.force_on_i_N.x; pfy[q] = f.force_on_i_N.y; pfz[q] = f.force_on_i_N.z;
      tix[q] = f.torque_on_i_N_m.x; tiy[q] = f.torque_on_i_N_m.y; tiz[q] = f.torque_on_i_N_m.z;
      tjx[q] = f.torque_on_j_N_m.x; tjy[q] = f.torque_on_j_N_m.y; tjz[q] = f.torque_on_j_N_m.z;
    }
    const std::size_t n = p.size();
    const auto& off = list.inc_offset();
    const auto& ip = list.inc_pair();
    const auto& is = list.inc_side();
#pragma omp parallel for schedule(static) num_threads(nt) if (detail::go_parallel(nt, n))
    for (std::size_t k = 0; k < n; ++k) {
      double fx = 0.0, fy = 0.0, fz = 0.0, tx = 0.0, ty = 0.0, tz = 0.0;
      for (std::uint32_t e = off[k]; e < off[k + 1]; ++e) {
        const std::uint32_t q = ip[e];
        if (touch[q] == 0) continue;
        if (is[e] == 0) {
          fx += pfx[q]; fy += pfy[q]; fz += pfz[q];
          tx += tix[q]; ty += tiy[q]; tz += tiz[q];
        } else {
          fx -= pfx[q]; fy -= pfy[q]; fz -= pfz[q];
          tx += tjx[q]; ty += tjy[q]; tz += tjz[q];
        }
      }
      p.fx[k] = fx; p.fy[k] = fy; p.fz[k] = fz;
      p.tx[k] = tx; p.ty[k] = ty; p.tz[k] = tz;
    }
    count_fixed_contacts();
  }

  void count_fixed_contacts() {
    const auto& off = list.inc_offset();
    const auto& ip = list.inc_pair();
    fixed_contacts.assign(fixed_index.size(), 0);
    for (std::size_t k = 0; k < fixed_index.size(); ++k) {
      const std::uint32_t i = fixed_index[k];
      std::uint32_t c = 0;
      for (std::uint32_t e = off[i]; e < off[i + 1]; ++e) c += touch[ip[e]];
      fixed_contacts[k] = c;
    }
  }

  /// Removes free particles whose centre is outside the bounds (NaN positions count as outside), adding
  /// their momentum m v to the removed momentum, in internal order.
  void remove_outside() {
    const std::size_t n = p.size();
    const Bounds& b = setup.bounds;
    bool any = false;
    for (std::size_t i = 0; i < n && !any; ++i) {
      if (p.fixed[i] != 0) continue;
      any = !(p.x[i] >= b.lo.x && p.x[i] <= b.hi.x && p.y[i] >= b.lo.y && p.y[i] <= b.hi.y &&
              p.z[i] >= b.lo.z && p.z[i] <= b.hi.z);
    }
    if (!any) return;
    keep.assign(n, 1);
    for (std::size_t i = 0; i < n; ++i) {
      if (p.fixed[i] != 0) continue;
      const bool inside = p.x[i] >= b.lo.x && p.x[i] <= b.hi.x && p.y[i] >= b.lo.y && p.y[i] <= b.hi.y &&
                          p.z[i] >= b.lo.z && p.z[i] <= b.hi.z;
      if (inside) continue;
      keep[i] = 0;
      ++removed;
      removed_momentum += p.mass_kg[i] * p.velocity(i);
    }
    p.compact(keep, old_to_new);
    list.remove_particles(old_to_new, kept_pairs);
    auto& spring = history.spring();
    for (std::size_t w = 0; w < kept_pairs.size(); ++w) spring[w] = spring[kept_pairs[w]];
    spring.resize(kept_pairs.size());
    resize_pair_outputs();  // contents are rewritten by the next evaluation
    for (auto& f : fixed_index) f = old_to_new[f];
  }

  void advance() {
    const double dt = setup.time_step_s;
    const int nt = setup.threads;
    integrate::half_kick(p, 0.5 * dt, setup.body_acceleration_m_s2, nt);
    integrate::drift(p, dt, nt);
    remove_outside();
    if (list.needs_rebuild(p, nt)) rebuild();
    evaluate_forces(dt);
    integrate::half_kick(p, 0.5 * dt, setup.body_acceleration_m_s2, nt);
    ++step;
  }

  [[nodiscard]] ParticleState export_particles() const {
    ParticleState s;
    const std::size_t n = p.size();
    s.id = p.id;
    s.material.resize(n);
    s.diameter_m.resize(n);
    s.density_kg_m3.resize(n);
    s.fixed = p.fixed;
    s.position_m.resize(n);
    s.velocity_m_s.resize(n);
    s.angular_velocity_rad_s.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      s.material[i] = p.material[i];
      s.diameter_m[i] = 2.0 * p.radius_m[i];
      s.density_kg_m3[i] = setup.materials[p.material[i]].density_kg_m3;
      s.position_m[i] = p.position(i);
      s.velocity_m_s[i] = p.velocity(i);
      s.angular_velocity_rad_s[i] = p.angular_velocity(i);
    }
    return s;
  }
};

Simulation::Simulation(const SimulationSetup& setup) : impl_(std::make_unique<Impl>(setup)) {
  Impl& m = *impl_;
  m.fixed_index = detail::load_setup(m.p, setup);
  m.list.build(m.p, setup.threads);
  m.history.reset(m.list.size());
  m.resize_pair_outputs();
  m.evaluate_forces(0.0);  // set-up evaluation: springs are not advanced (LAMMPS/LIGGGHTS setup)
}

Simulation::Simulation(const SimulationSetup& setup, const EngineState& state)
    : impl_(std::make_unique<Impl>(setup)) {
  Impl& m = *impl_;
  detail::LoadedState loaded = detail::load_state(m.p, setup, state);
  m.fixed_index = std::move(loaded.fixed_index);
  const auto& index = loaded.index;
  auto bad = [](const std::string& what) { throw InvalidArgument("engine state: " + what); };
  m.step = state.step;
  m.removed = state.removed;
  m.removed_momentum = state.removed_momentum_kg_m_s;
  m.list.build(m.p, setup.threads);
  m.history.reset(m.list.size());
  m.resize_pair_outputs();
  const auto& keys = m.list.keys();
  for (const ContactHistoryEntry& h : state.history) {
    const auto a = index.find(h.id_a), b = index.find(h.id_b);
    if (a == index.end() || b == index.end())
      bad("history entry (" + std::to_string(h.id_a) + ", " + std::to_string(h.id_b) + ") names an unknown id");
    const std::uint32_t i = std::min(a->second, b->second), j = std::max(a->second, b->second);
    const auto it = std::lower_bound(keys.begin(), keys.end(), contact::pair_key(i, j));
    if (it == keys.end() || *it != contact::pair_key(i, j))
      bad("history entry (" + std::to_string(h.id_a) + ", " + std::to_string(h.id_b) + ") is not a contact");
    const auto q = static_cast<std::size_t>(it - keys.begin());
    m.history.spring()[q] = h.spring_m;
    // state() lists exactly the pairs touching at the last evaluation, so the touch flags (and with them
    // fixed_contacts(), contact_pairs()) are restored exactly, without re-deciding contact geometrically.
    m.touch[q] = 1;
  }
  m.count_fixed_contacts();
}

Simulation::~Simulation() = default;
Simulation::Simulation(Simulation&&) noexcept = default;
Simulation& Simulation::operator=(Simulation&&) noexcept = default;

void Simulation::step() { impl_->advance(); }

std::uint64_t Simulation::step_count() const { return impl_->step; }
double Simulation::time_s() const { return static_cast<double>(impl_->step) * impl_->setup.time_step_s; }
std::size_t Simulation::particle_count() const { return impl_->p.size(); }
std::size_t Simulation::fixed_count() const { return impl_->fixed_index.size(); }

Vec3 Simulation::fixed_force_N(std::size_t k) const {
  if (k >= impl_->fixed_index.size())
    throw InvalidArgument("fixed_force_N: k = " + std::to_string(k) + " must be < fixed_count() = " +
                          std::to_string(impl_->fixed_index.size()));
  return impl_->p.force(impl_->fixed_index[k]);
}

std::size_t Simulation::fixed_contacts(std::size_t k) const {
  if (k >= impl_->fixed_index.size())
    throw InvalidArgument("fixed_contacts: k = " + std::to_string(k) + " must be < fixed_count() = " +
                          std::to_string(impl_->fixed_index.size()));
  return impl_->fixed_contacts[k];
}

std::uint64_t Simulation::removed_count() const { return impl_->removed; }
Vec3 Simulation::removed_momentum_kg_m_s() const { return impl_->removed_momentum; }
ParticleState Simulation::particles() const { return impl_->export_particles(); }

EngineState Simulation::state() const {
  const Impl& m = *impl_;
  EngineState s;
  s.particles = m.export_particles();
  const std::size_t n = m.p.size();
  s.force_N.resize(n);
  s.torque_N_m.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    s.force_N[i] = m.p.force(i);
    s.torque_N_m[i] = m.p.torque(i);
  }
  for (std::size_t q = 0; q < m.list.size(); ++q) {
    if (m.touch[q] == 0) continue;
    const std::uint64_t a = m.p.id[m.list.first()[q]], b = m.p.id[m.list.second()[q]];
    s.history.push_back({std::min(a, b), std::max(a, b), m.history.spring()[q]});
  }
  s.step = m.step;
  s.time_s = time_s();
  s.removed = m.removed;
  s.removed_momentum_kg_m_s = m.removed_momentum;
  return s;
}

std::vector<std::pair<std::uint64_t, std::uint64_t>> Simulation::contact_pairs() const {
  const Impl& m = *impl_;
  std::vector<std::pair<std::uint64_t, std::uint64_t>> out;
  for (std::size_t q = 0; q < m.list.size(); ++q) {
    if (m.touch[q] == 0) continue;
    const std::uint64_t a = m.p.id[m.list.first()[q]], b = m.p.id[m.list.second()[q]];
    out.emplace_back(std::min(a, b), std::max(a, b));
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::uint64_t Simulation::neighbor_builds() const { return impl_->list.builds(); }

double Simulation::hertz_contact_time_s(const Material& a, double d_a_m, const Material& b, double d_b_m,
                                        double approach_speed_m_s) {
  auto positive = [](const char* name, double v) {
    if (!(v > 0.0) || !std::isfinite(v))
      throw InvalidArgument(std::string("hertz_contact_time_s: ") + name + " = " + std::to_string(v) +
                            " must be > 0 and finite");
  };
  positive("d_a_m", d_a_m);
  positive("d_b_m", d_b_m);
  positive("approach_speed_m_s", approach_speed_m_s);
  positive("a.density_kg_m3", a.density_kg_m3);
  positive("b.density_kg_m3", b.density_kg_m3);
  positive("a.youngs_modulus_Pa", a.youngs_modulus_Pa);
  positive("b.youngs_modulus_Pa", b.youngs_modulus_Pa);
  const double ra = 0.5 * d_a_m, rb = 0.5 * d_b_m;
  const double m_eff = contact::effective_mass(sphere_mass(a.density_kg_m3, ra), sphere_mass(b.density_kg_m3, rb));
  const double r_eff = contact::effective_radius(ra, rb);
  const double y_eff = contact::effective_youngs_modulus(a, b);
  // Johnson (1985): t_c = 2.868 (m*^2 / (R* Y*^2 v))^(1/5)
  return 2.868 * std::pow(m_eff * m_eff / (r_eff * y_eff * y_eff * approach_speed_m_s), 0.2);
}

}  // namespace ssdrag::dem
