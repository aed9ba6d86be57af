#pragma once
/// \file contact_model.hpp
/// \brief A contact model composed at compile time from a normal, a damping and a tangential model; the
/// composition fixes the order (normal first, because friction needs |F_n|).
#include "dem/contact/damping_restitution.hpp"
#include "dem/contact/effective.hpp"
#include "dem/contact/geometry.hpp"
#include "dem/contact/normal_hertz.hpp"
#include "dem/contact/tangential_mindlin.hpp"
#include "dem/vec3.hpp"

namespace ssdrag::dem::contact {

/// Result of one pair evaluation.
struct PairForce {
  Vec3 force_on_i_N{};    ///< F_n n + F_t; the force on j is its negative
  Vec3 torque_on_i_N_m{}; ///< -(R_i - delta/2) n x F_t (= (R_i - delta/2)(-n) x F_t, n from j to i)
  Vec3 torque_on_j_N_m{}; ///< -(R_j - delta/2) n x F_t
  double normal_force_N = 0.0;  ///< F_n, signed (repulsive > 0; may be slightly negative at separation)
};

template <class Normal, class Damping, class Tangential>
class ContactModel {
 public:
  static constexpr int kHistorySize = Tangential::kHistorySize;

  /// \brief Force and torques of one touching pair.
  /// \param g geometry of the touching pair, \param mass_eff_kg m* [kg], \param p pair parameters,
  /// \param dt_s spring increment step [s] (0 in the set-up evaluation), \param history the pair's spring
  static PairForce compute(const ContactGeometry& g, double mass_eff_kg, const PairParameters& p,
                           double dt_s, Vec3& history) {
    const auto normal = Normal::evaluate(p.youngs_eff_Pa, g);
    const double gamma_n = Damping::coefficient(p.beta, normal.damping_stiffness_N_m, mass_eff_kg);
    // eq. (3): F_n = k_n delta_n - gamma_n v_n (v_n < 0 approaching: the damping opposes approach).
    // No force limit: a net attractive F_n near separation is kept (LIGGGHTS default, limitForce off).
    const double fn = normal.elastic_force_N - gamma_n * g.normal_velocity_m_s;

    const double kt = Tangential::stiffness(p.shear_eff_Pa, g);
    const double gamma_t = Damping::coefficient(p.beta, kt, mass_eff_kg);  // S_t = k_t
    const Vec3 ft = Tangential::force(history, g, kt, gamma_t, p.friction, fn, dt_s);

    PairForce out;
    out.normal_force_N = fn;
    out.force_on_i_N = fn * g.normal + ft;
    const Vec3 nxf = cross(g.normal, ft);
    out.torque_on_i_N_m = nxf * (-g.lever_i_m);
    out.torque_on_j_N_m = nxf * (-g.lever_j_m);
    return out;
  }
};

/// LIGGGHTS `model hertz tangential history` (Shah & Jalali 2020, eqs. 3-9).
using HertzMindlin = ContactModel<NormalHertz, DampingRestitution, TangentialMindlin>;

}  // namespace ssdrag::dem::contact
