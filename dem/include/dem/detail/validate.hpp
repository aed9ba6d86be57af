#pragma once
/// \file validate.hpp
/// \brief Setup validation (internal): throws ssdrag::InvalidArgument naming the field, value and range.
#include "dem/setup.hpp"

namespace ssdrag::dem::detail {

/// \brief Checks every field the engine relies on; throws ssdrag::InvalidArgument on the first violation.
void validate_setup(const SimulationSetup& setup);

}  // namespace ssdrag::dem::detail
