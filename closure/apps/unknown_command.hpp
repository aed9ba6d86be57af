#pragma once
/// \file unknown_command.hpp
/// \brief The one wording of an unknown command word for ssdrag-closure, ssdrag-dem and ssdrag-calibrate.
///
/// Header-only over CLI11; shared by the three programs through the ssdrag_app_support target (not installed).
#include <cstdio>
#include <string>
#include <string_view>

#include <CLI/CLI.hpp>

namespace ssdrag::apps {

/// \brief Refuses a first word that names none of `app`'s commands, before parsing.
///
/// CLI11 alone says "A subcommand is required" or "The following arguments were not expected: WORD", without
/// the commands there are. If argv[1] is a word (not an option) that no command answers to, this prints
/// "TOOL: error: unknown command 'WORD' (commands: a, b, c; see TOOL --help)" to stderr.
/// \param tool  the program's name as the user types it ("ssdrag-dem")
/// \return true when it refused the word: the caller exits 2 (a bad command line, in all three programs)
[[nodiscard]] inline bool reject_unknown_command(CLI::App& app, std::string_view tool, int argc,
                                                 const char* const* argv) {
  if (argc < 2 || argv[1][0] == '-') return false;
  std::string names;
  bool known = false;
  for (const CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; })) {
    known = known || sub->check_name(argv[1]);
    if (!names.empty()) names += ", ";
    names += sub->get_name();
  }
  if (known) return false;
  const std::string name(tool);
  std::fprintf(stderr, "%s: error: unknown command '%s' (commands: %s; see %s --help)\n", name.c_str(), argv[1],
               names.c_str(), name.c_str());
  return true;
}

}  // namespace ssdrag::apps
