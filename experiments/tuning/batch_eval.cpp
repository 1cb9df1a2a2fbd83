#include "experiments/tuning/batch_eval.hpp"

#include "experiments/tuning/lanes/lane_replay.hpp"

#include <cstdlib>
#include <cstring>

namespace armtwin::experiments::tuning {
namespace {

bool same_bits(float a, float b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}

// The parameters the lanes share (lane_replay.cpp computes them once, from the first set).
bool same_shared(const fusion::MahonyEkfParams<float>& a, const fusion::MahonyEkfParams<float>& b) {
  const auto& x = a.mahony;
  const auto& y = b.mahony;
  return x.use_magnetometer == y.use_magnetometer &&
         same_bits(x.accel_min_mps2, y.accel_min_mps2) &&
         same_bits(x.accel_max_mps2, y.accel_max_mps2) && same_bits(x.mag_min_uT, y.mag_min_uT) &&
         same_bits(x.mag_max_uT, y.mag_max_uT) && same_bits(x.mag_max_age_s, y.mag_max_age_s) &&
         same_bits(x.declination_rad, y.declination_rad) &&
         same_bits(a.ekf.gravity_mps2, b.ekf.gravity_mps2) &&
         same_bits(a.ekf.gimbal_pitch_rad, b.ekf.gimbal_pitch_rad) &&
         a.ekf_uses_bias_corrected_gyro == b.ekf_uses_bias_corrected_gyro;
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
  for (int i = 1; i < count; ++i)
    if (!same_shared(*params[0], *params[i])) return false;
  return true;
}

std::vector<StreamScore> evaluate_batch(const SensorStream& s,
                                        const std::vector<NodeParams>& params,
                                        const StreamScoreOptions& opt, const MahonyCache* cache) {
  std::vector<StreamScore> out(params.size());
  for (size_t b = 0; b < params.size(); b += lanes::kMaxLanes) {
    const int count = static_cast<int>(std::min<size_t>(lanes::kMaxLanes, params.size() - b));
    bool done[2] = {false, false};
    if (pack_uses_lanes(count, cache != nullptr)) {
      for (int n = 0; n < 2; ++n) {
        const fusion::MahonyEkfParams<float>* p[lanes::kMaxLanes];
        for (int i = 0; i < count; ++i) p[i] = &params[b + static_cast<size_t>(i)][n];
        if (!lanes_apply(s.node[static_cast<size_t>(n)], p, count, opt)) continue;
        std::array<NodeScore, 2> scores[lanes::kMaxLanes];
        lanes::evaluate_node(s, n, p, count, opt, scores);
        for (int i = 0; i < count; ++i) out[b + static_cast<size_t>(i)][n] = scores[i];
        done[n] = true;
      }
    }
    if (done[0] && done[1]) continue;
    for (int i = 0; i < count; ++i) {
      const StreamScore one = evaluate_stream(s, params[b + static_cast<size_t>(i)], opt, cache);
      for (int n = 0; n < 2; ++n)
        if (!done[n]) out[b + static_cast<size_t>(i)][n] = one[n];
    }
  }
  return out;
}

}  // namespace armtwin::experiments::tuning
