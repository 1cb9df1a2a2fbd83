// `armtwin truth`: scenario -> physics -> truth CSV, with a printed summary.
#pragma once

#include "experiments/scenario/scenario.hpp"

#include <string>
#include <vector>

namespace armtwin::experiments::cli {

struct TruthOptions {
  std::string scenario;
  std::string output;  // empty: out/<name>/truth.csv
  bool quiet = false;
};

// What a truth run saw, for the summary table.
struct TruthSummary {
  std::string name, output;
  int64_t samples = 0;
  double duration_s = 0.0, wall_s = 0.0;
  double max_rate_dps[2] = {0, 0};                      // largest |omega_S| per node
  double f_min[2] = {1e300, 1e300}, f_max[2] = {0, 0};  // range of |f_S| per node [m/s^2]
  std::vector<std::string> joints;
  std::vector<double> q_min_deg, q_max_deg;
};

TruthSummary generate_truth(const Scenario& sc, const std::string& output);
void print_summary_header();
void print_summary(const TruthSummary& s);

int run_truth(const TruthOptions& o);

}  // namespace armtwin::experiments::cli
