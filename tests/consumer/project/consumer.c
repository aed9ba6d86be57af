#include <stdio.h>
#include <ssdrag/ssdrag.h>

int main(void) {
  ssdrag_mixture mix = {0};
  ssdrag_model *model = NULL;
  double K = 0.0;
  mix.d_s = 5e-4;
  mix.d_b = 2.5e-3;
  mix.rho_s = mix.rho_b = 2500.0;
  mix.restitution = 0.95;
  mix.friction = 0.15;
  if (ssdrag_model_default(&model) != SSDRAG_OK) return 1;
  if (ssdrag_corrected(model, &mix, 0.16, 0.05, 0.5, 3e-3, &K) != SSDRAG_OK) return 2;
  ssdrag_model_free(model);
  printf("consumer_c (ssdrag %s): K_cg = %.12g\n", ssdrag_version(), K);
  return K > 18186.44463 && K < 18186.44464 ? 0 : 3;
}
