// The EKF's effect, measured: the stepper-rig runs' sensor streams replayed with the Euler EKF's
// measurement noise R (ekf_r0) and process noise Q (ekf_q) on a grid, Mahony's half computed once
// per stream (MahonyCache). Per grid cell and stream: the overshoot of the exercised angle after
// each commanded move (past the estimate's own settled value) and the standard deviation of its
// error in the scoring window, before (Mahony) and after (Mahony-EKF). docs/suite.md "The EKF's
// effect".
#pragma once

#include "experiments/tuning/sensor_stream.hpp"

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace armtwin::experiments::suite {

struct EkfSweepParams {
  // The grid: each cell sets all three angles' r0 [rad^2] and q [rad^2/s].
  std::vector<double> r0_rad2 = {1e-6, 1e-5, 1e-4, 1e-3, 1e-2, 1e-1};
  std::vector<double> q_rad2_s = {1e-7, 1e-6, 1e-5, 1e-4, 1e-3};
  double settle_band_rad = 0.5 * 3.14159265358979323846 / 180.0;  // as [scoring] settle_band
  int jobs = 1;                                                   // threads
};

// One stream's figures by one method, averaged over both nodes (and over the moves).
struct EkfSweepFigures {
  double overshoot_deg = 0.0;  // mean over the moves of the transient past the settled value
  double offset_deg = 0.0;     // mean over the moves of |settled value - true final angle|
  double std_deg = 0.0;        // standard deviation of the exercised angle's error in the window
};

struct EkfSweepStream {
  std::string point;  // the rig point (roll, pitch, yaw)
  uint64_t seed = 0;
  EkfSweepFigures before;  // Mahony: the same in every cell
  std::vector<EkfSweepFigures> after;  // per cell of the grid (r0 outer, q inner)
  // The run's own R and Q (of the upper arm's roll): the default cell, when on the grid.
  double default_r0_rad2 = 0.0, default_q_rad2_s = 0.0;
};

struct EkfSweepCell {
  double r0_rad2 = 0.0, q_rad2_s = 0.0;
  std::vector<EkfSweepFigures> after;  // per stream, in EkfSweepResult::streams' order
};

struct EkfSweepResult {
  std::vector<EkfSweepStream> streams;
  std::vector<EkfSweepCell> cells;  // r0 outer, q inner
  // The streams' own parameters (the runs as defined): the default cell, when it is on the grid.
  double default_r0_rad2 = 0.0, default_q_rad2_s = 0.0;
};

// One rig run's stream (SensorStream::rig_axis >= 0) over the whole grid; `point` names it.
// Throws std::invalid_argument on an arm stream or an empty grid.
EkfSweepStream sweep_stream(const SensorStream& s, const std::string& point,
                            const EkfSweepParams& p);
// The grid's cells holding the streams' figures, in the streams' order.
EkfSweepResult collect_ekf_sweep(std::vector<EkfSweepStream> streams, const EkfSweepParams& p,
                                 double default_r0_rad2, double default_q_rad2_s);
// sweep_stream over every stream (p.jobs threads), then collect_ekf_sweep with the first
// stream's R and Q as the default.
EkfSweepResult run_ekf_sweep(const std::vector<const SensorStream*>& streams,
                             const std::vector<std::string>& points, const EkfSweepParams& p);

// Mean and sample standard deviation (n - 1) of a list, as every spread in the suite's tables;
// 0 and 0 for an empty list, std 0 for one value.
struct MeanStd {
  double mean = 0.0, std = 0.0;
  int n = 0;
};
MeanStd mean_std(const std::vector<double>& v);

// Per cell: the figures' mean and spread over the streams, after - before with its spread, and
// whether the EKF lowers each figure beyond the seed spread (after - before < -2 std / sqrt(n)).
// Writes ekf_sweep.csv, ekf_sweep.md and returns the summary as JSON (docs/suite.md).
nlohmann::json write_ekf_sweep(const EkfSweepResult& r, const std::string& dir);

// The plain statement of write_ekf_sweep's summary: what the EKF does at the default cell and in
// which ranges of Q/R it lowers or raises each figure beyond the seed spread.
std::string ekf_sweep_statement(const nlohmann::json& summary);

}  // namespace armtwin::experiments::suite
