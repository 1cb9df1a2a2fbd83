// One experiment run, end to end: the scenario's physics gives truth at 1 kHz; the virtual chips
// turn it into register bytes; the firmware (host build) reads them through its drivers and fuses
// them at 1 kHz; its outputs are scored against the truth of the same tick.
#pragma once

#include "experiments/runner/faults_summary.hpp"
#include "experiments/runner/run_config.hpp"
#include "experiments/scenario/scenario.hpp"
#include "experiments/scoring/metrics.hpp"
#include "experiments/scoring/rig_moves.hpp"
#include "experiments/scoring/tick_score.hpp"

#include <nlohmann/json.hpp>

#include <array>
#include <functional>
#include <string>
#include <vector>

namespace armtwin::experiments {

// Mahony alone; Mahony-EKF (another [fusion] algorithm: its estimate in both).
enum Method { kBefore = 0, kAfter = 1 };
inline constexpr const char* kMethodKeys[2] = {"before", "after"};
inline constexpr const char* kNodeKeys[2] = {"upper_arm", "forearm"};
inline constexpr const char* kAngleKeys[3] = {"roll", "pitch", "yaw"};

struct RunResult {
  std::string name;
  uint64_t seed = 0;
  // The filter both nodes ran ([fusion] algorithm): with "mahony_ekf" before/after are Mahony
  // and the Mahony-EKF, with any other both methods hold that filter's estimate.
  std::string algorithm = "mahony_ekf";
  double duration_s = 0.0;
  int64_t scored_samples = 0;
  Window window;
  std::array<std::array<NodeScore, 2>, 2> node;  // [node][method]
  std::array<RunningStats, 2> truth_pitch;       // [node] the true z-y-x pitch in the window [rad]
  // Elbow flexion and forearm pronation from the master's joint angles, [way][joint]:
  // way 0 = the paper's (Euler-angle differences), 1 = from the relative rotation.
  std::array<std::array<RunningStats, 2>, 2> joint;
  bool joints_scored = false;
  std::vector<RigMove> rig_moves;
  int rig_axis = -1;  // Euler angle the rig turns (0 roll, 1 pitch, 2 yaw), -1 on the arm
  uint64_t host_frames = 0, host_frames_lost = 0, host_crc_errors = 0;
  // Node clocks ([clocks]): each node's frequency error at power-up [ppm] (0 upper arm = master),
  // the slave's sync interval in ticks (0: the first sync only), and the master's estimate of
  // slave time minus the slave's true time at the master's ticks in the scoring window [us].
  std::array<double, 2> clock_ppm{};
  // Worn nodes ([wear]): each node's drawn mounting misalignment, z-y-x angles [rad].
  bool worn = false;
  std::array<std::array<double, 3>, 2> misalignment_rpy_rad{};
  uint32_t sync_every_ticks = 1000;
  RunningStats clock_skew_us;
  // Both nodes' health, the faults injected, the link and overflow counters, and why the run
  // failed (a node without an attitude, no host frames): faults_summary.hpp.
  FaultSummary faults;
  double wall_s = 0.0;

  nlohmann::json to_json() const;  // keys: docs/metrics.md
};

// One tick of a run as the firmware left it: the bone's truth the estimate is scored against,
// the whole simulated system after its step, and the rig's commanded angle (0 on the arm).
struct TickView {
  const sim::TruthSample& truth;
  const firmware::host::SimulatedSystem& system;
  double rig_command_rad = 0.0;
};

struct RunOutputs {
  std::string dir;        // empty: nothing written
  int series_every = 10;  // series.csv keeps every n-th tick (10: 100 Hz)
  bool progress = false;  // a progress bar on stderr
  std::string revision;   // project revision recorded in metrics.json
  // Called on every tick after the system's step, for callers that keep more than the runner
  // scores (record_stream: the sensor stream the tuner replays).
  std::function<void(const TickView&)> on_tick;
};

// A scenario's truth generated once and kept for the runs that differ from it only after the
// truth (sensor seed, wear, disturbances, fusion): each sample as TruthGenerator gives it, so a
// run replaying it is byte-identical to one generating it.
struct RecordedTruth {
  std::vector<std::string> joint_names;
  std::vector<sim::TruthSample> samples;
  std::vector<double> rig_command_rad;  // per sample on the rig, else empty
};
RecordedTruth record_truth(const sim::TruthConfig& config);

// The inputs a loaded scenario's truth is built from, as text: its [truth] and [motion] tables,
// [scenario] duration, the model file and a random motion's seed. Scenarios with the same key
// have the same truth; the seed enters only through a random motion.
std::string truth_key(const Scenario& sc);

// `truth`: the scenario's truth from record_truth(sc.truth); null: generated during the run.
RunResult run_scenario(const Scenario& sc, const RunConfig& rc, const RunOutputs& out,
                       const RecordedTruth* truth = nullptr);

// A stream's statistics in degrees: mean_deg, rms_deg, max_deg, std_deg, samples (docs/metrics.md).
nlohmann::json stats_deg(const RunningStats& s);

// The project revision (git describe of the source tree), or "unknown".
std::string project_revision();

}  // namespace armtwin::experiments
