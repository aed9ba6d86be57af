// ssdrag-closure: evaluate the corrected Syamlal coefficient from the command line.
//   ssdrag-closure table [--model FILE | --built-in NAME]   the paper's mixtures over a grid of alpha_s and cell sizes
//   ssdrag-closure eval --alpha-s A --alpha-b B --slip U --delta D [mixture options] [--model FILE | --built-in NAME]
//                       [--strict]
//   ssdrag-closure forms                                    registered correction forms and their formulas
//   ssdrag-closure model [--model FILE | --built-in NAME]   the model file in effect
#include <CLI/CLI.hpp>
#include <cstdio>
#include <iostream>
#include <optional>
#include <string>
#include <string_view>

#include "ssdrag/ssdrag.hpp"
#include "unknown_command.hpp"

namespace {

/// --model FILE, else --built-in NAME, else the built-in default.
ssdrag::CorrectionModel model_from(const std::string& path, const std::string& built_in) {
  if (!path.empty()) return ssdrag::load_model(path);
  return built_in.empty() ? ssdrag::default_model() : ssdrag::built_in_model(built_in);
}

/// --model FILE and --built-in NAME on `cmd`, one of them at most.
void add_model_options(CLI::App* cmd, std::string& path, std::string& built_in) {
  std::string names;
  for (std::string_view n : ssdrag::built_in_model_names()) names += (names.empty() ? "" : ", ") + std::string(n);
  auto* file = cmd->add_option("--model", path, "Correction model file (TOML); default: the built-in default")
                   ->check(CLI::ExistingFile);
  cmd->add_option("--built-in", built_in, "A model built into the library: " + names)->excludes(file);
}

void print_table(const ssdrag::CorrectionModel& model) {
  std::printf("# ssdrag %s - corrected Syamlal solid-solid coefficient (Shah & Jalali 2020, eqs. 10, 12)\n",
              ssdrag::version_string);
  std::printf("# model: form '%s', campaign '%s'%s%s\n", std::string(model.form().name()).c_str(),
              model.provenance().campaign.c_str(), model.provenance().note.empty() ? "" : " - ",
              model.provenance().note.c_str());
  std::printf("# mixture: glass, d_s = 0.5 mm, rho = 2500 kg/m^3, e = 0.95, mu_f = 0.15, g0 Lebowitz; "
              "alpha_b = volume of one big sphere in a cube of edge Delta, slip 0.5 m/s\n");
  std::printf("# covered: the model had data there (its [coverage]); no: omega is an extrapolation\n");
  std::printf("%5s %8s %8s %10s %10s %14s %8s %14s %7s %7s\n", "r", "Delta*", "Delta[m]", "alpha_s", "alpha_b",
              "K_sb[kg/m3s]", "omega", "K_cg[kg/m3s]", "clamped", "covered");
  const double d_s = 5.0e-4;
  for (double r : {5.0, 10.0, 15.0}) {
    ssdrag::Mixture mix;
    mix.d_s_m = d_s;
    mix.d_b_m = r * d_s;
    mix.rho_s_kg_m3 = mix.rho_b_kg_m3 = 2500.0;
    mix.restitution = 0.95;
    mix.friction = 0.15;
    for (double delta_star : {1.0, 1.5, 2.0, 3.0}) {
      const double delta = delta_star * (mix.d_s_m + mix.d_b_m);
      const double v_big = 3.14159265358979323846 / 6.0 * mix.d_b_m * mix.d_b_m * mix.d_b_m;
      const double alpha_b = v_big / (delta * delta * delta);
      for (double alpha_s : {0.06, 0.10, 0.16}) {
        const double K = ssdrag::syamlal_coefficient(mix, alpha_s, alpha_b, 0.5);
        bool clamped = false;
        const double Kc = ssdrag::corrected_coefficient(model, mix, alpha_s, alpha_b, 0.5, delta, &clamped);
        const double slip = 0.5;
        const bool covered = ssdrag::uncovered_cells_n(model, mix, 1, &alpha_s, &alpha_b, &slip, &delta, nullptr) == 0;
        std::printf("%5.0f %8.2f %8.2e %10.4f %10.4f %14.6e %8.4f %14.6e %7s %7s\n", r, delta_star, delta, alpha_s,
                    alpha_b, K, K > 0 ? Kc / K : 0.0, Kc, clamped ? "yes" : "no", covered ? "yes" : "no");
      }
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"ssdrag-closure: coarse-grid corrected Syamlal solid-solid drag"};
  app.set_version_flag("--version", std::string(ssdrag::version_string));
  // At most one command: a missing one is reported after parsing (with the list of commands), an unknown
  // first word before it (ssdrag::apps::reject_unknown_command, worded as in ssdrag-dem).
  app.require_subcommand(0, 1);
  std::string model_path, built_in;

  auto* table = app.add_subcommand("table", "Print K_sb, omega and K_cg for the paper's mixtures");
  add_model_options(table, model_path, built_in);

  auto* eval = app.add_subcommand("eval", "Evaluate one cell");
  ssdrag::Mixture mix;
  mix.d_s_m = 5.0e-4;
  mix.d_b_m = 2.5e-3;
  mix.rho_s_kg_m3 = mix.rho_b_kg_m3 = 2500.0;
  mix.restitution = 0.95;
  mix.friction = 0.15;
  double alpha_s = 0, alpha_b = 0, slip = 0, delta = 0;
  std::string rdf = "lebowitz";
  bool strict = false;
  eval->add_option("--alpha-s", alpha_s, "Small-phase volume fraction")->required();
  eval->add_option("--alpha-b", alpha_b, "Big-phase volume fraction")->required();
  eval->add_option("--slip", slip, "|u_b - u_s| [m/s]")->required();
  eval->add_option("--delta", delta, "Cell size [m]")->required();
  eval->add_option("--d-s", mix.d_s_m, "Small diameter [m]")->capture_default_str();
  eval->add_option("--d-b", mix.d_b_m, "Big diameter [m]")->capture_default_str();
  eval->add_option("--rho-s", mix.rho_s_kg_m3, "Small density [kg/m^3]")->capture_default_str();
  eval->add_option("--rho-b", mix.rho_b_kg_m3, "Big density [kg/m^3]")->capture_default_str();
  eval->add_option("--restitution", mix.restitution, "e")->capture_default_str();
  eval->add_option("--friction", mix.friction, "mu_f")->capture_default_str();
  eval->add_option("--max-packing", mix.max_packing, "Limit on alpha_s + alpha_b in g0")->capture_default_str();
  eval->add_option("--rdf", rdf, "g0 form: lebowitz, mansoori, carnahan_starling")->capture_default_str();
  eval->add_flag("--strict", strict, "Error instead of clamping outside the model's validity box");
  add_model_options(eval, model_path, built_in);

  auto* forms = app.add_subcommand("forms", "List the registered correction forms");
  auto* model_cmd = app.add_subcommand("model", "Print the model file in effect");
  add_model_options(model_cmd, model_path, built_in);

  if (ssdrag::apps::reject_unknown_command(app, "ssdrag-closure", argc, argv)) return 2;
  try {
    app.parse(argc, argv);
    if (app.get_subcommands().empty()) throw CLI::RequiredError("a command (table, eval, forms, model)");
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);  // prints the help, the version or CLI11's message
    return code == 0 ? 0 : 2;      // a bad command line exits 2, as ssdrag-dem and ssdrag-calibrate (not 105, 106)
  }
  try {
    if (*table) {
      print_table(model_from(model_path, built_in));
    } else if (*eval) {
      mix.rdf = ssdrag::radial_distribution_from_name(rdf);
      ssdrag::CorrectionModel model = model_from(model_path, built_in);
      if (strict) model.set_policy(ssdrag::ValidityPolicy::strict);
      // K_sb and K_cg first: they check every input (and, in strict mode, the box where K_cg uses omega).
      const double K = ssdrag::syamlal_coefficient(mix, alpha_s, alpha_b, slip);
      const double Kc = ssdrag::corrected_coefficient(model, mix, alpha_s, alpha_b, slip, delta);
      // omega itself, at the point K_cg uses (Delta* formed as the kernels do), clamped into the box: defined
      // also where K_sb = 0 and K_cg / K_sb is not (alpha_b = 0, slip = 0).
      const ssdrag::CorrectionPoint x{delta * (1.0 / (mix.d_s_m + mix.d_b_m)), mix.ratio(), alpha_s};
      bool clamped = false;
      const double omega = model.form().value(model.parameters(), model.validity().clamp(x, &clamped));
      std::uint8_t covered = 0;
      (void)ssdrag::uncovered_cells_n(model, mix, 1, &alpha_s, &alpha_b, &slip, &delta, &covered);
      std::printf("g0      = %.17g\nK_sb    = %.17g kg m^-3 s^-1\nomega   = %.17g\nK_cg    = %.17g kg m^-3 s^-1\n"
                  "clamped = %s\ncovered = %s%s\n",
                  ssdrag::g0(mix, alpha_s, alpha_b), K, omega, Kc, clamped ? "yes" : "no",
                  covered != 0 ? "yes" : "no",
                  covered != 0 ? "" : " (no data of the model's fit there: omega is an extrapolation)");
    } else if (*forms) {
      for (const ssdrag::CorrectionForm* f : ssdrag::correction_forms()) {
        std::cout << f->name() << " (";
        for (std::size_t i = 0; i < f->parameter_count(); ++i) std::cout << (i ? ", " : "") << f->parameter_names()[i];
        std::cout << ")\n    " << f->formula() << "\n";
      }
    } else if (*model_cmd) {
      std::cout << ssdrag::format_model(model_from(model_path, built_in));
    }
  } catch (const ssdrag::Error& e) {
    std::cerr << "ssdrag-closure: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
