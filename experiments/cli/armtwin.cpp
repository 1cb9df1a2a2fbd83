// armtwin: the command-line entry point. Each subcommand is one job of the validation rig.
// Exit codes (docs/cli.md): 0 success (and --help, --version), 1 a check failed (a gate, a run,
// a baseline change), 2 bad input, usage errors of the command line included.
#include "experiments/cli/commands.hpp"
#include "experiments/cli/common_options.hpp"

#include "armtwin/revision.hpp"  // ARMTWIN_GIT_REVISION, generated at build time

#include <CLI/CLI.hpp>

#include <cstdio>
#include <exception>
#include <iostream>

int main(int argc, char** argv) {
  CLI::App app{
      "armtwin: a physics-simulated validation rig and digital twin for a two-node (upper arm,\n"
      "forearm) Mahony-EKF arm attitude measurement system. Run `armtwin <command> --help`."};
  app.set_version_flag("--version", armtwin::experiments::cli::version_line(ARMTWIN_VERSION,
                                                                             ARMTWIN_GIT_REVISION));
  app.require_subcommand(1);
  armtwin::experiments::cli::register_commands(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // A first word that is no command: say so (CLI11 would only ask for a subcommand).
    const auto is_command = [&](const char* word) {
      try {
        (void)app.get_subcommand(word);
        return true;
      } catch (const CLI::OptionNotFound&) {
        return false;
      }
    };
    if (argc > 1 && argv[1][0] != '-' && !is_command(argv[1])) {
      std::fprintf(stderr, "armtwin: unknown command '%s' (armtwin --help lists them)\n", argv[1]);
      return 2;
    }
    // --help and --version print to stdout and exit 0; every usage error (unknown option,
    // missing or bad value) goes to stderr and exits 2, as any other bad input.
    const int rc = app.exit(e, std::cout, std::cerr);
    return rc == 0 ? 0 : 2;
  }
  try {
    return armtwin::experiments::cli::run_selected(app);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "armtwin: error: %s\n", e.what());
    return 2;
  }
}
