// armtwin: the command-line entry point. Each subcommand is one job of the validation rig.
#include "experiments/cli/commands.hpp"

#include <CLI/CLI.hpp>

#include <cstdio>
#include <exception>

int main(int argc, char** argv) {
  CLI::App app{
      "armtwin: a physics-simulated validation rig and digital twin for a two-node (upper arm,\n"
      "forearm) Mahony-EKF arm attitude measurement system. Run `armtwin <command> --help`."};
  app.require_subcommand(1);
  armtwin::experiments::cli::register_commands(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  try {
    return armtwin::experiments::cli::run_selected(app);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "armtwin: error: %s\n", e.what());
    return 2;
  }
}
