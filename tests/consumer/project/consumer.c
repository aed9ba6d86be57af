#include <stdio.h>
#include <ssdrag/ssdrag.h>

int main(void) {
  ssdrag_mixture mix = {0};
  ssdrag_model *model = NULL;
  double K = 0.0, omega = 0.0, K_sb = 0.0;
  mix.d_s = 5e-4;
  mix.d_b = 2.5e-3;
  mix.rho_s = mix.rho_b = 2500.0;
  mix.restitution = 0.95;
  mix.friction = 0.15;
  if (ssdrag_model_default(&model) != SSDRAG_OK) return 1;
  if (ssdrag_corrected(model, &mix, 0.16, 0.05, 0.5, 3e-3, &K) != SSDRAG_OK) return 2;
  /* the cell is d_s + d_b wide: Delta* = 1, r = 5 */
  if (ssdrag_omega(model, 1.0, 5.0, 0.16, &omega) != SSDRAG_OK) return 3;
  if (ssdrag_syamlal(&mix, 0.16, 0.05, 0.5, &K_sb) != SSDRAG_OK) return 4;
  ssdrag_model_free(model);
  printf("consumer_c (ssdrag %s): K_cg = %.12g, omega = %.6g\n", ssdrag_version(), K, omega);
  /* K_sb: hand value 18186.4446388702 (tests/closure/test_syamlal.cpp) */
  if (!(K_sb > 18186.44463 && K_sb < 18186.44464)) return 5;
  return omega > 0.0 && K > 0.999999999999 * omega * K_sb && K < 1.000000000001 * omega * K_sb ? 0 : 6;
}
