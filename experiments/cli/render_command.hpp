// `armtwin render`: offscreen OSMesa frames and an MP4 of a run (true arm, estimate as a ghost) or
// of a plain truth CSV.
#pragma once

#include <CLI/CLI.hpp>

#include <functional>

namespace armtwin::experiments::cli {

void register_render_command(CLI::App& app,
                             std::function<void(CLI::App*, std::function<int()>)> add);

}  // namespace armtwin::experiments::cli
