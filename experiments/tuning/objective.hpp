// The objective: one parameter set's score on one stream, from the stream's per-node scores
// (experiments/scoring/metrics.hpp) to a weighted sum of error components in degrees.
#pragma once

#include "experiments/tuning/journal.hpp"
#include "experiments/tuning/sensor_stream.hpp"

namespace armtwin::experiments::tuning {

// Score of one parameter set on one stream, deg. Components per node, then combined.
struct ObjectiveSpec {
  Method method = kAfter;       // before (Mahony alone) or after (Mahony-EKF) the EKF
  bool node[2] = {true, true};  // which nodes count (upper_arm, forearm)
  // Weights of the components [1/deg]: mean over nodes of the RMS total, heading and inclination
  // errors, and the worst (largest) total error of any scored tick and node.
  double w_total_rms = 1.0, w_heading_rms = 0.0, w_inclination_rms = 0.0, w_worst = 0.0;
  int score_every = 1;  // score every n-th tick of the window (faster; 1 = exactly the runner's)
};

struct StreamMetrics {
  double total_rms_deg = 0, heading_rms_deg = 0, inclination_rms_deg = 0, worst_deg = 0;
};
StreamMetrics stream_metrics(const StreamScore& s, const ObjectiveSpec& o);
double combine(const StreamMetrics& m, const ObjectiveSpec& o);  // weighted sum; NaN -> 1e9

// What evaluate_stream must score for the objective: its method, the quaternion errors (no
// per-angle ones), its stride.
StreamScoreOptions score_options(const ObjectiveSpec& o);

}  // namespace armtwin::experiments::tuning
