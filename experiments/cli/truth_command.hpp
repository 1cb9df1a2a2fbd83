// `armtwin truth`: scenario -> physics -> truth CSV, with a printed summary.
#pragma once

#include "experiments/runner/truth_run.hpp"

#include <string>

namespace armtwin::experiments::cli {

struct TruthOptions {
  std::string scenario;
  std::string output;  // empty: out/<name>/truth.csv
  std::string json;    // empty: no JSON summary
  bool quiet = false;
};

void print_summary_header();
void print_summary(const TruthSummary& s);

int run_truth(const TruthOptions& o);

}  // namespace armtwin::experiments::cli
