// The twin's front door: bytes from any source (UDP, TCP, serial, file) go in, checked host frames
// come out. The link decoder (firmware/link) finds frames and checks CRC and sequence numbers; on
// top of it the ingest rejects frames whose contents no firmware could have sent (non-finite or
// non-unit quaternions, angles beyond +-2 pi), unwraps the 32-bit device clock, and counts gaps
// in the device time stamps. Single-threaded; the receiver thread owns it.
#pragma once

#include "firmware/link/decoder.hpp"
#include "firmware/link/frames.hpp"
#include "firmware/node/health.hpp"

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace armtwin::experiments::twin {

struct IngestParams {
  double frame_period_s = 2e-3;       // the master's host-frame period (500 Hz) [s]
  double gap_factor = 1.5;            // a time-stamp step above gap_factor * period is a gap [-]
  float max_quat_norm_error = 0.05f;  // |‖q‖ - 1| above this: rejected [-]
};

// One accepted host frame.
struct TwinSample {
  uint64_t index = 0;       // 0, 1, 2, ... over accepted frames
  int64_t rx_ns = 0;        // host receive time of the bytes that completed it [ns]
  uint16_t seq = 0;         // the master's sequence number
  int64_t t_device_us = 0;  // device time stamp, unwrapped across the 32-bit wrap [us]
  firmware::link::HostJointPayload frame;
};

// A host frame's joint angles in models/arm.urdf's sense [rad]. Of the relative rotation
// (firmware/node/joint_angles.hpp), a about the forearm's x is the pronation, b about the hinge y
// is minus the flexion, c the carrying angle; the paper's Euler differences likewise.
struct FrameJointAngles {
  double elbow_flexion_rad = 0, pronation_rad = 0, carrying_rad = 0;
  double elbow_flexion_paper_rad = 0, pronation_paper_rad = 0;
};
FrameJointAngles joint_angles(const firmware::link::HostJointPayload& p);

// One node's health as its accepted host frames reported it (firmware/node/health.hpp): the
// status word of the newest frame, every bit seen, when each was first and last seen.
struct NodeStatus {
  uint32_t status = 0;          // the newest frame's status word
  uint32_t seen = 0;            // every bit any frame carried
  uint16_t fault_events = 0;    // the newest frame's fault-event count (saturates at 65535)
  uint64_t frames_flagged = 0;  // frames whose status word was not 0
  uint64_t frames_invalid = 0;  // frames whose angles for this node were flagged invalid
  uint64_t resets = 0;          // reset_seen raised again, or the fault-event count going back
  // Device time of the first and last frame carrying each bit [us]; -1: never.
  int64_t first_us[firmware::node::kHealthBitCount];
  int64_t last_us[firmware::node::kHealthBitCount];
  NodeStatus() {
    for (int i = 0; i < firmware::node::kHealthBitCount; ++i) first_us[i] = last_us[i] = -1;
  }
};

struct IngestCounters {
  firmware::link::DecoderCounters link;  // frames, garbage, bad headers, CRC, truncated, lost ...
  uint64_t bytes = 0;                    // bytes pushed
  uint64_t accepted = 0;                 // host frames passed to the sink
  uint64_t rejected = 0;                 // CRC-valid host frames with impossible contents
  uint64_t other_types = 0;              // CRC-valid frames of another type (slave frames)
  uint64_t gaps = 0;                     // time-stamp steps above gap_factor * period
  int64_t longest_gap_us = 0;            // largest time-stamp step seen [us]
  uint64_t time_backwards = 0;           // time stamp not after the previous one
  NodeStatus node[2];                    // [0] upper arm (master), [1] forearm (slave)
};

// Names of the bits set in a status word (firmware::node::health_bit_name), in bit order.
std::vector<std::string> status_flag_names(uint32_t status);

class Ingest {
 public:
  using Sink = std::function<void(const TwinSample&)>;

  explicit Ingest(Sink sink, const IngestParams& params = {});
  Ingest(const Ingest&) = delete;
  Ingest& operator=(const Ingest&) = delete;

  // Bytes received at host time rx_ns; the sink is called for each frame completed by them.
  void push(const uint8_t* data, std::size_t n, int64_t rx_ns);
  // End of the stream: a frame still incomplete counts as truncated.
  void finish();

  IngestCounters counters() const;

  // True if a decoded host payload is one the firmware could have sent.
  static bool plausible(const firmware::link::HostJointPayload& p, float max_quat_norm_error);

 private:
  static void on_frame(const firmware::link::DecodedFrame& f, void* self);
  void accept(const firmware::link::DecodedFrame& f);
  void note_status(const TwinSample& s);

  Sink sink_;
  IngestParams params_;
  firmware::link::Decoder decoder_;
  IngestCounters counters_;
  int64_t rx_ns_ = 0;
  bool have_time_ = false;
  uint32_t last_t_us_ = 0;
  int64_t unwrapped_us_ = 0;
};

}  // namespace armtwin::experiments::twin
