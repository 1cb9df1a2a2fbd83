// A tuning definition file (experiments/tuning/*.toml, docs/tuning.md "Definition file"): the
// parameters, the objective, the search settings and the training and held-out streams.
#pragma once

#include "experiments/tuning/objective.hpp"
#include "experiments/tuning/params.hpp"
#include "experiments/tuning/search.hpp"
#include "fusion/algorithm.hpp"

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace armtwin::experiments::tuning {

struct StreamRef {
  std::string scenario_path;
  uint64_t seed = 0;
  bool seed_given = false;  // false: the scenario's own seed
};

// A recorded log as a tuning stream ([[train]] / [[held_out]] with `log` or `trial`;
// experiments/tuning/log_streams.hpp loads and scores it).
struct LogRef {
  std::string path;         // the log file (CSV or BROAD .mat), resolved
  std::string format_path;  // log format file (load_imu_log_format); empty: broad_format()
  double weight = 1.0;      // its weight in the mean over the set's streams (a scenario's is 1)
  std::string name;         // the file's stem, for scores.csv and the summary
};

struct TuneDefinition {
  std::string path, name;
  std::vector<ParamSpec> params;
  ObjectiveSpec objective;
  SearchConfig search;
  std::vector<StreamRef> train, held_out;
  std::vector<LogRef> train_logs, held_out_logs;
  // [tune] algorithm: the filter tuned. Simulated streams replay the Mahony-EKF only, so another
  // filter is tuned on logs alone.
  fusion::Algorithm algorithm = fusion::Algorithm::kMahonyEkf;
  int sensitivity_points = 11;  // per parameter, across +-sensitivity_span in the unit cube
  double sensitivity_span = 0.2;
};
TuneDefinition load_tune_definition(const std::string& path);  // ScenarioError on bad input

// True if none of the definition's parameters changes Mahony (only EKF keys are tuned), so a
// MahonyCache per stream serves every point.
bool tunes_only_ekf(const TuneDefinition& def);

// 16 hex digits over what a definition's objective values depend on: the filter, the parameters
// and their bounds, the objective, and every stream (scenario text, seed; log file, format and
// weight). The search settings (grid, max_evals, shards) are left out: a longer search resumes.
std::string journal_fingerprint(const TuneDefinition& def);

// 64-bit FNV-1a of a text, and of a file's bytes (of no bytes if it cannot be read): the content
// hashes in journal fingerprints and stream file names.
uint64_t fnv1a(std::string_view text);
uint64_t file_fnv1a(const std::string& path);

}  // namespace armtwin::experiments::tuning
