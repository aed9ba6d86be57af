// ssdrag-closure eval: what it prints (omega is the model's, also where K_sb = 0) and how it fails.
#include <gtest/gtest.h>
#include <unistd.h>

#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include "ssdrag/ssdrag.hpp"

namespace {

struct CliRun {
  int exit_code = -1;
  std::string output;                         // stdout and stderr
  std::map<std::string, std::string> values;  // "key = value" lines
};

CliRun cli(const std::string& args) {
  const std::string cmd = std::string(SSDRAG_CLOSURE_CLI) + " " + args + " 2>&1";
  CliRun run;
  FILE* pipe = popen(cmd.c_str(), "r");
  if (pipe == nullptr) return run;
  char line[1024];
  while (fgets(line, sizeof line, pipe) != nullptr) {
    run.output += line;
    std::istringstream ss(line);
    std::string key, eq, value;
    if (ss >> key >> eq >> value && eq == "=") run.values[key] = value;
  }
  const int status = pclose(pipe);
  run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return run;
}

CliRun eval(const std::string& args) { return cli("eval " + args); }

double number(const CliRun& run, const std::string& key) {
  const auto it = run.values.find(key);
  EXPECT_NE(it, run.values.end()) << key << " missing in:\n" << run.output;
  return it == run.values.end() ? -1.0 : std::stod(it->second);
}

// The CLI's default mixture (closure_main.cpp): glass, d_s = 0.5 mm, d_b = 2.5 mm (r = 5).
constexpr double kDSum = 5.0e-4 + 2.5e-3;

TEST(Cli, OmegaIsTheModelsAlsoWhereKsbIsZero) {
  const ssdrag::CorrectionModel& model = ssdrag::default_model();
  for (const char* alpha_b : {"0", "0.05"}) {
    const CliRun run = eval(std::string("--alpha-s 0.1 --alpha-b ") + alpha_b + " --slip 0.5 --delta 0.01");
    ASSERT_EQ(run.exit_code, 0) << run.output;
    const double want = model.omega({0.01 * (1.0 / kDSum), 2.5e-3 / 5.0e-4, 0.1});  // Delta*, r as the CLI forms them
    EXPECT_GT(want, 0.1);
    EXPECT_EQ(number(run, "omega"), want) << run.output;  // printed with 17 digits: exact
    if (std::string(alpha_b) == "0") {
      EXPECT_EQ(number(run, "K_sb"), 0.0);
      EXPECT_EQ(number(run, "K_cg"), 0.0);
    } else {
      // K_cg = omega K_sb (batched exp/log: a few ulp from the scalar omega)
      EXPECT_NEAR(number(run, "K_cg"), want * number(run, "K_sb"), 1e-14 * number(run, "K_cg"));
    }
  }
}

// A bad command line exits 2 (CLI11's own codes were 105, 106), an unknown command named; --help exits 0.
TEST(Cli, ExitCodesOfTheCommandLine) {
  const CliRun unknown = cli("evl");
  EXPECT_EQ(unknown.exit_code, 2) << unknown.output;
  // Worded as ssdrag-dem and ssdrag-calibrate word it (closure/apps/unknown_command.hpp).
  EXPECT_NE(unknown.output.find("ssdrag-closure: error: unknown command 'evl' (commands: table, eval, forms, model; "
                                "see ssdrag-closure --help)"),
            std::string::npos)
      << unknown.output;
  const CliRun none = cli("");
  EXPECT_EQ(none.exit_code, 2) << none.output;
  EXPECT_NE(none.output.find("a command (table, eval, forms, model) is required"), std::string::npos) << none.output;
  EXPECT_EQ(cli("eval --alpha-s 0.1").exit_code, 2);
  EXPECT_EQ(cli("--help").exit_code, 0);
  EXPECT_EQ(cli("forms").exit_code, 0);
}

// --built-in NAME: a model built into the library (dense for denser cells); an unknown name exits 1 naming the
// valid ones; with --model it is a bad command line.
TEST(Cli, BuiltInModelsByName) {
  const CliRun dense = eval("--alpha-s 0.4 --alpha-b 0.05 --slip 0.5 --delta 0.006 --built-in dense");
  ASSERT_EQ(dense.exit_code, 0) << dense.output;
  EXPECT_EQ(number(dense, "omega"), ssdrag::built_in_model("dense").omega({0.006 * (1.0 / kDSum), 5.0, 0.4}));
  EXPECT_EQ(dense.values.at("clamped"), "no");  // alpha_s 0.4 is inside its box (the default's ends at 0.27)
  EXPECT_NE(cli("model --built-in dense").output.find("campaign = 'reference+dense'"), std::string::npos);
  EXPECT_EQ(cli("model --built-in default").output, cli("model").output);
  const CliRun unknown = cli("model --built-in sand");
  EXPECT_EQ(unknown.exit_code, 1) << unknown.output;
  EXPECT_NE(unknown.output.find("ssdrag-closure: error: no built-in model 'sand' (built in: default, dense)"),
            std::string::npos) << unknown.output;
  EXPECT_EQ(cli(std::string("table --built-in dense --model ") + SSDRAG_DEFAULT_MODEL_PATH).exit_code, 2);
}

TEST(Cli, ScalarErrorsNameTheInputNotACell) {
  const CliRun run = eval("--alpha-s -0.1 --alpha-b 0.05 --slip 0.5 --delta 0.003");
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_NE(run.output.find("ssdrag-closure: error: alpha_s = -0.1 is out of range; allowed: [0, 1)"),
            std::string::npos)
      << run.output;
  EXPECT_EQ(run.output.find("cell"), std::string::npos) << run.output;
}

TEST(Cli, ModelWithAParameterOutsideItsBoundsIsRefused) {
  // lambda = 0 gave omega = -nan with exit 0 before models were checked against the form's bounds
  const std::filesystem::path path = std::filesystem::temp_directory_path() /
                                         ("ssdrag_cli_zero_lambda." + std::to_string(::getpid()) + ".toml");
  std::ofstream(path) << R"([model]
form = "exp_plateau"
parameters = [1.2, 0.7, 0, 0.3, 0.2]
[validity]
delta_star = [1.0, 3.0]
ratio = [5.0, 15.0]
alpha_s = [0.05, 0.2]
[provenance]
campaign = "cli test"
software_version = "0.2.0"
residual = 0.9
)";
  const CliRun run = eval("--alpha-s 0.1 --alpha-b 0.05 --slip 0.5 --delta 0.003 --model " + path.string());
  std::filesystem::remove(path);
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_NE(run.output.find(path.string() + ": key 'model.parameters': parameter 'lambda'"), std::string::npos)
      << run.output;
  EXPECT_NE(run.output.find("allowed: [0.05, 20]"), std::string::npos) << run.output;
  EXPECT_EQ(run.output.find("nan"), std::string::npos) << run.output;
}

}  // namespace
