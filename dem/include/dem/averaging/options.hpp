#pragma once
/// \file options.hpp
/// \brief What the averaging of Shah & Jalali (2020), section 3, needs to know: control-volume edges, time
/// windows, sampling interval, the force normalisation, the quasi-steady rule, and the mixture fed to
/// Syamlal's eq. (10). Every case key is documented in docs/averaging.md.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "dem/vec3.hpp"
#include "ssdrag/mixture.hpp"

namespace ssdrag::dem {
struct CaseSpec;
}

namespace ssdrag::dem::averaging {

/// How the window-mean contact force on the big particle becomes a momentum transfer rate [N m^-3].
enum class ForceNormalization {
  /// <F_DEM> = (sum over steps of the net big-small force) / (V N_t): a force per unit volume, the quantity
  /// eq. (10) predicts. The default.
  volume,
  /// Eq. (11) as printed: also divided by the number of contacts, read as the window-mean contact count
  /// <N_bs> (a force per contact per unit volume). Offered to show the difference; see docs/averaging.md.
  contacts,
};

/// Parses "volume" / "contacts"; InvalidArgument listing the valid names otherwise.
[[nodiscard]] ForceNormalization parse_normalization(const std::string& name);
[[nodiscard]] const char* to_string(ForceNormalization n);

/// The `[averaging]` keys of a case file (defaults are the documented ones).
struct Options {
  double window_s = 2.5e-3;            ///< `window`: D_t [s], >= one time step, rounded to whole steps (paper: 2.5 ms)
  std::vector<double> edges{1.0};      ///< `edges`: CV edges in units of d_s + d_b, > 0, strictly increasing
  std::uint64_t sample_every = 100;    ///< `sample_every`: steps between CV samples, 1 .. window_steps() (the force is summed every step)
  ForceNormalization normalization = ForceNormalization::volume;  ///< `normalization`
  /// `steady_tolerance`: a window is a steady candidate when alpha_s of the largest CV is within this
  /// fraction of its plateau value (median of the windows above half its maximum).
  double steady_tolerance = 0.1;
  std::uint64_t steady_trim = 1;       ///< `steady_trim`: windows dropped at each end of the longest candidate run
  std::uint64_t block_min = 4;         ///< `block_min`: fewest blocks a block-averaging level may have (>= 2)
};

/// Throws InvalidArgument naming the option, the value and the allowed range.
void validate(const Options& o);

/// Everything the averaging needs for one run.
struct Config {
  Options options;
  ssdrag::Mixture mixture;       ///< d_s, d_b, rho_s, rho_b, e and mu_f of the small-big pair
  Vec3 centre_m{};               ///< centre of every CV: the big particle's centre
  double time_step_s = 0.0;      ///< dt > 0
  std::uint64_t total_steps = 0; ///< steps of the run; windows = floor(total_steps / window_steps)

  /// CV edges [m]: options.edges x (d_s + d_b).
  [[nodiscard]] std::vector<double> edges_m() const;
  /// N_t = round(window / dt), >= 1.
  [[nodiscard]] std::uint64_t window_steps() const;
  /// Number of complete windows.
  [[nodiscard]] std::uint64_t window_count() const { return total_steps / window_steps(); }
  /// The run's length [s]: total_steps x dt.
  [[nodiscard]] double run_s() const { return static_cast<double>(total_steps) * time_step_s; }
};

/// Throws InvalidArgument if the options or the mixture are invalid, dt <= 0, or the smallest CV does not
/// contain the big particle.
void validate(const Config& c);

/// \brief The refusal of a window longer than the run (c.window_count() == 0), in one wording for a case
/// file's `averaging.window` and `ssdrag-dem average --window`:
/// "<value> = W s (N steps) is longer than the run<run> (M steps = T s): no window would be complete;
/// choose <change> in (0, T] s".
/// \param value   what holds the window ("averaging.window", "--window")
/// \param run     the run, after "the run" ("" for the case's own run, " in r.h5" for a run file)
/// \param change  what the user should change; the caller puts FILE:LINE or "averaging: " in front
[[nodiscard]] std::string window_longer_than_run(const Config& c, const std::string& value, const std::string& run,
                                                 const std::string& change);

/// \brief The refusal of CV samples further apart than one window (c.options.sample_every > c.window_steps()),
/// in one wording for a case file and `ssdrag-dem average`: "<every> = K steps is larger than one window
/// (<window> = W s = N steps): windows would hold no CV sample (omega NaN); <allowed>".
/// \param allowed  what may be given instead; empty: "allowed range [1, N] steps" (a recomputation from stored
///                 samples adds that they can only be thinned)
[[nodiscard]] std::string sample_every_longer_than_window(const Config& c, const std::string& every,
                                                          const std::string& window, const std::string& allowed = "");

/// \brief The refusal of a smallest CV edge that does not contain the big particle (c.edges_m().front() < d_b),
/// in one wording for a case file's `averaging.edges` and `ssdrag-dem average --edges`, in the unit they are
/// typed in (d_s + d_b) and in metres: "<edges> = <as typed>: the smallest edge 0.5 (x (d_s + d_b) = 0.0015 m)
/// is smaller than the big particle (d_b = 0.0025 m): allowed range for the smallest edge >= d_b / (d_s + d_b) =
/// 0.8333333333 (x (d_s + d_b) = 0.0025 m = d_b; ...)".
/// \param edges  the key or option and its value as typed ("averaging.edges = [0.5, 1]", "--edges = 0.5,1")
[[nodiscard]] std::string smallest_edge_smaller_than_big(const Config& c, const std::string& edges);

/// Reads the `[averaging]` keys (window, edges, sample_every, normalization, steady_tolerance, steady_trim,
/// block_min) from case-file text; absent keys keep their defaults. CaseError naming `file` and the key on a
/// wrong type or range. Keys it does not know are left to the case parser.
[[nodiscard]] Options options_from_case_text(const std::string& text, const std::string& file);

/// The configuration of a parsed case: the mixture from `[big]`, `[stream]` (or the first free
/// `[[particles]]` entry) and the contact parameters of their material pair; options from the case text.
/// Returns nullopt when the case has no `[big]` or no free particle (no averaging to do) - and, unless
/// `even_without_section`, when it has no `[averaging]` section.
[[nodiscard]] std::optional<Config> config_from_case(const CaseSpec& c, bool even_without_section = false);

}  // namespace ssdrag::dem::averaging
