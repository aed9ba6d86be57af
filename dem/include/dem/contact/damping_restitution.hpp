#pragma once
/// \file damping_restitution.hpp
/// \brief Viscous damping coefficient from the coefficient of restitution, eq. (5) and the damping terms of
/// eqs. (3)-(4) of Shah & Jalali (2020); LIGGGHTS `model hertz` with restitution input.
#include <cmath>
#include <numbers>

namespace ssdrag::dem::contact {

struct DampingRestitution {
  static constexpr double kSqrtFiveSixths = 0.91287092917527685576;  // sqrt(5/6)

  /// \brief beta = ln e / sqrt(ln^2 e + pi^2), eq. (5); beta < 0 for e < 1, 0 for e = 1.
  /// \param restitution e in (0.05, 1] (checked by the Simulation constructor)
  static double beta(double restitution) {
    const double l = std::log(restitution);
    return l / std::sqrt(l * l + std::numbers::pi * std::numbers::pi);
  }

  /// \brief gamma = -2 sqrt(5/6) beta sqrt(S m*) >= 0 [kg/s] (eqs. 3, 4).
  /// \param beta from beta()
  /// \param stiffness_N_m S_n or S_t [N/m]
  /// \param mass_eff_kg m* of eq. (8) [kg]
  static double coefficient(double beta, double stiffness_N_m, double mass_eff_kg) {
    return -2.0 * kSqrtFiveSixths * beta * std::sqrt(stiffness_N_m * mass_eff_kg);
  }
};

}  // namespace ssdrag::dem::contact
