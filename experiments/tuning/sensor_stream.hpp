// A recorded sensor stream: per node and per 1 kHz tick, the calibrated sample the firmware's
// fusion saw (gyro bias removed), with the truth of the same tick. Replaying it through
// fusion::MahonyEkf<float> with other gains reproduces what the firmware would have estimated,
// without the physics, the chips or the drivers (the tuner's inner loop). Format: docs/tuning.md.
#pragma once

#include "experiments/runner/run_config.hpp"
#include "experiments/runner/runner.hpp"
#include "fusion/mahony_ekf.hpp"

#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace armtwin::experiments {

// One node's sample of one tick.
struct StreamTick {
  enum Flags : uint8_t {
    kRunning = 1,  // the node was in NodePhase::kRunning after the tick (the runner scores it)
    kUpdated = 2,  // the tick ran a fusion update with the sample below
    kMagFresh = 4  // m_S arrived this tick
  };
  float omega_S[3] = {};  // [rad/s], zero drift removed
  float f_S[3] = {};      // [m/s^2]
  float m_S[3] = {};      // last magnetometer sample [uT]
  uint8_t flags = 0;
};

// One node's truth of one tick.
struct StreamTruth {
  double q_WS[4] = {1, 0, 0, 0};  // w x y z
  double rpy_rad[3] = {};         // z-y-x Euler angles of q_WS
};

struct StreamNode {
  fusion::MahonyEkfParams<float> params{};  // what the node's fusion ran with (6-axis if no mag)
  float dt_s = 0.001f;                      // the firmware's nominal period [s]
  int64_t start_tick = -1;  // tick on which calibration ended (the level start), -1: never
  fusion::MahonyEkfState<float> start_state{};  // the fusion state right after the level start
  std::vector<StreamTick> ticks;
  std::vector<StreamTruth> truth;
};

struct SensorStream {
  std::string scenario;  // scenario name
  uint64_t seed = 0;
  Window window;                   // the scenario's scoring window
  std::vector<double> t_s;         // time of each tick (truth clock) [s]
  std::array<StreamNode, 2> node;  // index sim::Node
  // The rig's commanded and true shaft angle per tick [rad] and the Euler angle it turns (0 roll,
  // 1 pitch, 2 yaw); empty and -1 on the arm.
  std::vector<double> rig_command_rad, rig_angle_rad;
  int rig_axis = -1;
  size_t ticks() const { return t_s.size(); }
};

// Records the stream of one run_scenario run: give on_tick() to RunOutputs::on_tick, run, take().
// Throws ScenarioError for a scenario whose nodes run another filter than the Mahony-EKF (the
// stream holds only its parameters and state).
class StreamRecorder {
 public:
  StreamRecorder(const Scenario& sc, const RunConfig& rc);
  std::function<void(const TickView&)> on_tick();  // keeps a pointer to this recorder
  SensorStream take();

 private:
  SensorStream out_;
  bool rig_ = false;
};

// Runs the scenario through run_scenario (physics or a stored truth, worn nodes, disturbances,
// chips, firmware) and records the stream of every tick; a run that failed (docs/faults.md)
// throws std::runtime_error with its reason.
SensorStream record_stream(const Scenario& sc, const RunConfig& rc,
                           const RecordedTruth* truth = nullptr);

// Binary file, little-endian (docs/tuning.md "Stream file"); save writes via temp file + rename.
void save_stream(const SensorStream& s, const std::string& path);
SensorStream load_stream(const std::string& path);  // throws std::runtime_error naming the file

// What to score; everything off that an objective does not need makes an evaluation cheaper.
struct StreamScoreOptions {
  bool method[2] = {true, true};  // kBefore, kAfter
  bool euler = true;              // per-angle errors and drift
  bool quaternion = true;         // total, heading, inclination
  int score_every = 1;  // score only ticks k with k % score_every == 0 (1: all, as the runner)
};

using StreamScore = std::array<std::array<NodeScore, 2>, 2>;  // [node][method], as RunResult::node

// One node's estimates after a replayed fusion update, as NodeCore::output() holds them.
struct ReplayOutput {
  float rpy_rad[2][3] = {};              // [method] z-y-x Euler angles: Mahony, Mahony-EKF
  float q_before_WS[4] = {1, 0, 0, 0};  // Mahony's quaternion (w x y z)
};

// True if a and b agree bit for bit in every Mahony parameter but the gains (kp, ki,
// integral_limit_rad_s) and in the EKF's gyro input: what a Mahony run depends on besides its
// gains (fusion::FieldRole::kMahonySetup).
bool same_mahony_setup(const fusion::MahonyEkfParams<float>& a,
                       const fusion::MahonyEkfParams<float>& b);
// The same and the EKF's shared fields (FieldRole::kEkfShared): what the SIMD lanes share.
bool same_shared_setup(const fusion::MahonyEkfParams<float>& a,
                       const fusion::MahonyEkfParams<float>& b);

// Mahony's half of a replay, computed once. Mahony's outputs depend on none of the EKF's
// parameters (q, r0, r_accel_gain, r_accel_deadzone, p0, gimbal band), so while only those vary
// every full evaluation recomputes the same Mahony run. The cache holds, per node and tick, what
// MahonyEkf::update feeds its EKF (Mahony's Euler angles z and the gyro sample the EKF predicts
// with) and Mahony's own outputs; evaluate_stream with it runs only the EKF and gives the scores
// of the full replay bit for bit (tests/experiments/tuning/sensor_stream_test.cpp).
class MahonyCache {
 public:
  // Runs Mahony over `s` per node with params[n].mahony (and params[n].ekf_uses_bias_corrected_gyro
  // for the EKF's gyro input); the EKF parameters in `params` are not used. Keeps a reference to
  // `s`, which must outlive the cache. About 40 bytes per node and tick.
  MahonyCache(const SensorStream& s, const std::array<fusion::MahonyEkfParams<float>, 2>& params);

  // True if `params` have exactly (bit for bit) the Mahony part this cache was made with.
  bool matches(const std::array<fusion::MahonyEkfParams<float>, 2>& params) const;
  const SensorStream& stream() const { return *stream_; }
  const fusion::MahonyEkfParams<float>& params(int node) const {
    return params_[static_cast<size_t>(node)];
  }

  // One node's tick after its fusion update (only ticks with StreamTick::kUpdated are filled).
  struct Tick {
    float z_rad[3] = {};      // MahonyEkf::eulerBefore(): Mahony's Euler angles, the EKF's z
    float omega_ekf[3] = {};  // the gyro sample the EKF predicts with [rad/s]
    float q_WS[4] = {1, 0, 0, 0};  // Mahony's quaternion (w x y z)
    uint8_t ekf_runs = 0;          // 1: Mahony was initialised, so the EKF ran this tick
    uint8_t tilt_rejected = 0;     // Mahony::lastAccelRejected(), the EKF's R scale on tilt
    uint8_t heading_rejected = 0;  // Mahony::lastMagRejected(), on yaw
  };
  const std::vector<Tick>& ticks(int node) const { return ticks_[static_cast<size_t>(node)]; }

 private:
  const SensorStream* stream_;
  std::array<fusion::MahonyEkfParams<float>, 2> params_;
  std::array<std::vector<Tick>, 2> ticks_;
};

// Replays the stream through the fusion with `params` per node (as NodeCore::update runs it) and
// scores it exactly as run_scenario does: the same ticks, window and error definitions, so with
// the recorded params it equals run_scenario's RunResult::node bit for bit.
// With a MahonyCache of this stream whose Mahony parameters are those of `params`, only the EKF
// runs (the same scores); a cache of another stream or other Mahony parameters throws
// std::invalid_argument.
StreamScore evaluate_stream(const SensorStream& s,
                            const std::array<fusion::MahonyEkfParams<float>, 2>& params,
                            const StreamScoreOptions& opt = {},
                            const MahonyCache* cache = nullptr);

// The replay evaluate_stream scores, tick by tick: calls on_tick(k, output) for node `node` on
// every tick the fusion updated while running, in order, whatever the window: the ticks the
// runner scores, except a faulted node's held ticks, which carry no sample to replay. With a
// cache (of this stream and these Mahony parameters, else std::invalid_argument) only the EKF runs.
void replay_stream(const SensorStream& s, int node, const fusion::MahonyEkfParams<float>& params,
                   const std::function<void(size_t k, const ReplayOutput& out)>& on_tick,
                   const MahonyCache* cache = nullptr);

}  // namespace armtwin::experiments
