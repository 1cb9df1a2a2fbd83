// `armtwin suite`: the paper's experiments end to end (experiments/suite, docs/suite.md).
#pragma once

#include "experiments/cli/common_options.hpp"
#include "experiments/suite/suite.hpp"

namespace armtwin::experiments::cli {

// Adds `armtwin suite [--experiments a,b] [--seeds N] [--short] [--out DIR] [--jobs N]
// [--suite FILE] [--fusion FILE] [--no-plots] [--no-stills]`; `add` binds the subcommand to its
// action.
void register_suite_command(CLI::App& app, AddAction add);

// What `armtwin suite` and `armtwin main` print besides the report.
struct SuitePrintOptions {
  bool quiet = false;  // no progress, and only the report's path
  std::string json;    // also write summary.json's content here ("": no)
};

// Runs the suite and prints where the report is: the body of `armtwin suite` (and of
// `armtwin main`). Returns the exit code; errors are printed to stderr.
int run_suite_and_print(const suite::SuiteOptions& options, const SuitePrintOptions& print = {});

}  // namespace armtwin::experiments::cli
