#pragma once
/// \file normal_hertz.hpp
/// \brief Normal elastic force: Hertz, the elastic part of eq. (3) of Shah & Jalali (2020);
/// LIGGGHTS `model hertz` (normal_model_hertz.h).
#include "dem/contact/geometry.hpp"

namespace ssdrag::dem::contact {

struct NormalHertz {
  struct Result {
    double stiffness_N_m = 0.0;        ///< k_n = (4/3) Y* a  [N/m]
    double damping_stiffness_N_m = 0.0;///< S_n = 2 Y* a, the stiffness that enters the damping [N/m]
    double elastic_force_N = 0.0;      ///< k_n delta_n = (4/3) Y* sqrt(R*) delta_n^(3/2) [N], repulsive > 0
  };

  /// \param youngs_eff_Pa Y* of eq. (6) [Pa]
  /// \param g contact geometry (a = sqrt(R* delta_n) [m], delta_n [m])
  static Result evaluate(double youngs_eff_Pa, const ContactGeometry& g) {
    Result r;
    r.stiffness_N_m = (4.0 / 3.0) * youngs_eff_Pa * g.contact_radius_m;
    r.damping_stiffness_N_m = 2.0 * youngs_eff_Pa * g.contact_radius_m;
    r.elastic_force_N = r.stiffness_N_m * g.overlap_m;  // eq. (3), elastic term
    return r;
  }
};

}  // namespace ssdrag::dem::contact
