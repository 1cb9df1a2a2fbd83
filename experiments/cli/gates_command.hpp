// `armtwin gates`: accuracy gates (experiments/gates, docs/gates.md).
#pragma once

#include <CLI/CLI.hpp>

#include <functional>

namespace armtwin::experiments::cli {

// Adds `armtwin gates FILE [--fusion FILE] [-j N] [-q]`; `add` binds the subcommand to its action.
void register_gates_command(CLI::App& app,
                            std::function<void(CLI::App*, std::function<int()>)> add);

}  // namespace armtwin::experiments::cli
