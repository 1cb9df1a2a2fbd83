// What the suite's own files share beyond its API (suite.hpp): the check of algorithm names
// (suite_definition.cpp) and the runs of a suite (suite_runs.cpp), which run_suite (suite.cpp)
// calls between the definition and the report.
#pragma once

#include "experiments/suite/suite.hpp"

#include <chrono>
#include <map>
#include <string>
#include <vector>

namespace armtwin::experiments::suite::detail {

// "" if every name is a comparable algorithm or a fusion set and none repeats, else why not.
std::string check_algorithms(const std::vector<std::string>& names,
                             const std::map<std::string, std::string>& fusion_sets);

// The runs to make: every point and seed of the chosen experiments as defined, then once per
// side-by-side algorithm.
struct RunPlan {
  const SuiteDefinition* def = nullptr;
  std::vector<size_t> chosen;           // experiment indices, in the definition's order
  std::vector<std::string> algorithms;  // the side-by-side sets (checked), in order
  int seeds = 1;
  std::string revision;  // written into each run's metrics.json
};

// Writes every run's scenario file under opt.out_dir and validates it (so a bad override fails
// before any physics runs), then runs them on opt.jobs threads, runs with one truth_key replaying
// one recorded truth, and fills res.runs, res.algorithm_runs, res.ekf_sweep, res.runs_executed
// and res.truths_generated. Results are stored by run index: the thread count never changes
// them. `started` is the clock of the progress line. Throws SuiteError naming the first run
// that failed.
void execute_runs(const RunPlan& plan, const SuiteOptions& opt,
                  std::chrono::steady_clock::time_point started, SuiteResult& res);

}  // namespace armtwin::experiments::suite::detail
