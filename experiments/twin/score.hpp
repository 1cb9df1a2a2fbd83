// Scores a twin recording against a truth CSV (from `armtwin device --out`, or any truth of the
// same motion): each received frame against the truth sample at its device time stamp, with the
// runner's metrics (docs/metrics.md), so a live session is judged like any other run.
#pragma once

#include "experiments/scoring/metrics.hpp"
#include "experiments/twin/truth_match.hpp"

#include <nlohmann/json.hpp>

#include <string>

namespace armtwin::experiments::twin {

struct TwinScoreOptions {
  Window window;                      // device time window scored [s]
  double max_time_mismatch_s = kTruthMatchS;  // a frame with no truth sample this close is not scored
};

// Reads <dir>/frames.csv and truth_csv; returns the metrics and writes <dir>/metrics.json.
// Throws naming the file on bad input, or when no frame could be matched to the truth.
nlohmann::json score_recording(const std::string& dir, const std::string& truth_csv,
                               const TwinScoreOptions& opt = {});

}  // namespace armtwin::experiments::twin
