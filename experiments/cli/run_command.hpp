// `armtwin run`: one scenario end to end (physics, chips, firmware, scores) into out/<name>/.
#pragma once

#include "experiments/runner/runner.hpp"

#include <CLI/CLI.hpp>

#include <functional>

namespace armtwin::experiments::cli {

void register_run_command(CLI::App& app, std::function<void(CLI::App*, std::function<int()>)> add);

// The per-node error table of one run (deg), before and after correction.
void print_run_table(const RunResult& r);

}  // namespace armtwin::experiments::cli
