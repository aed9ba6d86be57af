#pragma once
// uncovered_cells_n (ssdrag/corrected.hpp) with int flags, for the C API (whose covered[] is int): the same
// loop, instantiated for both flag types in coverage.cpp, so the C call needs no buffer or second pass.
#include <cstddef>

#include "ssdrag/correction.hpp"
#include "ssdrag/mixture.hpp"

namespace ssdrag::detail {

std::size_t uncovered_cells_n(const CorrectionModel& model, const Mixture& mix, std::size_t n, const double* alpha_s,
                              const double* alpha_b, const double* slip_m_s, const double* delta_m, int* covered);

}  // namespace ssdrag::detail
