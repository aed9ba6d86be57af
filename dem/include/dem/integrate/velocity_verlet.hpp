#pragma once
/// \file velocity_verlet.hpp
/// \brief Velocity Verlet for spheres (LAMMPS/LIGGGHTS `fix nve/sphere`): half kick of v and w, drift of x,
/// force evaluation (outside), half kick. A sphere's orientation does not enter the contact forces, so
/// the rotational update is the half-kick pair on w with torque / (2/5 m R^2), consistent with the
/// translational one. Fixed particles are skipped (their v and w stay exactly zero).
#include "dem/particles.hpp"
#include "dem/vec3.hpp"

namespace ssdrag::dem::integrate {

/// \brief v += h (F/m + g), w += h T/I for free particles.
/// \param half_dt_s h = dt/2 [s], \param body_acceleration_m_s2 g [m/s^2]
void half_kick(Particles& p, double half_dt_s, const Vec3& body_acceleration_m_s2, int threads);

/// \brief x += dt v for free particles.
void drift(Particles& p, double dt_s, int threads);

}  // namespace ssdrag::dem::integrate
