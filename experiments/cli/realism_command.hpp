// `armtwin realism DIR`: every recording of DIR beside its synthetic twin (experiments/realism).
#pragma once

#include "experiments/cli/common_options.hpp"

namespace armtwin::experiments::cli {

void register_realism_command(CLI::App& app, AddAction add);

}  // namespace armtwin::experiments::cli
