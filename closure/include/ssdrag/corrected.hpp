#pragma once
/// \file corrected.hpp
/// \brief The coarse-grid corrected coefficient K_cg = omega(Delta / (d_s + d_b), d_b / d_s, alpha_s) K_sb.
#include <cstddef>
#include <cstdint>

#include "ssdrag/correction.hpp"
#include "ssdrag/mixture.hpp"

namespace ssdrag {

/// \brief K_cg [kg m^-3 s^-1] for one cell.
/// \param delta_m the cell size Delta [m], > 0. Other inputs as syamlal_coefficient().
/// \param clamped optional: set when the point was clamped into the model's validity box.
/// Exactly 0 when alpha_s = 0, alpha_b = 0 or slip = 0 (omega is then not evaluated, nothing is clamped).
/// Errors as corrected_coefficient_n's, but their messages name no cell index.
double corrected_coefficient(const CorrectionModel& model, const Mixture& mix, double alpha_s, double alpha_b,
                             double slip_m_s, double delta_m, bool* clamped = nullptr);

/// \brief Batched K_cg over n cells (structure of arrays). No allocation, thread-safe, vectorised.
/// Validates every cell (InvalidArgument naming the index; OutOfValidity in strict mode). On error K is
/// undefined (cells are validated and evaluated block by block in one pass, so earlier blocks may be written).
/// \return the number of cells whose point was clamped into the validity box.
std::size_t corrected_coefficient_n(const CorrectionModel& model, const Mixture& mix, std::size_t n,
                                    const double* alpha_s, const double* alpha_b, const double* slip_m_s,
                                    const double* delta_m, double* K);

/// \brief Per cell: 1 when K_cg's omega at that cell is covered by the model's data, else 0.
///
/// The cell's point is the one corrected_coefficient_n evaluates, before any clamp: Delta* =
/// delta / (d_s + d_b), r = d_b / d_s, alpha_s. A point outside the validity box is not covered; a model
/// without a coverage covers its whole box. Cells whose K_cg is exactly 0 (alpha_s, alpha_b or slip 0:
/// omega is not used) count as covered. Validates the cells as corrected_coefficient_n does (InvalidArgument
/// naming the index); the validity policy is not applied (strict mode does not throw here).
/// \param covered optional (may be null): n flags (undefined on error).
/// \return the number of cells not covered.
std::size_t uncovered_cells_n(const CorrectionModel& model, const Mixture& mix, std::size_t n, const double* alpha_s,
                              const double* alpha_b, const double* slip_m_s, const double* delta_m,
                              std::uint8_t* covered);

}  // namespace ssdrag
