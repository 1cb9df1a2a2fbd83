// The tables of recorded logs: logs scored one by one with a chosen filter (`armtwin log`), and
// the six shipped BROAD trials under every filter beside the benchmark's published figures
// (`armtwin broad`). RMS errors by the BROAD rule, in degrees.
#pragma once

#include "experiments/recordings/log_run.hpp"

#include <nlohmann/json.hpp>

#include <array>
#include <optional>
#include <string>
#include <vector>

namespace armtwin::experiments {

// The logs named: files as they are, directories as their trials (list_trials).
std::vector<std::string> expand_logs(const std::vector<std::string>& args);

// {total_rms_deg, heading_rms_deg, inclination_rms_deg}.
nlohmann::json to_json(const RmsSplit& r);
// {samples, scored_samples, duration_s, before_correction_mahony, after_correction_mahony_ekf}.
nlohmann::json to_json(const LogScore& s);

// One log scored with one filter.
struct LogRow {
  std::string path;
  LogScore score;                    // the Mahony-EKF's two outputs (filter.mahony_ekf)
  std::optional<RmsSplit> estimate;  // the chosen filter's output; none when no row was scored
  nlohmann::json json;  // to_json(score) with "algorithm" and "estimate"; no errors when none
                        // was scored, rather than RMS errors of zero
};

// Reads the log at `path` with `format` and scores it; `series_csv` as in score_log. A log with
// reference columns (a MAT file, or a format naming them) that scores no row is an error naming
// the log, since it would print as a perfect zero.
LogRow score_log_row(const std::string& path, const ImuLogFormat& format, const LogFilter& filter,
                     const std::string& series_csv = "");

// The JSON of a table of rows: one row: its object; several: each under "logs" by path, the mean
// estimate of the scored ones under "mean" (absent when none was scored), and "algorithm".
nlohmann::json log_table_json(const std::vector<LogRow>& rows, LogAlgorithm algorithm);

// The BROAD README's figures for one shipped trial.
struct BroadReference {
  const char* file;
  RmsSplit mahony_074;  // the widely used Mahony, Kp 0.74, Ki 0.0012
  RmsSplit vqf;         // VQF, default settings
};
extern const std::array<BroadReference, 6> kBroadReferences;

// The columns of the BROAD table: the firmware's robust default (Mahony alone and with the EKF),
// the paper's algorithm, the benchmark's Mahony setting beside its published figure, Madgwick,
// VQF beside its published figure.
inline constexpr int kBroadColumns = 8;
extern const std::array<const char*, kBroadColumns> kBroadColumnHeads;

struct BroadRow {
  std::array<RmsSplit, kBroadColumns> columns;
  nlohmann::json json;  // default_params, paper_algorithm, mahony_kp0.74_ki0.0012, madgwick, vqf,
                        // reference_mahony_kp0.74_ki0.0012, reference_vqf
};

// Scores the trial `ref.file` of `dir` with every filter of the table.
BroadRow score_broad_trial(const std::string& dir, const BroadReference& ref);

}  // namespace armtwin::experiments
