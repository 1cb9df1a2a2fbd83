// The whole tune: streams recorded or loaded, the journal loaded and merged, the search, the
// sensitivity around the optimum, the train and held-out scores, and the output files
// (docs/tuning.md "Commands").
#pragma once

#include "experiments/tuning/search.hpp"
#include "experiments/tuning/tune_definition.hpp"

#include <string>
#include <vector>

namespace armtwin::experiments::tuning {

struct TuneOptions {
  std::string out_dir;                  // default out/tune/<name>
  std::string stream_dir;               // default <out_dir>/streams (recorded once, then reused)
  int jobs = 0;                         // 0: every core
  std::vector<std::string> merge_dirs;  // journals of shard runs to merge before searching
  bool plot = true;                     // sensitivity.png via python3-matplotlib
  bool quiet = false;
  // When no Mahony parameter (kp, ki) is tuned, run Mahony once per stream (MahonyCache) and only
  // the EKF per evaluation: the same scores bit for bit, about half the work per evaluation.
  bool cache_mahony = true;
};

// One row of scores.csv: a stream's objective with its own (default) and with the best parameters.
struct EntryScore {
  std::string set;   // "train" or "held_out"
  std::string name;  // the scenario's name, or the log file's stem
  std::string seed;  // the scenario's seed; empty for a log
  double objective_default = 0, objective_best = 0;
};

struct TuneResult {
  SearchResult result;
  std::vector<EntryScore> entries;  // train, then held-out; scenarios, then logs
  std::vector<double> best_values;  // parameter values of the best point
  // The parameters whose best value sits on a limit of its range (tune_outputs' bound_warnings):
  // printed with the summary and written as comments into best.toml.
  std::vector<std::string> bound_warnings;
  // Objective with the streams' own parameters (a log's: fusion::MahonyEkfParams' defaults) and
  // with the best.
  double train_default = 0, train_best = 0;
  double held_out_default = 0, held_out_best = 0;  // NaN without held-out streams
  std::string best_file;                           // written TOML
};
TuneResult run_tune(const TuneDefinition& def, const TuneOptions& opt);

}  // namespace armtwin::experiments::tuning
