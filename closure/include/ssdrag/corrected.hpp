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

/// \brief Per-cell outputs of the batched call besides K, for a solver's diagnostic fields (written with its
/// results, looked at in ParaView: where the correction acts, and where it was clamped). Each pointer may be
/// null (not written); when not null, n entries, undefined on error (as K).
struct CellFields {
  /// The factor applied, K_cg / K_sb: omega at the cell's point clamped into the validity box; 1 where K = 0
  /// (alpha_s, alpha_b or slip 0: nothing is corrected, omega is not used).
  double* omega = nullptr;
  /// 1 where the cell's point was moved into the validity box (the cells the call's return value counts), else 0.
  std::uint8_t* clamped = nullptr;
};

/// \brief corrected_coefficient_n with the per-cell fields asked for: K bit for bit the same as without them.
std::size_t corrected_coefficient_n(const CorrectionModel& model, const Mixture& mix, std::size_t n,
                                    const double* alpha_s, const double* alpha_b, const double* slip_m_s,
                                    const double* delta_m, double* K, const CellFields& fields);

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
