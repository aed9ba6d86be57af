#pragma once
/// \file correction_registry.hpp
/// \brief Name -> correction form. The single place where forms are registered (correction_registry.cpp).
#include <span>
#include <string_view>

#include "ssdrag/correction.hpp"

namespace ssdrag {

/// The form registered as `name`; throws UnknownName listing the valid names.
const CorrectionForm& correction_form(std::string_view name);
/// Every registered form, in registration order.
std::span<const CorrectionForm* const> correction_forms();

}  // namespace ssdrag
