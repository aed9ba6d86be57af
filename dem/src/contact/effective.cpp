#include "dem/contact/effective.hpp"

#include "dem/contact/damping_restitution.hpp"

namespace ssdrag::dem::contact {

std::vector<PairParameters> make_pair_table(const std::vector<Material>& materials,
                                            const std::vector<PairContact>& pair_contact) {
  const std::size_t n = materials.size();
  std::vector<PairParameters> table(pair_contact.size());
  for (std::size_t a = 0; a < n; ++a) {
    for (std::size_t b = a; b < n; ++b) {
      const std::size_t k = pair_index(a, b, n);
      PairParameters& p = table[k];
      p.youngs_eff_Pa = effective_youngs_modulus(materials[a], materials[b]);
      p.shear_eff_Pa = effective_shear_modulus(materials[a], materials[b]);
      p.beta = DampingRestitution::beta(pair_contact[k].restitution);
      p.friction = pair_contact[k].friction;
    }
  }
  return table;
}

}  // namespace ssdrag::dem::contact
