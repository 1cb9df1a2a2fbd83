#include "experiments/tuning/batch_eval.hpp"

#include "experiments/tuning/lanes/lane_replay.hpp"

#include <cstdlib>
#include <cstring>

namespace armtwin::experiments::tuning {
namespace {

// The lanes mirror the paper's Mahony-EKF: none of the robust parts (fusion/robust_gates.hpp,
// the magnetometer's own weight and rate bound) may be on.
bool paper_form(const fusion::MahonyEkfParams<float>& p) {
  const auto& m = p.mahony;
  return !m.rest.enabled && !m.accel_rejection.enabled && !m.mag_disturbance.enabled &&
         m.mag_gain_ratio == 1.0f && !(m.mag_rate_max_rad_s > 0.0f);
}

}  // namespace

bool lanes_available() {
  static const bool on = [] {
    const char* env = std::getenv("ARMTWIN_LANES");
    if (env && std::strcmp(env, "0") == 0) return false;
    __builtin_cpu_init();
    return __builtin_cpu_supports("avx2") != 0;
  }();
  return on;
}

bool pack_uses_lanes(int count, bool cached) {
  return lanes_available() && count >= (cached ? 6 : 2) && count <= lanes::kMaxLanes;
}

bool lanes_apply(const StreamNode& nd, const fusion::MahonyEkfParams<float>* const* params,
                 int count, const StreamScoreOptions& opt) {
  if (opt.euler || count < 1 || count > lanes::kMaxLanes) return false;
  if (nd.start_tick < 0) return true;  // nothing is replayed
  if (!nd.start_state.mahony.initialised) return false;
  if (opt.method[kAfter] && !nd.start_state.ekf.initialised) return false;
  if (!paper_form(*params[0])) return false;
  for (int i = 1; i < count; ++i)
    if (!same_shared_setup(*params[0], *params[i])) return false;
  return true;
}

std::vector<StreamScore> evaluate_batch(const SensorStream& s,
                                        const std::vector<FusionPair>& params,
                                        const StreamScoreOptions& opt, const MahonyCache* cache) {
  std::vector<StreamScore> out(params.size());
  for (size_t b = 0; b < params.size(); b += lanes::kMaxLanes) {
    const int count = static_cast<int>(std::min<size_t>(lanes::kMaxLanes, params.size() - b));
    // The pack's sets per node; both nodes go to the lanes or neither (evaluate_stream replays
    // both nodes, so a node done in lanes would be replayed again).
    const fusion::MahonyEkfParams<float>* p[2][lanes::kMaxLanes];
    for (int n = 0; n < 2; ++n)
      for (int i = 0; i < count; ++i) p[n][i] = &params[b + static_cast<size_t>(i)][n];
    if (pack_uses_lanes(count, cache != nullptr) && lanes_apply(s.node[0], p[0], count, opt) &&
        lanes_apply(s.node[1], p[1], count, opt)) {
      for (int n = 0; n < 2; ++n) {
        std::array<NodeScore, 2> scores[lanes::kMaxLanes];
        lanes::evaluate_node(s, n, p[n], count, opt, scores);
        for (int i = 0; i < count; ++i) out[b + static_cast<size_t>(i)][n] = scores[i];
      }
    } else {
      for (int i = 0; i < count; ++i)
        out[b + static_cast<size_t>(i)] =
            evaluate_stream(s, params[b + static_cast<size_t>(i)], opt, cache);
    }
  }
  return out;
}

std::vector<FusionPair> benchmark_batch(const FusionPair& base, int count, bool vary_mahony) {
  std::vector<FusionPair> out;
  for (int i = 0; i < count; ++i) {
    FusionPair p = base;
    const float f = static_cast<float>(i);
    for (auto& n : p) {
      if (vary_mahony) {
        n.mahony.kp *= 1.0f + 0.05f * f;
        n.mahony.ki *= 1.0f + 0.1f * f;
      }
      n.ekf.q_rad2_s *= 1.0f + 0.2f * f;
      n.ekf.r0_rad2 *= 1.0f + 0.3f * f;
    }
    out.push_back(p);
  }
  return out;
}

}  // namespace armtwin::experiments::tuning
