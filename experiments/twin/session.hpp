// One twin session: every chunk of bytes a source delivers goes, in this order, into the raw log
// (so nothing received is ever lost), the ingest (decode, check, count), frames.csv and the live
// feed. All of it runs on the receiver's thread and none of it waits on a viewer. finish() closes
// the recording: stats.json, the scenario, and mirror.csv (the MuJoCo arm fitted to the frames).
#pragma once

#include "experiments/twin/heading_alignment.hpp"
#include "experiments/twin/ingest.hpp"
#include "experiments/twin/live_feed.hpp"
#include "experiments/twin/raw_log.hpp"
#include "experiments/twin/recording.hpp"

#include <nlohmann/json.hpp>

#include <functional>
#include <memory>
#include <optional>
#include <string>

namespace armtwin::experiments::twin {

struct SessionParams {
  std::string out_dir;        // the recording directory; empty: record nothing
  std::string scenario_path;  // arm model and node mounts, copied to scenario.toml; empty: none
  std::string source;         // description for stats.json ("udp://127.0.0.1:9750" ...)
  IngestParams ingest;
  int mirror_every = 5;        // mirror.csv keeps every n-th frame (5: 100 Hz of a 500 Hz stream)
  bool align_heading = false;  // mirror.csv: turn the wearer to face the model's way, taking the
                               // frame kAlignAfterS into the stream as the model's zero pose
  // A truth CSV of the run (`armtwin device -o`): each frame goes to the live feed with the truth
  // sample nearest its device time (truth_match.hpp); empty: none.
  std::string truth_csv;
};

class TruthMatcher;

class Session {
 public:
  Session(const SessionParams& params, LiveFeed* feed);  // feed may be null
  ~Session();
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;

  void on_bytes(const uint8_t* data, std::size_t n, int64_t rx_ns);
  // Called for every accepted frame (tests, the CLI's progress line); set before the first bytes.
  void on_sample(std::function<void(const TwinSample&)> cb) { on_sample_ = std::move(cb); }

  // Ends the stream and writes the recording's remaining files. Safe to call once.
  IngestCounters finish();
  IngestCounters counters() const { return ingest_.counters(); }
  // Accepted frames that found a sample of SessionParams::truth_csv.
  uint64_t frames_with_truth() const { return frames_with_truth_; }
  // Why the truth stopped during the session (its file failed to read on); empty if it did not.
  const std::string& truth_error() const { return truth_error_; }
  const std::string& out_dir() const { return params_.out_dir; }

 private:
  void accept(const TwinSample& s);

  SessionParams params_;
  LiveFeed* feed_;
  Ingest ingest_;
  std::optional<RawLogWriter> raw_;
  std::optional<FramesCsvWriter> frames_;
  std::function<void(const TwinSample&)> on_sample_;
  std::unique_ptr<TruthMatcher> truth_;
  uint64_t frames_with_truth_ = 0;
  std::string truth_error_;
  int64_t last_rx_ns_ = 0;
  int64_t last_counters_ns_ = 0;
  bool finished_ = false;
};

// A directory for a new recording: out/twin/session-<local date>-<time>, with -2, -3 ... appended
// when one of that name exists (two sessions started in the same second).
std::string new_session_dir();

// Both nodes' health as the frames reported it (keys: docs/twin.md), for stats.json and
// /api/status: {"upper": {...}, "forearm": {...}}, each with "flags" (the newest status word's
// bit names), "seen" (every bit any frame carried), "status_word", "fault_events", "resets",
// "frames_flagged", "frames_invalid" and "since" {bit name: {"first_s", "last_s"}} (device time).
nlohmann::json node_status_json(const IngestCounters& c);

// The stats.json of a session's counters (keys: docs/twin.md).
nlohmann::json stats_json(const IngestCounters& c, const std::string& source, uint64_t raw_bytes,
                          double duration_s);

struct MirrorCsvResult {
  int64_t rows = 0;
  double heading_alignment_deg = 0.0;  // the turn applied (0 without align_heading)
};

// Fits the MuJoCo arm of <dir>/scenario.toml (the default arm when absent) to <dir>/frames.csv
// and writes <dir>/mirror.csv (nothing for a rig scenario). Throws naming the file on bad input.
MirrorCsvResult write_mirror_csv(const std::string& dir, int every_n_frames,
                                 bool align_heading = false);

}  // namespace armtwin::experiments::twin
