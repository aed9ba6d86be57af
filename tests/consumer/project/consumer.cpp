#include <cstdio>
#include <ssdrag/ssdrag.hpp>

int main() {
  ssdrag::Mixture mix;
  mix.d_s_m = 5e-4;
  mix.d_b_m = 2.5e-3;
  mix.rho_s_kg_m3 = mix.rho_b_kg_m3 = 2500.0;
  mix.restitution = 0.95;
  mix.friction = 0.15;
  const double K = ssdrag::corrected_coefficient(ssdrag::default_model(), mix, 0.16, 0.05, 0.5, 3e-3);
  std::printf("consumer_cpp: K_cg = %.12g\n", K);
  return K > 18186.44463 && K < 18186.44464 ? 0 : 1;  // hand value 18186.4446388702
}
