#pragma once
/// \file tangential_mindlin.hpp
/// \brief Tangential force: Mindlin spring with history and Coulomb truncation, eq. (4) of Shah & Jalali
/// (2020), with LIGGGHTS `tangential history` semantics (tangential_model_history.h).
#include <cmath>

#include "dem/contact/geometry.hpp"
#include "dem/vec3.hpp"

namespace ssdrag::dem::contact {

struct TangentialMindlin {
  /// History per contact: the spring xi [m], 3 numbers.
  static constexpr int kHistorySize = 3;

  /// \brief k_t = S_t = 8 G* a [N/m] (eq. 4, a = sqrt(R* delta_n)).
  static double stiffness(double shear_eff_Pa, const ContactGeometry& g) {
    return 8.0 * shear_eff_Pa * g.contact_radius_m;
  }

  /// \brief Advances the spring and returns the tangential force on i [N].
  ///
  /// 1. xi += v_t,rel dt (no increment in the set-up evaluation, dt = 0, as LAMMPS/LIGGGHTS);
  /// 2. xi -= (xi . n) n: projection onto the current tangent plane, magnitude not restored;
  /// 3. F_t = -k_t xi; if |F_t| > mu |F_n| it is scaled to mu |F_n| and the spring reset to xi = -F_t / k_t,
  ///    without damping (sliding); otherwise F_t -= gamma_t v_t,rel (sticking).
  /// \param spring_m xi [m], updated in place
  /// \param kt_N_m k_t [N/m], gamma_t_kg_s [kg/s], friction mu_f, normal_force_N F_n [N] (signed),
  ///        dt_s the spring-integration step [s]
  static Vec3 force(Vec3& spring_m, const ContactGeometry& g, double kt_N_m, double gamma_t_kg_s,
                    double friction, double normal_force_N, double dt_s) {
    const Vec3& n = g.normal;
    const Vec3& vt = g.tangential_velocity_m_s;
    spring_m += vt * dt_s;
    spring_m -= dot(spring_m, n) * n;
    Vec3 ft = spring_m * (-kt_N_m);
    const double ft_spring = kt_N_m * norm(spring_m);
    const double ft_max = friction * std::fabs(normal_force_N);  // Coulomb, |F_t| <= mu_f |F_n|
    if (ft_spring > ft_max) {
      if (ft_spring > 0.0) {
        ft *= ft_max / ft_spring;
        spring_m = ft * (-1.0 / kt_N_m);
      } else {
        ft = Vec3{};
      }
    } else {
      ft -= gamma_t_kg_s * vt;  // eq. (4), damping term, only while sticking
    }
    return ft;
  }
};

}  // namespace ssdrag::dem::contact
