// `armtwin render`: offscreen OSMesa frames and an MP4 of a run (true arm, estimate as a ghost) or
// of a plain truth CSV.
#pragma once

#include "experiments/cli/common_options.hpp"

namespace armtwin::experiments::cli {

void register_render_command(CLI::App& app, AddAction add);

}  // namespace armtwin::experiments::cli
