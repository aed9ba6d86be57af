// Chung & Ooi (2011) single-impact benchmarks, compared with theory: Hertz (Johnson 1985) for elastic
// normal impacts, the restitution obtained by integrating the model's own contact ODE independently
// (high-accuracy RK4) for damped impacts, and rigid-body impulse theory for oblique impacts in gross
// sliding. Setups from ../shared/reference/chung-ooi.md.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "../engine/test_support.hpp"
#include "dem/simulation.hpp"

namespace ssdrag::dem::test {
namespace {

struct ImpactResult {
  double contact_time_s = 0.0;
  double max_overlap_m = 0.0;
  Vec3 v_out[2]{};
  Vec3 w_out[2]{};
  bool separated = false;
};

/// Runs a two-particle setup (particles 0 and 1) until the spheres have touched and separated again.
ImpactResult run_impact(const SimulationSetup& s, std::size_t max_steps) {
  Simulation sim(s);
  ImpactResult r;
  const double dt = s.time_step_s;
  const double rs = 0.5 * (s.particles[0].diameter_m + s.particles[1].diameter_m);
  auto gap_of = [&](const ParticleState& p) { return norm(p.position_m[0] - p.position_m[1]) - rs; };
  double gap_prev = gap_of(sim.particles());
  double t_start = -1.0;
  bool in_contact = false;
  for (std::size_t k = 0; k < max_steps; ++k) {
    sim.step();
    const ParticleState p = sim.particles();
    const double gap = gap_of(p);
    const double t = sim.time_s();
    if (!in_contact && gap < 0.0) {
      in_contact = true;
      t_start = t - dt * gap / (gap - gap_prev);  // linear interpolation of the zero crossing
    }
    if (in_contact) r.max_overlap_m = std::max(r.max_overlap_m, -gap);
    if (in_contact && gap >= 0.0) {
      const double t_end = t - dt * gap / (gap - gap_prev);
      r.contact_time_s = t_end - t_start;
      for (int i = 0; i < 2; ++i) {
        r.v_out[i] = p.velocity_m_s[static_cast<std::size_t>(i)];
        r.w_out[i] = p.angular_velocity_rad_s[static_cast<std::size_t>(i)];
      }
      r.separated = true;
      break;
    }
    gap_prev = gap;
  }
  return r;
}

double rel(double a, double b) { return std::fabs(a - b) / std::fabs(b); }

double y_eff(const Material& a, const Material& b) {
  return 1.0 / ((1 - a.poisson_ratio * a.poisson_ratio) / a.youngs_modulus_Pa +
                (1 - b.poisson_ratio * b.poisson_ratio) / b.youngs_modulus_Pa);
}

// Hertz (Johnson 1985), as in contact-models.md.
double hertz_max_overlap(double m_eff, double r_eff, double y, double v) {
  return std::pow(15.0 * m_eff * v * v / (16.0 * y * std::sqrt(r_eff)), 0.4);
}
double hertz_contact_time(double m_eff, double r_eff, double y, double v) {
  return 2.868 * std::pow(m_eff * m_eff / (r_eff * y * y * v), 0.2);
}

/// Normal restitution of the model's contact law, integrated independently: m_dyn x'' = -F_n(x, x') with
/// F_n = (4/3) Y* sqrt(R*) x^1.5 - gamma(x) (-x'), gamma = -2 sqrt(5/6) beta sqrt(2 Y* sqrt(R* x) m_damp);
/// x the overlap. Returns v_out / v_in. RK4 with 200000 steps per Hertz contact time.
struct OdeImpact {
  double restitution = 0.0;  ///< v_out / v_in
  double abs_ratio = 0.0;    ///< int |F_n| dt / int F_n dt (> 1 when damping makes F_n attractive near the end)
};

OdeImpact ode_impact(double m_dyn, double m_damp, double r_eff, double y, double e_set, double v_in) {
  const double l = std::log(e_set);
  const double beta = l / std::sqrt(l * l + std::numbers::pi * std::numbers::pi);
  auto acc = [&](double x, double u) {  // u = d(overlap)/dt, > 0 approaching
    if (x <= 0.0) return 0.0;
    const double a = std::sqrt(r_eff * x);
    const double kn = 4.0 / 3.0 * y * a;
    const double gamma = -2.0 * std::sqrt(5.0 / 6.0) * beta * std::sqrt(2.0 * y * a * m_damp);
    const double fn = kn * x + gamma * u;  // v_n = -u
    return -fn / m_dyn;
  };
  const double h = hertz_contact_time(m_dyn, r_eff, y, v_in) / 200000.0;
  double x = 0.0, u = v_in, j_abs = 0.0;
  for (int k = 0; k < 4000000; ++k) {
    const double k1x = u, k1u = acc(x, u);
    const double k2x = u + 0.5 * h * k1u, k2u = acc(x + 0.5 * h * k1x, u + 0.5 * h * k1u);
    const double k3x = u + 0.5 * h * k2u, k3u = acc(x + 0.5 * h * k2x, u + 0.5 * h * k2u);
    const double k4x = u + h * k3u, k4u = acc(x + h * k3x, u + h * k3u);
    const double xn = x + h / 6.0 * (k1x + 2 * k2x + 2 * k3x + k4x);
    const double un = u + h / 6.0 * (k1u + 2 * k2u + 2 * k3u + k4u);
    if (k > 10 && xn <= 0.0) {
      // interpolate the exit speed at x = 0
      const double f = x / (x - xn);
      const double u_out = u + f * (un - u);
      return {-u_out / v_in, m_dyn * j_abs / (m_dyn * (v_in - u_out))};
    }
    j_abs += h / 6.0 * (std::fabs(k1u) + 2 * std::fabs(k2u) + 2 * std::fabs(k3u) + std::fabs(k4u));
    x = xn;
    u = un;
  }
  return {-1.0, 0.0};
}

double ode_restitution(double m_dyn, double m_damp, double r_eff, double y, double e_set, double v_in) {
  return ode_impact(m_dyn, m_damp, r_eff, y, e_set, v_in).restitution;
}

/// Oblique impact of a sphere on a flat fixed surface under the model's contact law (eqs. 3-9 with the
/// LIGGGHTS spring rules: Coulomb test on the spring force, reset to the limit while sliding, damping only
/// while sticking, lever R - delta/2), integrated independently with symplectic Euler at 1/400000 of the
/// contact time. Returns the rebound tangential velocity and spin. The sphere moves in x, spins about y.
struct OdeOblique {
  double vt_out = 0.0, w_out = 0.0, vn_out = 0.0;
};
OdeOblique ode_oblique(double m, double m_damp, double radius, double r_eff, double y, double g, double e_set,
                       double mu, double vn_in, double vt_in) {
  const double l = std::log(e_set);
  const double beta = l / std::sqrt(l * l + std::numbers::pi * std::numbers::pi);
  const double inertia = 0.4 * m * radius * radius;
  const double h = hertz_contact_time(m, r_eff, y, vn_in) / 400000.0;
  double x = 0.0, u = vn_in, vt = vt_in, w = 0.0, xi = 0.0;
  for (int k = 0; k < 8000000; ++k) {
    x += h * u;
    if (k > 10 && x <= 0.0) break;
    const double a = std::sqrt(r_eff * x);
    const double kn = 4.0 / 3.0 * y * a, kt = 8.0 * g * a;
    const double gn = -2.0 * std::sqrt(5.0 / 6.0) * beta * std::sqrt(2.0 * y * a * m_damp);
    const double gt = -2.0 * std::sqrt(5.0 / 6.0) * beta * std::sqrt(kt * m_damp);
    const double fn = kn * x + gn * u;  // v_n = -u
    const double lever = radius - 0.5 * x;
    const double vrel = vt - lever * w;  // contact-point slip velocity
    xi += h * vrel;
    double ft;
    if (kt * std::fabs(xi) > mu * std::fabs(fn)) {
      ft = -std::copysign(mu * std::fabs(fn), xi);
      xi = -ft / kt;
    } else {
      ft = -kt * xi - gt * vrel;
    }
    u -= h * fn / m;
    vt += h * ft / m;
    w -= h * lever * ft / inertia;  // torque -lever (n x F_t), n = e_z, F_t along e_x
  }
  return {vt, w, -u};
}

// --- Test 1: elastic normal impact of two identical spheres -------------------------------------------
void elastic_identical(const Material& mat, double expect_overlap, double expect_tc) {
  const double radius = 0.010, v = 10.0;
  SimulationSetup s = one_material(mat, 1.0, 0.0, 1.0e-8);
  const double d = 2 * radius, gap = 1.0e-5;
  s.particles = {particle(1, d, {0, 0, radius + 0.5 * gap}, {0, 0, -v}),
                 particle(2, d, {0, 0, -radius - 0.5 * gap}, {0, 0, v})};
  const ImpactResult r = run_impact(s, 20000);
  ASSERT_TRUE(r.separated);
  const double m = sphere_mass(mat.density_kg_m3, d);
  const double m_eff = 0.5 * m, r_eff = 0.5 * radius, y = y_eff(mat, mat);
  const double dmax = hertz_max_overlap(m_eff, r_eff, y, 2 * v);
  const double tc = hertz_contact_time(m_eff, r_eff, y, 2 * v);
  std::printf("[chung-ooi 1] %s: max overlap %.6e m (Hertz %.6e, err %.3e), contact time %.6e s (Hertz %.6e, err %.3e)\n",
              mat.name.c_str(), r.max_overlap_m, dmax, rel(r.max_overlap_m, dmax), r.contact_time_s, tc,
              rel(r.contact_time_s, tc));
  EXPECT_LT(rel(r.max_overlap_m, dmax), 0.01);
  EXPECT_LT(rel(r.contact_time_s, tc), 0.01);
  // The Hertz numbers themselves against the table in chung-ooi.md (3 significant figures).
  EXPECT_NEAR(dmax, expect_overlap, 0.006 * expect_overlap);
  EXPECT_NEAR(tc, expect_tc, 0.006 * expect_tc);
  // Elastic: the spheres exchange velocities, energy is conserved to the integrator's error.
  EXPECT_NEAR(r.v_out[0].z, v, 1e-3 * v);
  EXPECT_NEAR(r.v_out[1].z, -v, 1e-3 * v);
  EXPECT_NEAR(r.v_out[0].z + r.v_out[1].z, 0.0, 1e-12);
  // The header's helper gives the same Hertz time.
  EXPECT_NEAR(Simulation::hertz_contact_time_s(mat, d, mat, d, 2 * v), tc, 1e-12 * tc);
}

TEST(ChungOoi, Test1ElasticNormalImpactGlass) {
  elastic_identical({"glass", 2800.0, 4.8e10, 0.20}, 2.74e-4, 40.3e-6);
}
TEST(ChungOoi, Test1ElasticNormalImpactLimestone) {
  elastic_identical({"limestone", 2500.0, 2.0e10, 0.25}, 3.68e-4, 54.2e-6);
}

// --- Test 2: sphere on a rigid plane (emulated: a fixed sphere 10^4 times larger and 10^15 times stiffer) ---
// Checks the recorded force on the fixed particle too: its maximum against Hertz's F_max.
void rigid_plane(const Material& mat, double expect_overlap, double expect_force, double expect_tc) {
  const double radius = 0.10, v = 0.2, big = 1000.0;
  const Material plane{"rigid", mat.density_kg_m3, 1.0e25, 0.3};
  SimulationSetup s;
  s.materials = {mat, plane};
  s.pair_contact = {PairContact{1.0, 0.0}, PairContact{1.0, 0.0}, PairContact{1.0, 0.0}};
  s.time_step_s = 2.0e-7;
  s.particles = {particle(1, 2 * radius, {0, 0, big + radius + 1e-7}, {0, 0, -v}, false, 0),
                 particle(2, 2 * big, {0, 0, 0}, {}, true, 1)};
  Simulation sim(s);
  double f_max = 0.0, overlap_max = 0.0;
  std::uint64_t steps_in_contact = 0;
  bool touched = false;
  for (int k = 0; k < 20000; ++k) {
    sim.step();
    if (sim.fixed_contacts(0) == 0) {
      if (touched) break;
      continue;
    }
    touched = true;
    ++steps_in_contact;
    f_max = std::max(f_max, -sim.fixed_force_N(0).z);  // the plane is pushed down
    const ParticleState p = sim.particles();
    overlap_max = std::max(overlap_max, radius + big - norm(p.position_m[0] - p.position_m[1]));
  }
  const double m = sphere_mass(mat.density_kg_m3, 2 * radius);
  const double y = 1.0 / ((1 - mat.poisson_ratio * mat.poisson_ratio) / mat.youngs_modulus_Pa);
  const double r_eff = radius * big / (radius + big);
  const double dmax = hertz_max_overlap(m, r_eff, y, v);
  const double fmax = 4.0 / 3.0 * y * std::sqrt(r_eff) * std::pow(dmax, 1.5);
  const double tc = hertz_contact_time(m, r_eff, y, v);
  const double tc_steps = static_cast<double>(steps_in_contact) * s.time_step_s;
  std::printf("[chung-ooi 2] %s: max overlap err %.3e, max force on the fixed particle %.5g N (Hertz %.5g, err %.3e), "
              "contact time (steps) err %.3e\n",
              mat.name.c_str(), rel(overlap_max, dmax), f_max, fmax, rel(f_max, fmax), rel(tc_steps, tc));
  EXPECT_LT(rel(overlap_max, dmax), 0.01);
  EXPECT_LT(rel(f_max, fmax), 0.01);
  EXPECT_LT(rel(tc_steps, tc), 0.01);
  EXPECT_NEAR(dmax, expect_overlap, 0.006 * expect_overlap);  // chung-ooi.md table
  EXPECT_NEAR(fmax, expect_force, 0.006 * expect_force);
  EXPECT_NEAR(tc, expect_tc, 0.006 * expect_tc);
}

TEST(ChungOoi, Test2SphereOnRigidPlaneAlAlloy) { rigid_plane({"al_alloy", 2699.0, 7.0e10, 0.30}, 4.97e-5, 11.37e3, 0.732e-3); }
TEST(ChungOoi, Test2SphereOnRigidPlaneMgAlloy) { rigid_plane({"mg_alloy", 1800.0, 4.0e10, 0.35}, 5.21e-5, 7.23e3, 0.767e-3); }

// --- Test 3: normal impact on a "plane" (a fixed sphere 400x larger) at several e -----------------------
TEST(ChungOoi, Test3RestitutionAgainstFixedSphere) {
  const Material alox{"alumina", 4000.0, 3.8e11, 0.23};
  const double radius = 0.0025, v = 3.9, big = 1.0;
  for (const double e : {0.2, 0.4, 0.6, 0.8, 0.95, 1.0}) {
    SimulationSetup s = one_material(alox, e, 0.0, 5.0e-9);
    s.particles = {particle(1, 2 * radius, {0, 0, big + radius + 1e-8}, {0, 0, -v}),
                   particle(2, 2 * big, {0, 0, 0}, {}, true)};
    const ImpactResult r = run_impact(s, 200000);
    ASSERT_TRUE(r.separated);
    const double e_achieved = r.v_out[0].z / v;
    const double m = sphere_mass(alox.density_kg_m3, 2 * radius), mb = sphere_mass(alox.density_kg_m3, 2 * big);
    const double m_eff = m * mb / (m + mb), r_eff = radius * big / (radius + big);
    const double e_ode = ode_restitution(m, m_eff, r_eff, y_eff(alox, alox), e, v);
    std::printf("[chung-ooi 3] e set %.3f achieved %.5f (contact ODE %.5f, err vs ODE %.2e, vs set %.2e)\n", e,
                e_achieved, e_ode, std::fabs(e_achieved - e_ode), std::fabs(e_achieved - e));
    EXPECT_NEAR(e_achieved, e_ode, 5e-4);
    // With m* = m (the fixed sphere is 6.4e7 times heavier) eq. (5) with the 2 sqrt(5/6) prefactor gives
    // back the set e: the contact ODE returns e to 1e-5, the engine to its time-step error.
    EXPECT_NEAR(e_ode, e, 1e-4);
    EXPECT_NEAR(e_achieved, e, 1e-3);
    EXPECT_EQ(r.v_out[0].x, 0.0);
    EXPECT_EQ(r.v_out[1].z, 0.0);  // the fixed sphere does not move
  }
}

// --- Test 4: oblique impacts, mu = 0.092, e = 0.98, |v| = 3.9 m/s ----------------------------------------
TEST(ChungOoi, Test4ObliqueImpactSlidingAndSticking) {
  const Material alox{"alumina", 4000.0, 3.8e11, 0.23};
  const double radius = 0.0025, speed = 3.9, big = 1.0, mu = 0.092, e = 0.98;
  for (const double angle_deg : {5.0, 10.0, 20.0, 30.0, 40.0, 50.0, 60.0, 70.0, 80.0}) {
    const double th = angle_deg * std::numbers::pi / 180.0;
    const double vt = speed * std::sin(th), vn = speed * std::cos(th);
    SimulationSetup s = one_material(alox, e, mu, 5.0e-9);
    s.particles = {particle(1, 2 * radius, {0, 0, big + radius + 1e-8}, {vt, 0, -vn}),
                   particle(2, 2 * big, {0, 0, 0}, {}, true)};
    const ImpactResult r = run_impact(s, 100000);
    ASSERT_TRUE(r.separated);
    const double jn = r.v_out[0].z + vn;       // normal impulse / m = (1 + e_achieved) v_n
    const double dvt = vt - r.v_out[0].x;      // tangential impulse / m
    const double w = r.w_out[0].y;
    // Tangential impulse and spin are tied by the torque arm (R - delta/2 ~ R): w = 5 dvt / (2 R).
    EXPECT_NEAR(w, 2.5 * dvt / radius, 5e-3 * std::fabs(2.5 * dvt / radius) + 1e-9);
    // Coulomb: the tangential impulse never exceeds mu times the normal one.
    EXPECT_LE(dvt, mu * jn * (1.0 + 1e-3));
    const bool gross_sliding = vt / vn > 3.5 * mu * (1.0 + e) * 1.15;  // clear of the transition
    const double vt_theory = gross_sliding ? vt - mu * jn : vt;
    const double w_theory = 2.5 * mu * jn / radius;  // 5 mu (1 + e) v_n / (2 R)
    std::printf("[chung-ooi 4] %4.0f deg: v_t,out %.5f m/s, w %.3f rad/s, e_n %.4f; gross sliding theory v_t %.5f, "
                "w %.3f (%s, w err %.2e)\n",
                angle_deg, r.v_out[0].x, w, jn / vn - 1.0, vt - mu * jn, w_theory,
                gross_sliding ? "sliding" : "sticking regime", rel(w, w_theory));
    if (gross_sliding) {
      EXPECT_NEAR(r.v_out[0].x, vt_theory, 5e-3 * vt);
      EXPECT_LT(rel(w, w_theory), 5e-3);
    } else if (vt / vn < 3.5 * mu * (1.0 + e) * 0.85) {
      EXPECT_LT(dvt, mu * jn);  // sticking: less than the full Coulomb impulse is used
      EXPECT_LT(w, w_theory);
    }
    EXPECT_NEAR(jn / vn - 1.0, e, 0.03);
    // Every regime, sticking included: the engine against the finely integrated contact law.
    const double m = sphere_mass(alox.density_kg_m3, 2 * radius), mb = sphere_mass(alox.density_kg_m3, 2 * big);
    const double g_eff = 1.0 / (4.0 * (2.0 - alox.poisson_ratio) * (1.0 + alox.poisson_ratio) / alox.youngs_modulus_Pa);
    const OdeOblique ode = ode_oblique(m, m * mb / (m + mb), radius, radius * big / (radius + big),
                                       y_eff(alox, alox), g_eff, e, mu, vn, vt);
    std::printf("[chung-ooi 4] %4.0f deg: contact law integrated finely: v_t,out %.5f m/s, w %.3f rad/s "
                "(engine - fine: %.2e m/s, %.2e rad/s)\n",
                angle_deg, ode.vt_out, ode.w_out, r.v_out[0].x - ode.vt_out, w - ode.w_out);
    EXPECT_NEAR(r.v_out[0].x, ode.vt_out, 1e-4 * speed);                    // measured <= 7.7e-5 m/s
    EXPECT_NEAR(w, ode.w_out, 1e-4 * 2.5 * mu * 2.0 * speed / radius);       // measured <= 0.018 rad/s
  }
}

// --- Test 8 style: spheres of different size -----------------------------------------------------------
TEST(ChungOoi, Test8ElasticImpactOfDifferentSizedSpheres) {
  const Material glass{"glass", 2800.0, 4.8e10, 0.20};
  const double r1 = 0.010, r2 = 0.004, v1 = 2.0, v2 = -3.0;
  SimulationSetup s = one_material(glass, 1.0, 0.0, 5.0e-9);
  s.particles = {particle(1, 2 * r1, {0, 0, -r1 - 5e-6}, {0, 0, v1}),
                 particle(2, 2 * r2, {0, 0, r2 + 5e-6}, {0, 0, v2})};
  const ImpactResult r = run_impact(s, 100000);
  ASSERT_TRUE(r.separated);
  const double m1 = sphere_mass(glass.density_kg_m3, 2 * r1), m2 = sphere_mass(glass.density_kg_m3, 2 * r2);
  const double m_eff = m1 * m2 / (m1 + m2), r_eff = r1 * r2 / (r1 + r2), y = y_eff(glass, glass);
  const double dmax = hertz_max_overlap(m_eff, r_eff, y, v1 - v2);
  const double tc = hertz_contact_time(m_eff, r_eff, y, v1 - v2);
  std::printf("[chung-ooi 8] R %.3g/%.3g: max overlap err %.3e, contact time err %.3e\n", r1, r2,
              rel(r.max_overlap_m, dmax), rel(r.contact_time_s, tc));
  EXPECT_LT(rel(r.max_overlap_m, dmax), 0.01);
  EXPECT_LT(rel(r.contact_time_s, tc), 0.01);
  // Elastic collision of unequal masses.
  const double v1_out = ((m1 - m2) * v1 + 2 * m2 * v2) / (m1 + m2);
  const double v2_out = ((m2 - m1) * v2 + 2 * m1 * v1) / (m1 + m2);
  EXPECT_NEAR(r.v_out[0].z, v1_out, 1e-3 * std::fabs(v1 - v2));
  EXPECT_NEAR(r.v_out[1].z, v2_out, 1e-3 * std::fabs(v1 - v2));
  EXPECT_NEAR(m1 * r.v_out[0].z + m2 * r.v_out[1].z, m1 * v1 + m2 * v2, 1e-12 * m1 * std::fabs(v1));
}

TEST(ChungOoi, Test8SphereOnLargerFixedSphereKeepsFixedMassInMeff) {
  // Al alloy / nylon pair, mu = 0.4, e = 0.5: a sphere on a fixed sphere twice its radius. The fixed sphere
  // keeps its mass in m* (LIGGGHTS), so the achieved e follows the contact ODE with that m*.
  const Material al{"al_alloy", 2699.0, 7.0e10, 0.30};
  const Material nylon{"nylon", 1000.0, 2.5e9, 0.40};
  const double rs = 0.010, rb = 0.020, v = 0.5, mu = 0.4, e = 0.5;
  for (const double angle_deg : {0.0, 80.0}) {
    const double th = angle_deg * std::numbers::pi / 180.0;
    const double vt = v * std::sin(th), vn = v * std::cos(th);
    SimulationSetup s;
    s.materials = {al, nylon};
    s.pair_contact = {PairContact{e, mu}, PairContact{e, mu}, PairContact{e, mu}};
    s.time_step_s = 5e-9;
    s.particles = {particle(1, 2 * rs, {0, 0, rb + rs + 1e-7}, {vt, 0, -vn}, false, 0),
                   particle(2, 2 * rb, {0, 0, 0}, {}, true, 1)};
    const ImpactResult r = run_impact(s, 400000);
    ASSERT_TRUE(r.separated);
    const double m = sphere_mass(al.density_kg_m3, 2 * rs), mb = sphere_mass(nylon.density_kg_m3, 2 * rb);
    const double m_eff = m * mb / (m + mb), r_eff = rs * rb / (rs + rb), y = y_eff(al, nylon);
    if (angle_deg == 0.0) {
      const double e_ode = ode_restitution(m, m_eff, r_eff, y, e, v);
      const double e_ode_free_mass = ode_restitution(m, m, r_eff, y, e, v);
      const double e_achieved = r.v_out[0].z / v;
      std::printf("[chung-ooi 8] fixed larger sphere: e achieved %.5f, ODE (m* with fixed mass) %.5f, ODE (m* = m) %.5f\n",
                  e_achieved, e_ode, e_ode_free_mass);
      EXPECT_NEAR(e_achieved, e_ode, 2e-3);
      EXPECT_GT(std::fabs(e_achieved - e_ode_free_mass), 5e-3);  // the mass choice is visible
    } else {
      // Gross sliding (v_t / v_n = 5.7 > 3.5 mu (1 + e) = 2.1): the friction impulse is mu int |F_n| dt.
      // With e = 0.5 the damping makes F_n attractive before separation (no force limit, as LIGGGHTS by
      // default) and the Coulomb bound uses |F_n|, so int |F_n| exceeds the normal impulse; the contact ODE
      // gives the ratio.
      // On top of that, LIGGGHTS applies the Coulomb test to the spring force only and adds the tangential
      // damping in the sticking branch; early in the contact (tiny k_t, damping-dominated F_n) that branch
      // is taken while the surfaces slip, and |F_t| exceeds mu |F_n| for a few steps. With e = 0.98 (test 4)
      // both effects vanish; here they are bounded, and the spin still follows the tangential impulse. (On a
      // flat surface the excess is reproduced exactly by the finely integrated contact law: see
      // DampedObliqueImpactFollowsTheContactLaw.)
      const OdeImpact ode = ode_impact(m, m_eff, r_eff, y, e, vn);
      const double jn = r.v_out[0].z + vn;
      const double dvt = vt - r.v_out[0].x;
      const double w_theory = 2.5 * mu * jn / rs;
      std::printf("[chung-ooi 8] 80 deg on larger fixed sphere: dvt / (mu dvn) = %.4f (int|F_n|/int F_n from the "
                  "contact ODE %.4f), w %.4f rad/s, Coulomb theory %.4f, w R / (2.5 dvt) = %.5f\n",
                  dvt / (mu * jn), ode.abs_ratio, r.w_out[0].y, w_theory, r.w_out[0].y * rs / (2.5 * dvt));
      EXPECT_NEAR(r.w_out[0].y * rs / (2.5 * dvt), 1.0, 0.01);
      EXPECT_GT(dvt / (mu * jn), ode.abs_ratio * 0.99);
      EXPECT_LT(dvt / (mu * jn), 1.25);
    }
  }
}

}  // namespace
}  // namespace ssdrag::dem::test

namespace ssdrag::dem::test {
namespace {

// Strong damping (e = 0.5, mu = 0.4, Al alloy on a nylon "plane"): the Coulomb test on |F_n| and on the
// spring force alone (LIGGGHTS) make the tangential impulse exceed mu times the normal impulse; the engine
// follows the contact law integrated finely at every angle.
TEST(ChungOoi, DampedObliqueImpactFollowsTheContactLaw) {
  const Material al{"al_alloy", 2699.0, 7.0e10, 0.30};
  const Material nylon{"nylon", 1000.0, 2.5e9, 0.40};
  const double rs = 0.010, rb = 1.0, speed = 0.5, mu = 0.4, e = 0.5;
  for (const double angle_deg : {10.0, 45.0, 80.0}) {
    const double th = angle_deg * std::numbers::pi / 180.0;
    const double vt = speed * std::sin(th), vn = speed * std::cos(th);
    SimulationSetup s;
    s.materials = {al, nylon};
    s.pair_contact = {PairContact{e, mu}, PairContact{e, mu}, PairContact{e, mu}};
    s.time_step_s = 2e-8;
    s.particles = {particle(1, 2 * rs, {0, 0, rb + rs + 1e-8}, {vt, 0, -vn}, false, 0),
                   particle(2, 2 * rb, {0, 0, 0}, {}, true, 1)};
    const ImpactResult r = run_impact(s, 400000);
    ASSERT_TRUE(r.separated);
    const double m = sphere_mass(al.density_kg_m3, 2 * rs), mb = sphere_mass(nylon.density_kg_m3, 2 * rb);
    const double g = 1.0 / (2 * (2 - al.poisson_ratio) * (1 + al.poisson_ratio) / al.youngs_modulus_Pa +
                            2 * (2 - nylon.poisson_ratio) * (1 + nylon.poisson_ratio) / nylon.youngs_modulus_Pa);
    const OdeOblique ode = ode_oblique(m, m * mb / (m + mb), rs, rs * rb / (rs + rb), y_eff(al, nylon), g, e, mu, vn, vt);
    const double dvn = r.v_out[0].z + vn;
    std::printf("[damped oblique] %4.0f deg: dvt / (mu dvn) = %.4f; v_t,out %.6f (fine %.6f), w %.4f (fine %.4f), "
                "v_n,out %.6f (fine %.6f)\n",
                angle_deg, (vt - r.v_out[0].x) / (mu * dvn), r.v_out[0].x, ode.vt_out, r.w_out[0].y, ode.w_out,
                r.v_out[0].z, ode.vn_out);
    EXPECT_NEAR(r.v_out[0].x, ode.vt_out, 2e-4 * speed);
    EXPECT_NEAR(r.w_out[0].y, ode.w_out, 2e-4 * speed / rs);
    EXPECT_NEAR(r.v_out[0].z, ode.vn_out, 2e-4 * speed);
  }
}

}  // namespace
}  // namespace ssdrag::dem::test
