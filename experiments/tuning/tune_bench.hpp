// The timing loops of `armtwin tune-bench`: how many fusion-only evaluations per minute the
// tuner's own code makes of a recorded stream (evaluate_batch) or of a log (log_metrics), on
// `jobs` threads for a wall-clock interval.
#pragma once

#include "experiments/recordings/imu_log.hpp"
#include "experiments/tuning/sensor_stream.hpp"

#include <cstdint>

namespace armtwin::experiments::tuning {

struct BenchResult {
  int64_t evaluations = 0;  // parameter sets evaluated, over all threads
  double wall_s = 0.0;      // the measured interval
  bool in_lanes = false;    // a stream's batches replayed in SIMD lanes (always false for a log)
  double per_minute() const { return static_cast<double>(evaluations) / wall_s * 60.0; }
};

struct StreamBenchOptions {
  double seconds = 5.0;       // how long to measure
  int jobs = 2;               // threads, each evaluating batches until the time is up
  int score_every = 1;        // the objective's stride
  bool cache_mahony = false;  // Mahony once (before the clock starts), only the EKF per set
  int lanes = 8;              // parameter sets per batch (benchmark_batch)
};

// Batches of `lanes` sets (the stream's own parameters with q and r0 and, without a cache, kp
// and ki scaled per set) through evaluate_batch, scoring total RMS after the EKF on both nodes.
BenchResult bench_stream(const SensorStream& s, const StreamBenchOptions& o);

struct LogBenchOptions {
  double seconds = 5.0;
  int jobs = 2;
  int lanes = 8;  // parameter sets per batch, evaluated one after the other
};

// Batches of `lanes` sets (the defaults with kp, ki, q and r0 scaled per set, as benchmark_batch
// scales a stream's) through the tuner's log evaluation (score_log and its trace's worst sample).
BenchResult bench_log(const ImuLog& log, const LogBenchOptions& o);

}  // namespace armtwin::experiments::tuning
