#include "dem/contact/history.hpp"

#include <cassert>

namespace ssdrag::dem::contact {

void ContactHistory::carry_over(std::span<const std::uint64_t> old_keys,
                                std::span<const std::uint64_t> new_keys) {
  assert(old_keys.size() == spring_.size());
  scratch_.assign(new_keys.size(), Vec3{});
  std::size_t a = 0;
  for (std::size_t b = 0; b < new_keys.size(); ++b) {
    while (a < old_keys.size() && old_keys[a] < new_keys[b]) ++a;
    if (a < old_keys.size() && old_keys[a] == new_keys[b]) scratch_[b] = spring_[a];
  }
  spring_.swap(scratch_);
}

}  // namespace ssdrag::dem::contact
