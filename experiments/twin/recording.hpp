// A twin recording directory (docs/twin.md):
//   raw.atwr      every received byte with its receive time (raw_log.hpp): the master record
//   frames.csv    every accepted host frame, decoded (columns below)
//   mirror.csv    the MuJoCo arm's pose fitted to the frames, as a truth CSV (sim/truth), 100 Hz
//   stats.json    the ingest's counters: frames, lost, CRC errors, rejected, gaps ...
//   scenario.toml the scenario giving the arm model and node mounts (for render and scoring)
//   metrics.json  written by `armtwin twin-score` against a truth CSV
// frames.csv columns: t_s (device time stamp [s]), rx_s (host receive time [s]), seq, flags,
//   after_ua_qw..qz, after_fa_qw..qz (q_WS after the EKF), before_ua_qw..qz, before_fa_qw..qz
//   (Mahony, from its z-y-x angles), elbow_flexion_deg, pronation_deg, carrying_deg (from the
//   relative rotation), elbow_flexion_paper_deg, pronation_paper_deg (Euler differences).
// The render job reads frames.csv as an estimate CSV (prefix after_ / before_).
#pragma once

#include "experiments/twin/ingest.hpp"

#include <Eigen/Geometry>

#include <array>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

namespace armtwin::experiments::twin {

inline constexpr const char* kRawLogFile = "raw.atwr";
inline constexpr const char* kFramesFile = "frames.csv";
inline constexpr const char* kMirrorFile = "mirror.csv";
inline constexpr const char* kStatsFile = "stats.json";
inline constexpr const char* kScenarioFile = "scenario.toml";

// The files of a session's recording that exist in `dir` (raw.atwr, frames.csv, mirror.csv,
// stats.json, scenario.toml, in that order).
std::vector<std::string> recording_files(const std::string& dir);

// One row of frames.csv.
struct RecordedFrame {
  double t_s = 0.0, rx_s = 0.0;
  uint16_t seq = 0;
  uint8_t flags = 0;
  std::array<Eigen::Quaterniond, 2> q_after_WS, q_before_WS;  // [node]
  FrameJointAngles joint;
};

RecordedFrame to_recorded_frame(const TwinSample& s);

// Streams frames.csv through a temporary file (sim::io::AtomicFile): committed by commit().
class FramesCsvWriter {
 public:
  explicit FramesCsvWriter(const std::string& path);
  ~FramesCsvWriter();
  void write(const TwinSample& s);
  void commit();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Reads frames.csv; errors name the file, line and column.
std::vector<RecordedFrame> read_frames_csv(const std::string& path);

}  // namespace armtwin::experiments::twin
