#pragma once
/// \file syamlal.hpp
/// \brief Syamlal's solid-solid momentum exchange coefficient K_sb (Shah & Jalali 2020, eq. 10).
///
///   K_sb = 3 (1 + e) (pi/2 + mu_f pi^2/8) alpha_s alpha_b rho_s rho_b (d_s + d_b)^2 g0 |u_b - u_s|
///          / (2 pi (rho_s d_s^3 + rho_b d_b^3))                                        [kg m^-3 s^-1]
///
/// The force on the small phase per unit volume is F_sb = K_sb (u_b - u_s) [N/m^3]; the big phase gets
/// -F_sb. This is MFiX's F_SS (model/drag_ss.f) with ROP_S = alpha rho.
///
/// Reference: M. Syamlal, DOE/MC/21353-2373 (1987); S. Shah, P. Jalali, Powder Technol. 363 (2020) 584.
#include <cstddef>

#include "ssdrag/mixture.hpp"

namespace ssdrag {

/// \brief The mixture-only prefactor C of K_sb = C alpha_s alpha_b g0 |slip| [kg m^-3 / (m/s)].
/// C = 3 (1 + e)(pi/2 + mu_f pi^2/8) rho_s rho_b (d_s + d_b)^2 / (2 pi (rho_s d_s^3 + rho_b d_b^3)).
double syamlal_prefactor(const Mixture& mix);

/// \brief g0 of the mixture's form, with validation: InvalidArgument on NaN or negative fractions or
/// alpha_s + alpha_b >= 1, or an invalid mixture.
double g0(const Mixture& mix, double alpha_s, double alpha_b);

/// \brief Syamlal's K_sb [kg m^-3 s^-1] (eq. 10).
/// \param alpha_s, alpha_b solids fractions [-], >= 0 with alpha_s + alpha_b < 1
/// \param slip_m_s |u_b - u_s| [m/s], >= 0
/// \return K >= 0; exactly 0 when alpha_s = 0, alpha_b = 0 or slip = 0.
/// Throws InvalidArgument on NaN, negative or impossible inputs (the message names the input).
double syamlal_coefficient(const Mixture& mix, double alpha_s, double alpha_b, double slip_m_s);

/// \brief Batched K_sb over n cells (structure of arrays); no allocation, thread-safe.
/// Validates every cell; on a bad cell throws InvalidArgument naming its index. K is then undefined (cells are
/// validated and evaluated block by block, in one pass over memory, so earlier blocks may be written).
void syamlal_coefficient_n(const Mixture& mix, std::size_t n, const double* alpha_s, const double* alpha_b,
                           const double* slip_m_s, double* K);

/// Throws InvalidArgument naming the input, its value, the allowed range and the cell ("cell <index>: ...")
/// if the cell's inputs are NaN, negative or impossible.
void validate_cell(double alpha_s, double alpha_b, double slip_m_s, std::size_t index);
/// The same for the inputs of a single-point call (the scalar functions): the message names no cell.
void validate_cell(double alpha_s, double alpha_b, double slip_m_s);

}  // namespace ssdrag
