// Runs the firmware's fusion (Mahony, then the Euler EKF, in the firmware's float) over a recorded
// IMU log and scores it against the log's reference with the BROAD rule.
#pragma once

#include "experiments/recordings/imu_log.hpp"
#include "fusion/mahony_ekf.hpp"

#include <cstdint>
#include <string>

namespace armtwin::experiments {

using LogFusionParams = fusion::MahonyEkfParams<fusion::Scalar>;

// RMS errors over the scored samples [deg].
struct RmsSplit {
  double total_deg = 0.0, heading_deg = 0.0, inclination_deg = 0.0;
};

struct LogScore {
  int64_t samples = 0;  // rows run through the filter
  int64_t scored = 0;   // rows that counted (scored flag set and a reference present)
  double duration_s = 0.0;
  RmsSplit before;  // Mahony alone
  RmsSplit after;   // Mahony-EKF
};

// The benchmark's own best single Mahony setting (kp 0.74, ki 0.0012 in our convention, see
// fusion/mahony.hpp) with our accelerometer and magnetometer rejection gates opened, since the
// benchmark's Mahony has none: our Mahony run this way reproduces its published figures.
LogFusionParams broad_benchmark_mahony();

// `series_csv`: if not empty, also writes t, reference and both estimates per sample.
LogScore run_log(const std::string& path, const ImuLogFormat& format, const LogFusionParams& params,
                 const std::string& series_csv = "");

}  // namespace armtwin::experiments
