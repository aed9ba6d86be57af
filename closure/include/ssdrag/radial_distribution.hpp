#pragma once
/// \file radial_distribution.hpp
/// \brief Radial distribution function at contact g0 for the small-big pair of a binary solids mixture.
///
/// Notation: alpha_s, alpha_b the small and big solids volume fractions, S = alpha_s + alpha_b,
/// alpha_g = 1 - S the void fraction, xi = alpha_s / d_s + alpha_b / d_b [1/m] (= (pi/6) sum n_k d_k^2),
/// d_sb = d_s d_b / (d_s + d_b) [m].
///
/// - lebowitz (the paper's, below its eq. 10; MFiX LEBOWITZ):
///     g0 = 1 / alpha_g + 3 d_sb xi / alpha_g^2
/// - mansoori (Mansoori-Carnahan-Starling-Leland; MFiX MANSOORI):
///     g0 = 1 / alpha_g + 3 d_sb xi / alpha_g^2 + 2 d_sb^2 xi^2 / alpha_g^3
/// - carnahan_starling (the monodisperse Carnahan-Starling form on the total solids fraction; MFiX's
///   CARNAHAN_STARLING for one phase, here applied to S; it ignores the size difference):
///     g0 = (1 - S / 2) / (1 - S)^3
///
/// Packing policy (alpha_g -> 0): every form is singular at S = 1. Inside g0 the solids fractions are
/// scaled by min(1, S_max / S), S_max = the mixture's max_packing (MFiX's 1 - ep_star plays this role), so
/// g0 is continuous in S and held at its value on S = S_max above it. Callers can detect the cap with
/// packing_capped(). S >= 1 is an error in every form.
///
/// References: Lebowitz, Phys. Rev. 133 (1964) A895; Mansoori et al., J. Chem. Phys. 54 (1971) 1523;
/// Carnahan & Starling, J. Chem. Phys. 51 (1969) 635; MFiX model/rdf_mod.f.
#include <span>
#include <string>
#include <string_view>

namespace ssdrag {

/// g0 forms. The numeric values are those of the C API's SSDRAG_RDF_* constants.
enum class RadialDistribution : int {
  lebowitz = 0,
  mansoori = 1,
  carnahan_starling = 2,
};

/// The form registered as `name` ("lebowitz", "mansoori", "carnahan_starling"); UnknownName lists them.
RadialDistribution radial_distribution_from_name(std::string_view name);
/// The registered name of a form.
std::string_view name_of(RadialDistribution rdf);
/// All registered names, in enum order.
std::span<const std::string_view> radial_distribution_names();

/// \brief g0 at contact for the s-b pair [-].
/// \param rdf form; \param alpha_s, alpha_b solids fractions [-], >= 0, alpha_s + alpha_b < 1;
/// \param d_s_m, d_b_m diameters [m], > 0; \param max_packing S_max in (0, 1) (packing policy above).
/// Inputs are not validated here (hot path); use the Syamlal functions or validate first.
double g0_unchecked(RadialDistribution rdf, double alpha_s, double alpha_b, double d_s_m, double d_b_m,
                    double max_packing) noexcept;

/// True when alpha_s + alpha_b exceeds max_packing, so g0 was held at the packing limit.
inline bool packing_capped(double alpha_s, double alpha_b, double max_packing) noexcept {
  return alpha_s + alpha_b > max_packing;
}

}  // namespace ssdrag
