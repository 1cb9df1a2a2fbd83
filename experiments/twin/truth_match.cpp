#include "experiments/twin/truth_match.hpp"

#include <cmath>
#include <cstdlib>

namespace armtwin::experiments::twin {

TruthMatcher::TruthMatcher(const std::string& truth_csv, double max_mismatch_s)
    : path_(truth_csv), reader_(truth_csv), max_mismatch_s_(max_mismatch_s) {
  const auto& names = reader_.joint_names();
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (names[i] == "elbow_flexion") elbow_index_ = static_cast<int>(i);
    if (names[i] == "forearm_pronation") pronation_index_ = static_cast<int>(i);
  }
  have_cur_ = reader_.next(cur_);
  have_next_ = have_cur_ && reader_.next(next_);
}

void TruthMatcher::check_file(const std::string& truth_csv) {
  sim::TruthCsvReader reader(truth_csv);
  sim::TruthSample s;
  while (reader.next(s)) {
  }
}

const sim::TruthSample* TruthMatcher::nearest(int64_t t_ns) {
  if (!have_cur_) return nullptr;
  while (have_next_ && std::llabs(next_.t_ns - t_ns) <= std::llabs(cur_.t_ns - t_ns)) {
    cur_ = next_;
    have_next_ = reader_.next(next_);
  }
  const double dt = std::fabs(static_cast<double>(cur_.t_ns - t_ns)) * 1e-9;
  if (dt > max_mismatch_s_) return nullptr;
  last_mismatch_s_ = dt;
  return &cur_;
}

FrameTruth frame_truth(const sim::TruthSample& truth, int elbow_index, int pronation_index) {
  FrameTruth t;
  const auto put = [](const Eigen::Quaterniond& q, double* out) {
    out[0] = q.w();
    out[1] = q.x();
    out[2] = q.y();
    out[3] = q.z();
  };
  put(truth.node[0].q_WS, t.q_WU);
  put(truth.node[1].q_WS, t.q_WF);
  if (elbow_index >= 0 && elbow_index < truth.joint_count)
    t.elbow_flexion_rad = truth.q_joint[elbow_index];
  if (pronation_index >= 0 && pronation_index < truth.joint_count)
    t.pronation_rad = truth.q_joint[pronation_index];
  return t;
}

}  // namespace armtwin::experiments::twin
