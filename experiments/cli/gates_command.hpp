// `armtwin gates`: accuracy gates (experiments/gates, docs/gates.md).
#pragma once

#include "experiments/cli/common_options.hpp"

namespace armtwin::experiments::cli {

// Adds `armtwin gates FILE [--fusion FILE] [-j N] [-q]`; `add` binds the subcommand to its action.
void register_gates_command(CLI::App& app, AddAction add);

}  // namespace armtwin::experiments::cli
