// The truth of a run at each received frame: a truth CSV (`armtwin device -o` writes one) walked
// forward to the sample nearest each frame's device time. One rule for `twin-score`, which scores
// a recording against it, and `twin --truth`, whose live views draw it beside the estimate.
#pragma once

#include "experiments/twin/live_feed.hpp"
#include "sim/truth/truth_io.hpp"
#include "sim/truth/truth_sample.hpp"

#include <cstdint>
#include <string>

namespace armtwin::experiments::twin {

// How far a truth sample may be from a frame's device time and still be its truth [s].
inline constexpr double kTruthMatchS = 1e-3;

class TruthMatcher {
 public:
  // Opens truth_csv (errors name the file and line, as TruthCsvReader's do: its header here, a
  // row when nearest() reaches it).
  TruthMatcher(const std::string& truth_csv, double max_mismatch_s);
  // Reads every row of truth_csv: throws at the first bad one, naming file and line.
  static void check_file(const std::string& truth_csv);

  // The sample nearest t_ns, or null when even that one is more than max_mismatch_s away.
  // Frames come in time order: the walk only goes forward, so a frame earlier than the one
  // before it is matched against the samples from there on.
  const sim::TruthSample* nearest(int64_t t_ns);
  // |t_ns - sample time| of the last nearest() that found a sample [s].
  double last_mismatch_s() const { return last_mismatch_s_; }

  const std::string& path() const { return path_; }
  // Columns of the arm's joints in the CSV's q_joint (-1: not in it).
  int elbow_index() const { return elbow_index_; }
  int pronation_index() const { return pronation_index_; }

 private:
  std::string path_;
  sim::TruthCsvReader reader_;
  double max_mismatch_s_;
  sim::TruthSample cur_, next_;
  bool have_cur_ = false, have_next_ = false;
  double last_mismatch_s_ = 0.0;
  int elbow_index_ = -1, pronation_index_ = -1;
};

// What the live view draws of a truth sample: both nodes' q_WS and, when the sample has them,
// the elbow's flexion and pronation (their indices in q_joint; -1: not known, left 0).
FrameTruth frame_truth(const sim::TruthSample& truth, int elbow_index, int pronation_index);

}  // namespace armtwin::experiments::twin
