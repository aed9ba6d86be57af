// The one place correction forms are registered. To add a form: implement it (correction_forms.cpp) and
// append its factory here; calibration and model files pick it up by name.
#include "ssdrag/correction_registry.hpp"

#include <memory>
#include <string>
#include <vector>

#include "ssdrag/correction_forms.hpp"
#include "ssdrag/error.hpp"

namespace ssdrag {
namespace {

struct Registry {
  std::vector<std::unique_ptr<CorrectionForm>> owned;
  std::vector<const CorrectionForm*> forms;
  Registry() {
    for (auto make : {forms::make_constant, forms::make_exp_plateau, forms::make_power_plateau, forms::make_filtered,
                      forms::make_exp_blend, forms::make_exp_blend_coupled}) {
      owned.push_back(make());
      forms.push_back(owned.back().get());
    }
  }
};

const Registry& registry() {
  static const Registry r;  // thread-safe initialisation
  return r;
}

}  // namespace

std::span<const CorrectionForm* const> correction_forms() { return registry().forms; }

const CorrectionForm& correction_form(std::string_view name) {
  for (const CorrectionForm* f : registry().forms) {
    if (f->name() == name) return *f;
  }
  std::string valid;
  for (const CorrectionForm* f : registry().forms) valid += (valid.empty() ? "" : ", ") + std::string(f->name());
  throw UnknownName("unknown correction form '" + std::string(name) + "'; valid forms are: " + valid);
}

}  // namespace ssdrag
