#include "dem/neighbor/cell_list.hpp"

#include <cassert>

namespace ssdrag::dem::neighbor {

void CellList::build(std::span<const double> x, std::span<const double> y, std::span<const double> z,
                     std::span<const std::uint32_t> members, double cell_size_m) {
  assert(cell_size_m > 0.0);
  h_ = cell_size_m;
  inv_h_ = 1.0 / cell_size_m;
  std::size_t table = 64;
  while (table < 2 * members.size()) table *= 2;
  mask_ = table - 1;
  start_.assign(table + 1, 0);
  bucket_of_.resize(members.size());
  for (std::size_t k = 0; k < members.size(); ++k) {
    const std::uint32_t m = members[k];
    const std::uint32_t b = bucket(cell_coord(x[m]), cell_coord(y[m]), cell_coord(z[m]));
    bucket_of_[k] = b;
    ++start_[b + 1];
  }
  for (std::size_t b = 0; b < table; ++b) start_[b + 1] += start_[b];
  members_.resize(members.size());
  std::vector<std::uint32_t>& fill = bucket_of_;  // reuse: after this loop bucket_of_ is scratch
  // Stable counting sort: members of a bucket keep their order.
  std::vector<std::uint32_t> cursor(start_.begin(), start_.end() - 1);
  for (std::size_t k = 0; k < members.size(); ++k) members_[cursor[fill[k]]++] = members[k];
}

}  // namespace ssdrag::dem::neighbor
