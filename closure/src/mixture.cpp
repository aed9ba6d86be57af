#include "ssdrag/mixture.hpp"

#include <cmath>
#include <sstream>
#include <string>

#include "ssdrag/error.hpp"

namespace ssdrag {
namespace {

[[noreturn]] void reject(const char* field, double value, const char* range) {
  std::ostringstream msg;
  msg.precision(15);
  msg << "mixture: " << field << " = " << value << " is out of range; allowed: " << range;
  throw InvalidArgument(msg.str());
}

}  // namespace

void validate(const Mixture& mix) {
  // The negated comparisons also reject NaN.
  if (!(mix.d_s_m > 0.0) || !std::isfinite(mix.d_s_m)) reject("d_s [m]", mix.d_s_m, "finite, > 0");
  if (!(mix.d_b_m > 0.0) || !std::isfinite(mix.d_b_m)) reject("d_b [m]", mix.d_b_m, "finite, > 0");
  if (!(mix.rho_s_kg_m3 > 0.0) || !std::isfinite(mix.rho_s_kg_m3))
    reject("rho_s [kg/m^3]", mix.rho_s_kg_m3, "finite, > 0");
  if (!(mix.rho_b_kg_m3 > 0.0) || !std::isfinite(mix.rho_b_kg_m3))
    reject("rho_b [kg/m^3]", mix.rho_b_kg_m3, "finite, > 0");
  if (!(mix.restitution >= 0.0 && mix.restitution <= 1.0)) reject("restitution e", mix.restitution, "[0, 1]");
  if (!(mix.friction >= 0.0) || !std::isfinite(mix.friction)) reject("friction mu_f", mix.friction, "finite, >= 0");
  if (!(mix.max_packing > 0.0 && mix.max_packing < 1.0)) reject("max_packing", mix.max_packing, "(0, 1)");
  const int rdf = static_cast<int>(mix.rdf);
  if (rdf < 0 || rdf > static_cast<int>(RadialDistribution::carnahan_starling)) {
    throw InvalidArgument("mixture: rdf = " + std::to_string(rdf) +
                          " is not a radial distribution function; allowed: 0 (lebowitz), 1 (mansoori), "
                          "2 (carnahan_starling)");
  }
}

}  // namespace ssdrag
