// Many parameter sets on one stream: the tuner's batches (grid chunks, Nelder-Mead's speculative
// candidates, sensitivity probes) replayed eight at a time in SIMD lanes (lanes/lane_replay.hpp)
// where the CPU and the parameter sets allow it, one by one otherwise. Either way every score
// equals evaluate_stream's bit for bit, so journals of machines with and without AVX2 merge.
#pragma once

#include "experiments/tuning/sensor_stream.hpp"

#include <array>
#include <vector>

namespace armtwin::experiments::tuning {

// The Mahony-EKF parameter sets of the two nodes of one evaluation: [0] upper arm, [1] forearm.
using FusionPair = std::array<fusion::MahonyEkfParams<float>, 2>;

// True if this CPU runs the AVX2 lanes and ARMTWIN_LANES is not set to 0 (which forces the
// one-by-one replay, for comparisons).
bool lanes_available();

// True if the lanes can replay these parameter sets of one node together: the paper's form of the
// filter (no robust part on), and they differ only in
// kp, ki, integral_limit_rad_s and the EKF's q, r0, r_accel_gain and r_accel_deadzone; the node
// starts initialised; the options ask for no per-angle (Euler) errors.
bool lanes_apply(const StreamNode& nd, const fusion::MahonyEkfParams<float>* const* params,
                 int count, const StreamScoreOptions& opt);

// True if evaluate_batch replays a pack of `count` sets in lanes (given lanes_apply): on AVX2, with
// at least two sets, or six with a Mahony cache (a pack costs the same however few of its lanes are
// used: about 1.8 full replays, or 5.3 replays of the EKF alone on a cache; tuning_bench).
bool pack_uses_lanes(int count, bool cached);

// evaluate_stream(s, params[i], opt, cache) for every i. In lanes, eight sets at a time, where
// pack_uses_lanes; the rest one by one, with the cache.
std::vector<StreamScore> evaluate_batch(const SensorStream& s,
                                        const std::vector<FusionPair>& params,
                                        const StreamScoreOptions& opt,
                                        const MahonyCache* cache = nullptr);

// The batch the benchmarks time (tune-bench, tuning_bench): `count` copies of `base` with the EKF's
// q and r0 and, if vary_mahony, kp and ki scaled per set, so every set's arithmetic differs.
std::vector<FusionPair> benchmark_batch(const FusionPair& base, int count, bool vary_mahony);

}  // namespace armtwin::experiments::tuning
