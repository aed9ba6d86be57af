// Unit tests of the contact sub-models against closed-form values (eqs. 3-9 of Shah & Jalali 2020 and the
// LIGGGHTS `hertz` / `tangential history` semantics in contact-models.md).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "dem/contact/contact_model.hpp"
#include "dem/contact/damping_restitution.hpp"
#include "dem/contact/effective.hpp"
#include "dem/contact/geometry.hpp"
#include "dem/contact/history.hpp"
#include "dem/contact/normal_hertz.hpp"
#include "dem/contact/tangential_mindlin.hpp"

namespace ssdrag::dem::contact {
namespace {

const Material kGlass{"glass", 2500.0, 1.0e9, 0.2};  // Table 1

TEST(EffectiveQuantities, Table1Glass) {
  // eq. (6): Y* = Y / (2 (1 - nu^2)); eq. (9): G* = Y / (4 (2 - nu)(1 + nu)) for identical materials.
  EXPECT_NEAR(effective_youngs_modulus(kGlass, kGlass), 1.0e9 / (2.0 * 0.96), 1e-6);
  EXPECT_NEAR(effective_shear_modulus(kGlass, kGlass), 1.0e9 / (4.0 * 1.8 * 1.2), 1e-6);
  EXPECT_DOUBLE_EQ(effective_radius(2.5e-4, 3.75e-3), 2.5e-4 * 3.75e-3 / 4.0e-3);
  EXPECT_DOUBLE_EQ(effective_mass(2.0, 6.0), 1.5);
  const Material steel{"steel", 7800.0, 2.1e11, 0.3};
  EXPECT_NEAR(effective_youngs_modulus(kGlass, steel), 1.0 / (0.96 / 1.0e9 + 0.91 / 2.1e11), 1e-3);
  EXPECT_NEAR(effective_shear_modulus(kGlass, steel),
              1.0 / (2 * 1.8 * 1.2 / 1.0e9 + 2 * 1.7 * 1.3 / 2.1e11), 1e-3);
}

TEST(DampingRestitution, BetaAndCoefficient) {
  EXPECT_EQ(DampingRestitution::beta(1.0), 0.0);
  const double l = std::log(0.5);
  EXPECT_DOUBLE_EQ(DampingRestitution::beta(0.5), l / std::sqrt(l * l + std::numbers::pi * std::numbers::pi));
  EXPECT_NEAR(DampingRestitution::beta(0.5), -0.215453, 1e-6);
  // gamma = -2 sqrt(5/6) beta sqrt(S m*) >= 0
  const double g = DampingRestitution::coefficient(-0.2, 100.0, 0.01);
  EXPECT_NEAR(g, 2.0 * std::sqrt(5.0 / 6.0) * 0.2 * 1.0, 1e-14);
  EXPECT_EQ(DampingRestitution::coefficient(0.0, 100.0, 0.01), 0.0);
}

ContactGeometry head_on(double overlap, double r_eff, double vn) {
  ContactGeometry g;
  g.normal = {0, 0, 1};
  g.overlap_m = overlap;
  g.radius_eff_m = r_eff;
  g.contact_radius_m = std::sqrt(r_eff * overlap);
  g.lever_i_m = 2 * r_eff - 0.5 * overlap;
  g.lever_j_m = 2 * r_eff - 0.5 * overlap;
  g.normal_velocity_m_s = vn;
  return g;
}

TEST(NormalHertz, ForceIsHertzLaw) {
  const double y = 5.0e8, r = 1.25e-4, d = 2.0e-6;
  const auto res = NormalHertz::evaluate(y, head_on(d, r, 0.0));
  EXPECT_NEAR(res.elastic_force_N, 4.0 / 3.0 * y * std::sqrt(r) * std::pow(d, 1.5), 1e-15);
  EXPECT_NEAR(res.stiffness_N_m, 4.0 / 3.0 * y * std::sqrt(r * d), 1e-9);
  EXPECT_NEAR(res.damping_stiffness_N_m, 2.0 * y * std::sqrt(r * d), 1e-9);
}

TEST(Geometry, OverlapNormalAndContactPointVelocity) {
  SphereState i{{0, 0, 0.9e-3}, {0, 0, -1}, {0, 2.0, 0}, 0.5e-3};
  SphereState j{{0, 0, 0}, {0, 0, 0}, {0, 0, 0}, 0.5e-3};
  ContactGeometry g;
  ASSERT_TRUE(make_geometry(i, j, g));
  EXPECT_NEAR(g.overlap_m, 0.1e-3, 1e-18);
  EXPECT_DOUBLE_EQ(g.normal.z, 1.0);
  EXPECT_DOUBLE_EQ(g.normal_velocity_m_s, -1.0);
  // Contact point of i sits at -(R_i - delta/2) n; w = 2 e_y gives its velocity w x r = 2 (R - d/2) e_x ... sign:
  // e_y x (-e_z) = -e_x, so the contact point moves at -2 (R_i - delta/2) e_x relative to i's centre.
  EXPECT_NEAR(g.tangential_velocity_m_s.x, -2.0 * (0.5e-3 - 0.05e-3), 1e-15);
  EXPECT_NEAR(g.radius_eff_m, 0.25e-3, 1e-18);
  SphereState far{{0, 0, 1.0e-3}, {}, {}, 0.5e-3};
  EXPECT_FALSE(make_geometry(far, j, g));  // touching exactly is not a contact
}

TEST(TangentialMindlin, ProjectionWithoutMagnitudeRestore) {
  ContactGeometry g = head_on(1e-6, 1e-4, 0.0);
  Vec3 spring{3e-7, 0, 4e-7};  // partly out of plane (the normal turned)
  const Vec3 ft = TangentialMindlin::force(spring, g, 1000.0, 0.0, 10.0, 1.0, 0.0);
  EXPECT_EQ(spring.z, 0.0);
  EXPECT_DOUBLE_EQ(spring.x, 3e-7);  // projected, not rescaled to 5e-7
  EXPECT_DOUBLE_EQ(ft.x, -1000.0 * 3e-7);
}

TEST(TangentialMindlin, StickingAddsDampingSlidingResetsSpring) {
  ContactGeometry g = head_on(1e-6, 1e-4, 0.0);
  g.tangential_velocity_m_s = {1.0, 0, 0};
  const double kt = 1.0e5, gt = 2.0, dt = 1e-7;
  // Sticking: |k_t xi| = 1e5 * 1e-7 = 0.01 N < mu |F_n| = 0.5 * 1 N.
  Vec3 s1{};
  const Vec3 f1 = TangentialMindlin::force(s1, g, kt, gt, 0.5, 1.0, dt);
  EXPECT_DOUBLE_EQ(s1.x, 1e-7);
  EXPECT_DOUBLE_EQ(f1.x, -kt * 1e-7 - gt * 1.0);
  // Sliding: spring 1e-5 + 1e-7 -> |k_t xi| = 1.01 N > mu |F_n| = 0.5 N (|F_n| also for a negative F_n).
  Vec3 s2{1e-5, 0, 0};
  const Vec3 f2 = TangentialMindlin::force(s2, g, kt, gt, 0.5, -1.0, dt);
  EXPECT_DOUBLE_EQ(f2.x, -0.5);            // Coulomb limit, no damping
  EXPECT_DOUBLE_EQ(s2.x, 0.5 / kt);        // xi = -F_t / k_t
  // Zero friction: no tangential force at all.
  Vec3 s3{1e-6, 0, 0};
  const Vec3 f3 = TangentialMindlin::force(s3, g, kt, gt, 0.0, 1.0, dt);
  EXPECT_EQ(f3.x, 0.0);
  EXPECT_EQ(s3.x, 0.0);
}

TEST(ContactModel, ComposesNormalDampingTangentialAndTorque) {
  PairParameters p;
  p.youngs_eff_Pa = 5e8;
  p.shear_eff_Pa = 2e8;
  p.beta = DampingRestitution::beta(0.9);
  p.friction = 0.3;
  ContactGeometry g = head_on(1e-6, 1.25e-4, -0.5);
  g.tangential_velocity_m_s = {0.1, 0, 0};
  Vec3 spring{};
  const double m_eff = 1e-7, dt = 1e-7;
  const PairForce f = HertzMindlin::compute(g, m_eff, p, dt, spring);
  const double a = std::sqrt(1.25e-4 * 1e-6);
  const double fn_el = 4.0 / 3.0 * 5e8 * a * 1e-6;
  const double gn = -2 * std::sqrt(5.0 / 6.0) * p.beta * std::sqrt(2 * 5e8 * a * m_eff);
  EXPECT_NEAR(f.normal_force_N, fn_el + gn * 0.5, 1e-12);
  EXPECT_NEAR(f.force_on_i_N.z, f.normal_force_N, 1e-15);
  const double kt = 8 * 2e8 * a;
  const double gt = -2 * std::sqrt(5.0 / 6.0) * p.beta * std::sqrt(kt * m_eff);
  const double ft = -kt * 0.1 * dt - gt * 0.1;
  ASSERT_LT(std::fabs(ft), 0.3 * f.normal_force_N);  // sticking
  EXPECT_NEAR(f.force_on_i_N.x, ft, 1e-15);
  // torque on i = -(R_i - delta/2) n x F_t: n = e_z, F_t along e_x -> n x F_t = ft e_y
  EXPECT_NEAR(f.torque_on_i_N_m.y, -g.lever_i_m * ft, 1e-18);
  EXPECT_NEAR(f.torque_on_j_N_m.y, -g.lever_j_m * ft, 1e-18);
}

TEST(ContactHistory, CarryOverKeepsMatchingKeys) {
  ContactHistory h;
  h.reset(3);
  h.spring()[0] = {1, 0, 0};
  h.spring()[1] = {2, 0, 0};
  h.spring()[2] = {3, 0, 0};
  const std::vector<std::uint64_t> old_keys{pair_key(0, 1), pair_key(0, 5), pair_key(2, 3)};
  const std::vector<std::uint64_t> new_keys{pair_key(0, 2), pair_key(0, 5), pair_key(1, 4), pair_key(2, 3)};
  h.carry_over(old_keys, new_keys);
  ASSERT_EQ(h.spring().size(), 4u);
  EXPECT_EQ(h.spring()[0].x, 0.0);
  EXPECT_EQ(h.spring()[1].x, 2.0);
  EXPECT_EQ(h.spring()[2].x, 0.0);
  EXPECT_EQ(h.spring()[3].x, 3.0);
  EXPECT_EQ(key_first(pair_key(7, 9)), 7u);
  EXPECT_EQ(key_second(pair_key(7, 9)), 9u);
}

}  // namespace
}  // namespace ssdrag::dem::contact
