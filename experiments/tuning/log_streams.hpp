// Recorded IMU logs as tuning streams: a [[train]] or [[held_out]] entry that names a log (a CSV
// or BROAD .mat file, or a shipped BROAD trial) is loaded once per run and scored at each point
// by score_log, the code and rule of `armtwin log` (experiments/recordings/log_run.hpp), from
// fusion::MahonyEkfParams' defaults with the tuned keys applied by apply_param.
#pragma once

#include "experiments/recordings/log_run.hpp"
#include "experiments/tuning/tune_definition.hpp"

#include <string>
#include <vector>

namespace armtwin::experiments::tuning {

// A log in memory with what the tuner needs of its entry.
struct LogStream {
  std::string name;  // the file's stem
  double weight = 1.0;
  ImuLog log;
};

// Reads the log of `ref` (its format file, or BROAD's layout). A log that scores no sample with
// the default parameters (no reference orientation, no scored row) is an error naming the file.
LogStream load_log_stream(const LogRef& ref);
std::vector<LogStream> load_log_streams(const std::vector<LogRef>& refs, int jobs);

// The filter a log is scored with at point u of the unit cube: the definition's algorithm at the
// defaults of fusion/ (what `armtwin log` runs without --fusion) with each tuned key set to its
// value at u; u null: the defaults alone.
LogFilter log_params_at(const TuneDefinition& def, const std::vector<double>* u);

// The objective's components on a log: score_log's RMS total / heading / inclination errors
// [deg] "after" the EKF (LogScore::after) or "before" it (LogScore::before), and worst_deg, the
// largest total error of any scored sample of score_log's LogTrace. The objective's nodes and
// score_every do not apply: a log has one IMU, and every scored sample counts.
// Another filter than the Mahony-EKF has one output: "before" and "after" both take it.
StreamMetrics log_metrics(const ImuLog& log, const LogFilter& filter, const ObjectiveSpec& o);

// The shipped BROAD trials: sim::io::broad_dir() (<build>/data/broad, or share/armtwin/data/broad
// of an installed armtwin).
std::string shipped_broad_dir();

// The shipped trial named `trial` in `dir`: the *.csv or *.mat file whose stem is `trial` or
// starts with `trial` + "_" ("02" -> 02_undisturbed_slow_rotation_B.csv). Throws
// std::invalid_argument when none or several match, or the directory has no trials.
std::string find_trial(const std::string& trial, const std::string& dir = shipped_broad_dir());

// The first `seconds` of a log's rows, or the log repeated (times shifted on by one nominal step
// per seam) until it lasts `seconds`: a benchmark input of a fixed length.
ImuLog fit_log_duration(const ImuLog& log, double seconds);

}  // namespace armtwin::experiments::tuning
