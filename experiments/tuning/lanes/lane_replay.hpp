// Replay of one node of a sensor stream for up to eight parameter sets at once, one per SIMD lane:
// the Mahony-EKF of fusion/ and the runner's scoring, operation for operation, so every lane's
// scores equal evaluate_stream's for its parameters bit for bit. Built for AVX2 (lane_replay.cpp);
// experiments/tuning/batch_eval.hpp decides when the lanes apply and calls this.
#pragma once

#include "experiments/tuning/sensor_stream.hpp"

#include <array>

namespace armtwin::experiments::tuning::lanes {

inline constexpr int kMaxLanes = 8;

// Scores of `count` (1..8) parameter sets on node `node` of `s`, into out[i] ([method]).
// Precondition: tuning::lanes_apply(...) and the CPU has AVX2 (batch_eval.hpp checks both).
void evaluate_node(const SensorStream& s, int node,
                   const fusion::MahonyEkfParams<float>* const* params, int count,
                   const StreamScoreOptions& opt, std::array<NodeScore, 2>* out);

}  // namespace armtwin::experiments::tuning::lanes
