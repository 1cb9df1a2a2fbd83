// One experiment run, end to end: the scenario's physics gives truth at 1 kHz; the virtual chips
// turn it into register bytes; the firmware (host build) reads them through its drivers and fuses
// them at 1 kHz; its outputs are scored against the truth of the same tick.
#pragma once

#include "experiments/runner/run_config.hpp"
#include "experiments/scenario/scenario.hpp"
#include "experiments/scoring/metrics.hpp"

#include <nlohmann/json.hpp>

#include <array>
#include <string>
#include <vector>

namespace armtwin::experiments {

// Mahony alone; Mahony-EKF (another [fusion] algorithm: its estimate in both).
enum Method { kBefore = 0, kAfter = 1 };
inline constexpr const char* kMethodKeys[2] = {"before", "after"};
inline constexpr const char* kNodeKeys[2] = {"upper_arm", "forearm"};
inline constexpr const char* kAngleKeys[3] = {"roll", "pitch", "yaw"};

// Errors of one node's estimate by one method, in rad.
struct NodeScore {
  std::array<RunningStats, 3> rpy;  // estimate - truth per Euler angle, wrapped to +-pi
  std::array<DriftFit, 3> drift;    // slope of those errors
  RunningStats total, heading, inclination;
};

// One commanded rig move and how each estimate followed it.
struct RigMove {
  double t_start_s = 0.0, t_end_s = 0.0;  // commanded motion
  double from_rad = 0.0, to_rad = 0.0;    // commanded angle
  double truth_overshoot_rad = 0.0;       // the platform's own overshoot
  std::array<std::array<StepResponse, 2>, 2>
      est{};  // [node][method], relative to the true final angle
};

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
  // Elbow flexion and forearm pronation from the master's joint angles, [way][joint]:
  // way 0 = the paper's (Euler-angle differences), 1 = from the relative rotation.
  std::array<std::array<RunningStats, 2>, 2> joint;
  bool joints_scored = false;
  std::vector<RigMove> rig_moves;
  int rig_axis = -1;  // Euler angle the rig turns (0 roll, 1 pitch, 2 yaw), -1 on the arm
  uint64_t host_frames = 0, host_frames_lost = 0, host_crc_errors = 0;
  double wall_s = 0.0;

  nlohmann::json to_json() const;  // keys: docs/metrics.md
};

struct RunOutputs {
  std::string dir;        // empty: nothing written
  int series_every = 10;  // series.csv keeps every n-th tick (10: 100 Hz)
  bool progress = false;  // a progress bar on stderr
  std::string revision;   // project revision recorded in metrics.json
};

RunResult run_scenario(const Scenario& sc, const RunConfig& rc, const RunOutputs& out);

// The paper's z-y-x Euler angles (roll, pitch, yaw) [rad] as q_WS.
Eigen::Quaterniond from_rpy(const float rpy[3]);
// A stream's statistics in degrees: mean_deg, rms_deg, max_deg, std_deg, samples (docs/metrics.md).
nlohmann::json stats_deg(const RunningStats& s);

// The project revision (git describe of the source tree), or "unknown".
std::string project_revision();

}  // namespace armtwin::experiments
