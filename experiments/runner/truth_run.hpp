// The physics alone (`armtwin truth`): a scenario's 1 kHz truth for both nodes written as a truth
// CSV (sim/truth/truth_io.hpp), with what it saw for a summary.
#pragma once

#include "experiments/scenario/scenario.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace armtwin::experiments {

struct TruthSummary {
  std::string name, output;
  int64_t samples = 0;
  double duration_s = 0.0, wall_s = 0.0;
  double max_rate_dps[2] = {0, 0};                      // largest |omega_S| per node [deg/s]
  double f_min[2] = {1e300, 1e300}, f_max[2] = {0, 0};  // range of |f_S| per node [m/s^2]
  std::vector<std::string> joints;
  std::vector<double> q_min_deg, q_max_deg;  // range of each joint [deg]
};

// Runs the scenario's physics and writes its truth to `output` (through a temporary file,
// renamed when complete; parent directories created).
TruthSummary write_truth(const Scenario& sc, const std::string& output);

}  // namespace armtwin::experiments
