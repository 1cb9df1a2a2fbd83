// The realism table: for every trial of a directory of BROAD-format recordings (CSV or MAT), each
// filter's errors on the real IMU data beside its errors on the trial's synthetic twin (mean and
// spread over seeds) and their ratio. The twin is built from the trial's reference trajectory,
// the sensor identified from its rest segments, and its category's fitted disturbance
// (experiments/realism/*.hpp); docs/realism.md explains each step.
#pragma once

#include "experiments/realism/disturbance_fit.hpp"
#include "experiments/recordings/log_run.hpp"
#include "sim/sensors/identify.hpp"
#include "experiments/runner/progress.hpp"

#include <nlohmann/json.hpp>

#include <optional>
#include <string>
#include <vector>

namespace armtwin::experiments::realism {

// A filter of the table: which of fusion/'s filters, with its parameters (log_run.hpp).
struct FilterSetting {
  std::string key;    // JSON key: benchmark_mahony, firmware_defaults, tuned, vqf
  std::string label;  // table heading
  LogFilter filter;
};

// (a) the benchmark's Mahony setting, (b) the firmware's defaults, (c) the set in `tuned_file`
// (a [fusion] table, e.g. best.toml) if not empty, (d) VQF at its defaults.
std::vector<FilterSetting> table_filters(const std::string& tuned_file);

struct SpreadSplit {  // over seeds [deg]
  RmsSplit mean, stddev;
};

struct FilterRealism {
  std::string key, label;
  RmsSplit real;
  SpreadSplit synthetic;
  double ratio_total = 0.0, ratio_heading = 0.0, ratio_inclination = 0.0;  // synthetic / real
};

struct TrialRealism {
  std::string path, name;  // name: the file's stem
  Category category = Category::kUndisturbed;
  DerivationCheck derivation;
  sim::sensors::SensorIdentification sensor;
  DisturbanceFit disturbance;
  std::vector<FilterRealism> filters;
  double seconds = 0.0;  // wall time of this trial
};

struct RealismOptions {
  std::string dir;                   // trials (*.csv, *.mat)
  std::string format_file;           // CSV format TOML ("" = BROAD layout)
  std::string tuned_file;            // filter (c); "" leaves it out
  std::optional<Category> category;  // force every trial's category (default: from the name)
  int seeds = 5;
  uint64_t seed = 1;    // seeds are seed, seed + 1, ...
  int jobs = 0;         // threads over trials (0: every core)
  std::string out_dir;  // per-trial files (sensor.toml, traces, plots), index.html; "" none
  bool plots = true;
  std::string python = "python3";
  Progress* progress = nullptr;  // stages "trials" (one step per trial) and "report"; null: none
};

std::vector<TrialRealism> run_realism(const RealismOptions& options);

nlohmann::json to_json(const std::vector<TrialRealism>& trials);
// The table as printed by `armtwin realism`.
std::string format_table(const std::vector<TrialRealism>& trials);
// realism.json, index.html and each trial's error plot into options.out_dir.
void write_realism_report(const std::vector<TrialRealism>& trials, const RealismOptions& options);
// The benchmark Mahony's ratio within its category's goal band; a filter above 10 deg on the real
// data also above it on the synthetic (and the other way round).
bool within_goal(const TrialRealism& trial, const FilterRealism& filter);
bool verdicts_agree(const FilterRealism& filter);

}  // namespace armtwin::experiments::realism
