// Error paths of the setup validation: each throws ssdrag::InvalidArgument naming the field and the range.
#include <gtest/gtest.h>

#include <functional>
#include <string>

#include "../engine/test_support.hpp"
#include "ssdrag/error.hpp"

namespace ssdrag::dem::test {
namespace {

SimulationSetup valid() {
  SimulationSetup s = one_material(glass_table1(), 0.95, 0.15, 2.5e-7);
  s.particles = {particle(1, 5e-4, {0, 0, 1e-3}, {0, 0, -0.5}), particle(2, 2.5e-3, {0, 0, -1e-3}, {}, true)};
  return s;
}

void expect_message(const std::function<void(SimulationSetup&)>& mutate, const std::string& part1,
                    const std::string& part2) {
  SimulationSetup s = valid();
  mutate(s);
  try {
    Simulation sim(s);
    ADD_FAILURE() << "no exception; expected one naming " << part1;
  } catch (const InvalidArgument& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(part1), std::string::npos) << msg;
    EXPECT_NE(msg.find(part2), std::string::npos) << msg;
  }
}

TEST(SetupValidation, ValidSetupConstructs) { EXPECT_NO_THROW(Simulation sim(valid())); }

TEST(SetupValidation, ParticleFields) {
  expect_message([](SimulationSetup& s) { s.particles[1].diameter_m = -1e-3; }, "particles[1].diameter_m = -0.001",
                 "must be > 0");
  expect_message([](SimulationSetup& s) { s.particles[0].diameter_m = 0.0; }, "particles[0].diameter_m", "> 0");
  expect_message([](SimulationSetup& s) { s.particles[0].material = 3; }, "particles[0].material = 3",
                 "< materials.size() = 1");
  expect_message([](SimulationSetup& s) { s.particles[1].id = 1; }, "particles[1].id = 1", "duplicates particles[0].id");
  expect_message([](SimulationSetup& s) { s.particles[0].position_m.y = std::nan(""); },
                 "particles[0].position_m.y", "finite");
  expect_message([](SimulationSetup& s) { s.particles[1].velocity_m_s = {0, 0, 1}; }, "particles[1].velocity_m_s",
                 "fixed particle");
}

TEST(SetupValidation, MaterialFields) {
  expect_message([](SimulationSetup& s) { s.materials[0].poisson_ratio = 0.6; }, "poisson_ratio = 0.6",
                 "[0, 0.5]");
  expect_message([](SimulationSetup& s) { s.materials[0].poisson_ratio = -0.1; }, "poisson_ratio", "[0, 0.5]");
  expect_message([](SimulationSetup& s) { s.materials[0].density_kg_m3 = 0.0; }, "materials[0] (glass).density_kg_m3",
                 "> 0");
  expect_message([](SimulationSetup& s) { s.materials[0].youngs_modulus_Pa = -1.0; }, "youngs_modulus_Pa = -1",
                 "> 0");
  expect_message([](SimulationSetup& s) { s.materials.clear(); }, "materials.size()", ">= 1");
}

TEST(SetupValidation, ContactAndRunFields) {
  expect_message([](SimulationSetup& s) { s.pair_contact[0].restitution = 0.05; }, "pair_contact[0].restitution = 0.05",
                 "(0.05, 1]");
  expect_message([](SimulationSetup& s) { s.pair_contact[0].restitution = 1.01; }, "restitution = 1.01", "(0.05, 1]");
  expect_message([](SimulationSetup& s) { s.pair_contact[0].friction = -0.1; }, "pair_contact[0].friction", ">= 0");
  expect_message([](SimulationSetup& s) { s.pair_contact.push_back({}); }, "pair_contact.size() = 2", "= 1");
  expect_message([](SimulationSetup& s) {
    s.materials.push_back(glass_table1());
  }, "pair_contact.size() = 1", "= 3");
  expect_message([](SimulationSetup& s) { s.time_step_s = 0.0; }, "time_step_s = 0", "must be > 0");
  expect_message([](SimulationSetup& s) { s.time_step_s = -2.5e-7; }, "time_step_s", "> 0");
  expect_message([](SimulationSetup& s) { s.threads = 0; }, "threads = 0", ">= 1");
  expect_message([](SimulationSetup& s) { s.bounds.lo.z = 1.0; s.bounds.hi.z = 0.0; }, "bounds.lo.z = 1",
                 "< bounds.hi.z = 0");
  expect_message([](SimulationSetup& s) { s.body_acceleration_m_s2.x = INFINITY; }, "body_acceleration_m_s2.x",
                 "finite");
}

TEST(SetupValidation, ResumeStateChecksAndHelpers) {
  const SimulationSetup s = valid();
  Simulation sim(s);
  EngineState st = sim.state();
  st.force_N.pop_back();
  EXPECT_THROW(Simulation(s, st), InvalidArgument);
  st = sim.state();
  st.history.push_back({1, 99, {}});
  EXPECT_THROW(Simulation(s, st), InvalidArgument);
  EXPECT_THROW((void)sim.fixed_force_N(1), InvalidArgument);
  EXPECT_THROW((void)sim.fixed_contacts(5), InvalidArgument);
  EXPECT_THROW((void)Simulation::hertz_contact_time_s(s.materials[0], 5e-4, s.materials[0], 5e-4, 0.0), InvalidArgument);
}

TEST(HertzContactTime, MatchesJohnsonForTable1SmallOnBig) {
  // d_s = 0.5 mm on d_b = 2.5 mm at 0.5 m/s: t_c = 2.868 (m*^2 / (R* Y*^2 v))^(1/5).
  const Material g = glass_table1();
  const double ms = sphere_mass(2500.0, 5e-4), mb = sphere_mass(2500.0, 2.5e-3);
  const double m_eff = ms * mb / (ms + mb), r_eff = 2.5e-4 * 1.25e-3 / 1.5e-3, y = 1e9 / 1.92;
  const double tc = 2.868 * std::pow(m_eff * m_eff / (r_eff * y * y * 0.5), 0.2);
  EXPECT_NEAR(Simulation::hertz_contact_time_s(g, 5e-4, g, 2.5e-3, 0.5), tc, 1e-12 * tc);
  EXPECT_GT(tc / 2.5e-7, 30.0);  // the paper's dt resolves such a contact with > 30 steps
}

}  // namespace
}  // namespace ssdrag::dem::test
