#pragma once
/// \file corrected.hpp
/// \brief The coarse-grid corrected coefficient K_cg = omega(Delta / (d_s + d_b), d_b / d_s, alpha_s) K_sb.
#include <cstddef>

#include "ssdrag/correction.hpp"
#include "ssdrag/mixture.hpp"

namespace ssdrag {

/// \brief K_cg [kg m^-3 s^-1] for one cell.
/// \param delta_m the cell size Delta [m], > 0. Other inputs as syamlal_coefficient().
/// \param clamped optional: set when the point was clamped into the model's validity box.
/// Exactly 0 when alpha_s = 0, alpha_b = 0 or slip = 0 (omega is then not evaluated, nothing is clamped).
double corrected_coefficient(const CorrectionModel& model, const Mixture& mix, double alpha_s, double alpha_b,
                             double slip_m_s, double delta_m, bool* clamped = nullptr);

/// \brief Batched K_cg over n cells (structure of arrays). No allocation, thread-safe, vectorised.
/// Validates every cell (InvalidArgument naming the index; OutOfValidity in strict mode). On error K is
/// undefined (cells are validated and evaluated block by block in one pass, so earlier blocks may be written).
/// \return the number of cells whose point was clamped into the validity box.
std::size_t corrected_coefficient_n(const CorrectionModel& model, const Mixture& mix, std::size_t n,
                                    const double* alpha_s, const double* alpha_b, const double* slip_m_s,
                                    const double* delta_m, double* K);

}  // namespace ssdrag
