#pragma once
/// \file effective.hpp
/// \brief Effective (pair) material quantities, eqs. (6)-(9) of Shah & Jalali (2020), and the immutable
/// per-material-pair parameter block used by the contact loop.
#include <vector>

#include "dem/setup.hpp"

namespace ssdrag::dem::contact {

/// \brief 1/Y* = (1 - nu_a^2)/Y_a + (1 - nu_b^2)/Y_b, eq. (6) [Pa].
inline double effective_youngs_modulus(const Material& a, const Material& b) {
  return 1.0 / ((1.0 - a.poisson_ratio * a.poisson_ratio) / a.youngs_modulus_Pa +
                (1.0 - b.poisson_ratio * b.poisson_ratio) / b.youngs_modulus_Pa);
}

/// \brief 1/G* = 2(2 - nu_a)(1 + nu_a)/Y_a + 2(2 - nu_b)(1 + nu_b)/Y_b, eq. (9) [Pa].
inline double effective_shear_modulus(const Material& a, const Material& b) {
  return 1.0 / (2.0 * (2.0 - a.poisson_ratio) * (1.0 + a.poisson_ratio) / a.youngs_modulus_Pa +
                2.0 * (2.0 - b.poisson_ratio) * (1.0 + b.poisson_ratio) / b.youngs_modulus_Pa);
}

/// \brief 1/R* = 1/R_a + 1/R_b, eq. (7) [m].
inline double effective_radius(double r_a_m, double r_b_m) { return r_a_m * r_b_m / (r_a_m + r_b_m); }

/// \brief 1/m* = 1/m_a + 1/m_b, eq. (8) [kg]. A fixed particle enters with its real mass (LIGGGHTS).
inline double effective_mass(double m_a_kg, double m_b_kg) { return m_a_kg * m_b_kg / (m_a_kg + m_b_kg); }

/// Immutable parameters of one material pair (MercuryDPM's "species"): what the force models read.
struct PairParameters {
  double youngs_eff_Pa = 0.0;  ///< Y*, eq. (6)
  double shear_eff_Pa = 0.0;   ///< G*, eq. (9)
  double beta = 0.0;           ///< eq. (5), from the pair's restitution coefficient
  double friction = 0.0;       ///< mu_f
};

/// \brief The parameter table indexed by pair_index(a, b, n) (setup.hpp). Assumes a validated setup.
std::vector<PairParameters> make_pair_table(const std::vector<Material>& materials,
                                            const std::vector<PairContact>& pair_contact);

}  // namespace ssdrag::dem::contact
