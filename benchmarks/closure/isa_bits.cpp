// Hash of K over 100003 cells for every built-in form and g0 form (and K_sb, and the per-cell fields): run against libraries built for
// different ISA levels (isa_bits.sh) to check they give the same bits.
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <random>
#include <string>
#include <vector>
#include "ssdrag/ssdrag.hpp"
int main() {
  const std::size_t n = 100003;
  std::vector<double> as(n), ab(n), sl(n), dl(n), K(n);
  std::mt19937_64 g(3); std::uniform_real_distribution<double> u(0, 1);
  for (std::size_t i = 0; i < n; ++i) { as[i] = 0.3 * u(g); ab[i] = 0.2 * u(g); sl[i] = u(g); dl[i] = 3e-4 + 3e-2 * u(g); }
  ssdrag::Mixture m; m.d_s_m = 5e-4; m.d_b_m = 5e-3; m.rho_s_kg_m3 = m.rho_b_kg_m3 = 2500; m.restitution = 0.9; m.friction = 0.1;
  for (const ssdrag::CorrectionForm* fp : ssdrag::correction_forms()) {  // every registered form
    const auto& form = *fp;
    const std::string name(form.name());
    const char* f = name.c_str();
    std::vector<double> th(form.initial_guess().begin(), form.initial_guess().end());
    for (std::size_t k = 0; k < th.size(); ++k) {  // off the initial guess, inside the form's bounds (the
      th[k] += 0.13 * (k + 1);                       // model refuses parameters outside them)
      const double lo = form.lower_bounds()[k], hi = form.upper_bounds()[k];
      if (!(th[k] <= hi)) th[k] = hi - 0.25 * (hi - lo);
    }
    ssdrag::ValidityBox box; box.delta_star = {0.5, 40.0}; box.ratio = {5, 15}; box.alpha_s = {0.001, 0.3};
    ssdrag::CorrectionModel model(form, th, box);
    for (int rdf = 0; rdf < 3; ++rdf) {
      m.rdf = static_cast<ssdrag::RadialDistribution>(rdf);
      ssdrag::corrected_coefficient_n(model, m, n, as.data(), ab.data(), sl.data(), dl.data(), K.data());
      unsigned long long h = 1469598103934665603ULL;
      for (double k : K) { unsigned long long b; std::memcpy(&b, &k, 8); h = (h ^ b) * 1099511628211ULL; }
      printf("%s rdf%d %016llx\n", f, rdf, h);
    }
    // The per-cell fields (omega applied, clamp flags) of the same cells.
    std::vector<double> omega(n);
    std::vector<std::uint8_t> clamped(n);
    ssdrag::corrected_coefficient_n(model, m, n, as.data(), ab.data(), sl.data(), dl.data(), K.data(),
                                    ssdrag::CellFields{omega.data(), clamped.data()});
    unsigned long long h = 1469598103934665603ULL;
    for (std::size_t i = 0; i < n; ++i) {
      unsigned long long b; std::memcpy(&b, &omega[i], 8); h = (h ^ b ^ clamped[i]) * 1099511628211ULL;
    }
    printf("%s fields %016llx\n", f, h);
  }
  ssdrag::syamlal_coefficient_n(m, n, as.data(), ab.data(), sl.data(), K.data());
  unsigned long long h = 1469598103934665603ULL;
  for (double k : K) { unsigned long long b; std::memcpy(&b, &k, 8); h = (h ^ b) * 1099511628211ULL; }
  printf("syamlal %016llx\n", h);
}
