// armtwin-tune: the tuning and gates commands on their own (the same ones `armtwin` carries), for
// batch machines that need only these. Exit codes as `armtwin`: 2 on bad input.
#include "experiments/cli/tune_command.hpp"

#include <cstdio>
#include <map>

int main(int argc, char** argv) {
  CLI::App app("armtwin-tune: fusion tuning on recorded streams, and accuracy gates");
  app.require_subcommand(1);
  std::map<const CLI::App*, std::function<int()>> actions;
  armtwin::experiments::cli::register_tune_commands(
      app, [&](CLI::App* sub, std::function<int()> f) { actions[sub] = std::move(f); });
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  try {
    for (auto* sub : app.get_subcommands()) return actions.at(sub)();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  }
  return 2;
}
