#pragma once
// corrected_coefficient_n (ssdrag/corrected.hpp) with its per-cell fields, the clamp flags as int, for the C
// API (whose clamped[] is int, like covered[]): the same pass as the C++ call, so the C call needs no buffer.
#include <cstddef>

#include "ssdrag/correction.hpp"
#include "ssdrag/mixture.hpp"

namespace ssdrag::detail {

/// omega and clamped may each be null (not written).
std::size_t corrected_coefficient_n(const CorrectionModel& model, const Mixture& mix, std::size_t n,
                                    const double* alpha_s, const double* alpha_b, const double* slip_m_s,
                                    const double* delta_m, double* K, double* omega, int* clamped);

}  // namespace ssdrag::detail
