#include "ssdrag/radial_distribution.hpp"

#include <array>
#include <string>

#include "detail/kernels.hpp"
#include "ssdrag/error.hpp"

namespace ssdrag {
namespace {
constexpr std::array<std::string_view, 3> kNames{"lebowitz", "mansoori", "carnahan_starling"};
}  // namespace

std::span<const std::string_view> radial_distribution_names() { return kNames; }

std::string_view name_of(RadialDistribution rdf) { return kNames.at(static_cast<std::size_t>(rdf)); }

RadialDistribution radial_distribution_from_name(std::string_view name) {
  for (std::size_t i = 0; i < kNames.size(); ++i) {
    if (kNames[i] == name) return static_cast<RadialDistribution>(i);
  }
  std::string valid;
  for (const auto n : kNames) valid += (valid.empty() ? "" : ", ") + std::string(n);
  throw UnknownName("unknown radial distribution function '" + std::string(name) + "'; valid names are: " + valid);
}

double g0_unchecked(RadialDistribution rdf, double alpha_s, double alpha_b, double d_s_m, double d_b_m,
                    double max_packing) noexcept {
  const double d_sb = d_s_m * d_b_m / (d_s_m + d_b_m);
  const double inv_s = 1.0 / d_s_m, inv_b = 1.0 / d_b_m;
  switch (rdf) {
    case RadialDistribution::mansoori:
      return detail::g0_kernel<RadialDistribution::mansoori>(alpha_s, alpha_b, inv_s, inv_b, d_sb, max_packing);
    case RadialDistribution::carnahan_starling:
      return detail::g0_kernel<RadialDistribution::carnahan_starling>(alpha_s, alpha_b, inv_s, inv_b, d_sb,
                                                                      max_packing);
    case RadialDistribution::lebowitz:
    default:
      return detail::g0_kernel<RadialDistribution::lebowitz>(alpha_s, alpha_b, inv_s, inv_b, d_sb, max_packing);
  }
}

}  // namespace ssdrag
