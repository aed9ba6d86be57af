/* Compiled as C99: the C API header is plain C and usable without a C++ compiler in the caller. */
#include <math.h>
#include <stdio.h>

#include "ssdrag/ssdrag.h"

int main(void) {
  ssdrag_mixture mix = {0};
  ssdrag_model *model = NULL;
  double K = -1.0, Kc = -1.0, as[3] = {0.16, 0.0, 0.1}, ab[3] = {0.05, 0.05, 0.1}, slip[3] = {0.5, 0.5, 0.0};
  double delta[3] = {3e-3, 3e-3, 3e-3}, Kn[3], omega = 0.0;
  int status, has = -1, covered = -1, covered_n[3] = {-1, -1, -1};
  size_t n_uncovered = 99, n_nodes = 99;
  mix.d_s = 5e-4;
  mix.d_b = 2.5e-3;
  mix.rho_s = mix.rho_b = 2500.0;
  mix.restitution = 0.95;
  mix.friction = 0.15;
  if (ssdrag_model_default(&model) != SSDRAG_OK) return 1;
  if (ssdrag_syamlal(&mix, 0.16, 0.05, 0.5, &K) != SSDRAG_OK) return 2;
  if (fabs(K - 1.81864446388702176469e4) > 1e-9 * K) return 3; /* hand value, see test_syamlal.cpp */
  /* Delta = d_s + d_b: Delta* = 1, r = 5 */
  if (ssdrag_omega(model, 1.0, 5.0, 0.16, &omega) != SSDRAG_OK || !(omega > 0.0)) return 8;
  if (ssdrag_corrected(model, &mix, 0.16, 0.05, 0.5, 3e-3, &Kc) != SSDRAG_OK) return 4;
  if (fabs(Kc - omega * K) > 1e-14 * Kc) return 4;
  if (ssdrag_corrected_n(model, &mix, 3, as, ab, slip, delta, Kn) != SSDRAG_OK) return 5;
  if (Kn[0] != Kc || Kn[1] != 0.0 || Kn[2] != 0.0) return 6;
  /* coverage: Delta* = 1, r = 5 lies in the default model's box; omega beyond it (Delta* = 50) is not covered */
  if (ssdrag_model_has_coverage(model, &has) != SSDRAG_OK || (has != 0 && has != 1)) return 9;
  if (ssdrag_omega_covered(model, 50.0, 5.0, 0.16, &covered) != SSDRAG_OK || covered != 0) return 10;
  if (ssdrag_covered_n(model, &mix, 3, as, ab, slip, delta, covered_n, &n_uncovered) != SSDRAG_OK) return 11;
  /* cells 1 and 2 have K = 0: covered */
  if (covered_n[1] != 1 || covered_n[2] != 1 || n_uncovered != (size_t)(covered_n[0] == 0)) return 12;
  /* the number of coverage nodes: none exactly when the model has no coverage */
  if (ssdrag_model_coverage(model, 0, &n_nodes, NULL, NULL, NULL, NULL, NULL) != SSDRAG_OK || (n_nodes > 0) != (has == 1))
    return 13;
  status = ssdrag_syamlal(&mix, 0.7, 0.3, 0.5, &K);
  if (status != SSDRAG_ERR_INVALID_ARGUMENT || ssdrag_last_error()[0] == '\0') return 7;
  printf("C API smoke: K = %.17g, error path: %s (%s)\n", Kc, ssdrag_strerror(status), ssdrag_last_error());
  ssdrag_model_free(model);
  return 0;
}
