// Runs the firmware's fusion (Mahony, then the Euler EKF, in the firmware's float) over a recorded
// IMU log and scores it against the log's reference with the BROAD rule. score_log works on a log
// in memory (read from a file, or built by a caller); run_log reads a CSV and scores it.
#pragma once

#include "experiments/recordings/imu_log.hpp"
#include "fusion/algorithm.hpp"
#include "fusion/madgwick.hpp"
#include "fusion/mahony_ekf.hpp"
#include "fusion/vqf.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace armtwin::experiments {

using LogFusionParams = fusion::MahonyEkfParams<fusion::Scalar>;

// RMS errors over the scored samples [deg] (in a LogTrace: one sample's errors [deg]).
struct RmsSplit {
  double total_deg = 0.0, heading_deg = 0.0, inclination_deg = 0.0;
};

// The mean of each part over several splits (0 for none).
RmsSplit mean_of(const std::vector<RmsSplit>& splits);

struct LogScore {
  int64_t samples = 0;  // rows run through the filter
  int64_t scored = 0;   // rows that counted (scored flag set and a reference present)
  double duration_s = 0.0;
  RmsSplit before;  // Mahony alone
  RmsSplit after;   // Mahony-EKF
};

// The errors of every scored sample, in row order.
struct LogTrace {
  std::vector<double> t_s;
  std::vector<RmsSplit> err_before, err_after;  // [deg]
};

// The benchmark's own best single Mahony setting (kp 0.74, ki 0.0012 in our convention, see
// fusion/mahony.hpp) on the paper's form of our Mahony with its norm gates opened, since the
// benchmark's Mahony has neither gates nor robust parts: run this way it reproduces the published
// figures.
LogFusionParams broad_benchmark_mahony();

// Runs the filter from the first row over every row (time steps from the rows' times, the first
// one the nominal step between rows 1 and 2). Needs at least two rows with increasing times; a log
// on which the filter never starts (no accelerometer reading inside the gates) is an error, not a
// score of 0 rows. `trace`: if not null, receives each scored sample's errors. `series_csv`: if
// not empty, also writes t, reference and both estimates per row.
LogScore score_log(const ImuLog& log, const LogFusionParams& params, LogTrace* trace = nullptr,
                   const std::string& series_csv = "");

// Any filter of fusion/ on a log: the firmware's Mahony-EKF (after the EKF), its Mahony alone
// (before the EKF), Madgwick or VQF, each with its own parameters (fusion/algorithm.hpp).
using LogAlgorithm = fusion::Algorithm;
const char* algorithm_name(LogAlgorithm a);  // "mahony_ekf", "mahony", "madgwick", "vqf"
// The algorithm of a name; throws naming the accepted ones.
LogAlgorithm parse_algorithm(const std::string& name);

using LogFilter = fusion::FilterSettings<fusion::Scalar>;

// The chosen filter's own output over the log, run and scored as score_log runs and scores the
// Mahony-EKF (the same rows, steps and rule); `trace` as in score_log, the estimate's errors in
// err_after (and err_before).
RmsSplit score_log_estimate(const ImuLog& log, const LogFilter& filter, LogTrace* trace = nullptr);

// read_imu_log, then score_log.
LogScore run_log(const std::string& path, const ImuLogFormat& format, const LogFusionParams& params,
                 const std::string& series_csv = "");

}  // namespace armtwin::experiments
