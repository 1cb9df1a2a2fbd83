// The armtwin subcommands: registration with CLI11 and their implementations.
#pragma once

#include <CLI/CLI.hpp>

namespace armtwin::experiments::cli {

void register_commands(CLI::App& app);
// Runs the subcommand the user chose; returns the process exit code.
int run_selected(CLI::App& app);

}  // namespace armtwin::experiments::cli
