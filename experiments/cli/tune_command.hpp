// `armtwin record-stream`, `armtwin tune` and `armtwin tune-bench` (docs/tuning.md).
#pragma once

#include <CLI/CLI.hpp>

#include <functional>

namespace armtwin::experiments::cli {

void register_tune_commands(CLI::App& app,
                            std::function<void(CLI::App*, std::function<int()>)> add);

}  // namespace armtwin::experiments::cli
