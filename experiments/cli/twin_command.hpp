// `armtwin twin`, `armtwin device` and `armtwin twin-score`: the live digital twin (docs/twin.md).
#pragma once

#include "experiments/cli/common_options.hpp"

namespace armtwin::experiments::cli {

void register_twin_commands(CLI::App& app, AddAction add);

}  // namespace armtwin::experiments::cli
