// `suite_driver suite ...` behaves as `armtwin suite ...` (the same registration function).
#include "experiments/cli/suite_command.hpp"

#include <map>

int main(int argc, char** argv) {
  CLI::App app("suite driver (tests)");
  app.require_subcommand(1);
  std::map<const CLI::App*, std::function<int()>> actions;
  armtwin::experiments::cli::register_suite_command(
      app, [&](CLI::App* sub, std::function<int()> run) { actions[sub] = std::move(run); });
  CLI11_PARSE(app, argc, argv);
  for (CLI::App* sub : app.get_subcommands()) return actions.at(sub)();
  return 2;
}
