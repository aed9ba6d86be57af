#pragma once
/// \file detail/built_in_models.hpp
/// \brief The models built into the library, one table: CMake writes it into built_in_model_texts.cpp from
/// SSDRAG_BUILT_IN_MODELS (closure/CMakeLists.txt: a name and a model file per model), and built_in_model(),
/// built_in_model_names(), default_model() and the *_model_text() functions read it. Internal.
#include <span>
#include <string_view>

namespace ssdrag::detail {

struct BuiltInModel {
  std::string_view name;  ///< built_in_model(name)
  std::string_view text;  ///< the model file's text
};

/// In the order of SSDRAG_BUILT_IN_MODELS (the order built_in_model_names() and its messages give).
std::span<const BuiltInModel> built_in_models();

}  // namespace ssdrag::detail
