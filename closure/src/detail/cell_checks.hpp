#pragma once
// The checks of a call over cells that the batched entry points share (corrected_coefficient_n,
// uncovered_cells_n), so their messages are the same. Defined in corrected.cpp.
#include <cstddef>
#include <optional>

#include "ssdrag/mixture.hpp"

namespace ssdrag::detail {

/// Throws InvalidArgument "cell <index>: delta = ... m is out of range; allowed: finite, > 0" (without the
/// cell for a single-point call: `index` empty).
[[noreturn]] void reject_delta(double delta_m, std::optional<std::size_t> index);

/// r = d_b / d_s of a validated mixture; InvalidArgument when it is below 1 (phase b must be the bigger one).
double correction_ratio(const Mixture& mix);

}  // namespace ssdrag::detail
