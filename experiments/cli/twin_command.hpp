// `armtwin twin`, `armtwin device` and `armtwin twin-score`: the live digital twin (docs/twin.md).
#pragma once

#include <CLI/CLI.hpp>

#include <functional>

namespace armtwin::experiments::cli {

void register_twin_commands(CLI::App& app,
                            std::function<void(CLI::App*, std::function<int()>)> add);

}  // namespace armtwin::experiments::cli
