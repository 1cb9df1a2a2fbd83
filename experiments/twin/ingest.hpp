// The twin's front door: bytes from any source (UDP, TCP, serial, file) go in, checked host frames
// come out. The link decoder (firmware/link) finds frames and checks CRC and sequence numbers; on
// top of it the ingest rejects frames whose contents no firmware could have sent (non-finite or
// non-unit quaternions, angles beyond +-2 pi), unwraps the 32-bit device clock, and counts gaps
// in the device time stamps. Single-threaded; the receiver thread owns it.
#pragma once

#include "firmware/link/decoder.hpp"
#include "firmware/link/frames.hpp"

#include <cstddef>
#include <cstdint>
#include <functional>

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

struct IngestCounters {
  firmware::link::DecoderCounters link;  // frames, garbage, bad headers, CRC, truncated, lost ...
  uint64_t bytes = 0;                    // bytes pushed
  uint64_t accepted = 0;                 // host frames passed to the sink
  uint64_t rejected = 0;                 // CRC-valid host frames with impossible contents
  uint64_t other_types = 0;              // CRC-valid frames of another type (slave frames)
  uint64_t gaps = 0;                     // time-stamp steps above gap_factor * period
  int64_t longest_gap_us = 0;            // largest time-stamp step seen [us]
  uint64_t time_backwards = 0;           // time stamp not after the previous one
};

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
