// `armtwin record-stream`, `armtwin tune` and `armtwin tune-bench` (docs/tuning.md).
#pragma once

#include "experiments/cli/common_options.hpp"

namespace armtwin::experiments::cli {

void register_tune_commands(CLI::App& app, AddAction add);

}  // namespace armtwin::experiments::cli
