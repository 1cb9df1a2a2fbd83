#include "experiments/twin/score.hpp"

#include "experiments/runner/runner.hpp"
#include "experiments/scoring/tick_score.hpp"
#include "experiments/twin/recording.hpp"
#include "experiments/twin/truth_match.hpp"
#include "sim/io/text_io.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace armtwin::experiments::twin {

nlohmann::json score_recording(const std::string& dir_text, const std::string& truth_csv,
                               const TwinScoreOptions& opt) {
  namespace fs = std::filesystem;
  const fs::path dir(dir_text);
  const auto frames = read_frames_csv((dir / kFramesFile).string());
  TruthMatcher truth(truth_csv, opt.max_time_mismatch_s);
  const int i_elbow = truth.elbow_index(), i_pron = truth.pronation_index();

  std::array<NodeScore, 4> att;                      // [node * 2 + method], quaternion part
  std::array<std::array<RunningStats, 2>, 2> joint;  // [way][elbow, pronation]
  int64_t scored = 0, unmatched = 0;
  double worst_dt = 0.0;
  for (const RecordedFrame& f : frames) {
    if (!opt.window.contains(f.t_s)) continue;
    const sim::TruthSample* match = truth.nearest(std::llround(f.t_s * 1e9));
    if (!match) {
      ++unmatched;
      continue;
    }
    const sim::TruthSample& cur = *match;
    worst_dt = std::max(worst_dt, truth.last_mismatch_s());
    ++scored;
    for (int n = 0; n < 2; ++n) {
      const Eigen::Quaterniond* q[2] = {&f.q_before_WS[n], &f.q_after_WS[n]};
      for (int m = 0; m < 2; ++m)
        score_tick(att[n * 2 + m], f.t_s, nullptr, *q[m], nullptr, cur.node[n].q_WS,
                   TickParts{false, true});
    }
    if (i_elbow >= 0 && i_pron >= 0) {
      joint[0][0].add(wrap_pi(f.joint.elbow_flexion_paper_rad - cur.q_joint[i_elbow]));
      joint[0][1].add(wrap_pi(f.joint.pronation_paper_rad - cur.q_joint[i_pron]));
      joint[1][0].add(wrap_pi(f.joint.elbow_flexion_rad - cur.q_joint[i_elbow]));
      joint[1][1].add(wrap_pi(f.joint.pronation_rad - cur.q_joint[i_pron]));
    }
  }
  if (scored == 0)
    throw std::runtime_error(
        truth_csv + ": no truth sample within " + std::to_string(opt.max_time_mismatch_s * 1e3) +
        " ms of any frame in " + (dir / kFramesFile).string() + " (a truth of another run?)");
  nlohmann::json j;
  j["recording"] = dir.string();
  j["truth"] = truth_csv;
  j["scored_frames"] = scored;
  j["unmatched_frames"] = unmatched;
  j["worst_time_mismatch_ms"] = worst_dt * 1e3;
  for (int n = 0; n < 2; ++n)
    for (int m = 0; m < 2; ++m) {
      auto& o = j["nodes"][kNodeKeys[n]][kMethodKeys[m]];
      o["total"] = stats_deg(att[n * 2 + m].total);
      o["heading"] = stats_deg(att[n * 2 + m].heading);
      o["inclination"] = stats_deg(att[n * 2 + m].inclination);
    }
  if (i_elbow >= 0 && i_pron >= 0) {
    const char* ways[2] = {"paper", "relative"};
    const char* joints[2] = {"elbow_flexion", "forearm_pronation"};
    for (int w = 0; w < 2; ++w)
      for (int k = 0; k < 2; ++k) j["joints"][ways[w]][joints[k]] = stats_deg(joint[w][k]);
  }
  if (fs::exists(dir / kStatsFile)) {
    std::ifstream in(dir / kStatsFile);
    j["link"] = nlohmann::json::parse(in, nullptr, false);
  }
  sim::io::write_file_atomically((dir / "metrics.json").string(), j.dump(2) + "\n");
  return j;
}

}  // namespace armtwin::experiments::twin
