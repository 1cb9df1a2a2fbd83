// `armtwin run`: one scenario end to end (physics, chips, firmware, scores) into out/<name>/.
#pragma once

#include "experiments/cli/common_options.hpp"
#include "experiments/runner/runner.hpp"

namespace armtwin::experiments::cli {

void register_run_command(CLI::App& app, AddAction add);

// The per-node error table of one run (deg), before and after correction.
void print_run_table(const RunResult& r);

}  // namespace armtwin::experiments::cli
