// `armtwin log` (a recorded IMU log through the firmware's fusion, scored against its reference)
// and `armtwin broad` (the six shipped BROAD trials beside the benchmark's reference figures).
#pragma once

#include "experiments/cli/common_options.hpp"

namespace armtwin::experiments::cli {

void register_log_commands(CLI::App& app, AddAction add);

}  // namespace armtwin::experiments::cli
