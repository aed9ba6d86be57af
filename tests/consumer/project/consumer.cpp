#include <cmath>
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
  const double omega = ssdrag::default_model().omega({1.0, 5.0, 0.16});  // cell d_s + d_b wide: Delta* = 1, r = 5
  const double K_sb = ssdrag::syamlal_coefficient(mix, 0.16, 0.05, 0.5);
  std::printf("consumer_cpp: K_cg = %.12g, omega = %.6g\n", K, omega);
  if (!(K_sb > 18186.44463 && K_sb < 18186.44464)) return 1;  // hand value 18186.4446388702
  return omega > 0.0 && std::abs(K - omega * K_sb) < 1e-12 * K ? 0 : 2;
}
