// What the live view shows, shared between the threads of a twin session: the receiver publishes
// every accepted frame (a short, bounded lock; old points fall off the end of a fixed-size ring),
// the mirror publishes its latest rendered PNG, and any number of readers (the web server's
// threads) copy out what they need. A slow reader only ever costs itself time: nothing here waits
// on a reader, and the ring never grows.
#pragma once

#include "experiments/twin/heading_alignment.hpp"
#include "experiments/twin/ingest.hpp"

#include <nlohmann/json_fwd.hpp>

#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

namespace armtwin::experiments::twin {

// One received frame, in the units a person reads [deg, s].
struct LivePoint {
  uint64_t index = 0;  // TwinSample::index
  uint16_t seq = 0;
  double t_s = 0.0;  // device time since the session's first frame [s]
  // Joint angles from the relative rotation (firmware/node/joint_angles.hpp) [deg]:
  float elbow_flexion_deg = 0, pronation_deg = 0, carrying_deg = 0;
  float elbow_flexion_paper_deg = 0;             // the paper's Euler-difference elbow angle [deg]
  float ua_rpy_deg[3] = {}, fa_rpy_deg[3] = {};  // z-y-x of q_WU / q_WF after the EKF [deg]
  float q_WU[4] = {1, 0, 0, 0}, q_WF[4] = {1, 0, 0, 0};  // the node attitudes as received, w-x-y-z
  uint8_t flags = 0;
  // From a source that knows the truth (the simulated device), at the frame's time: the nodes'
  // true attitudes q_WS (w-x-y-z) and the model's joint angles [deg]. has_truth false otherwise.
  bool has_truth = false;
  float q_WU_true[4] = {1, 0, 0, 0}, q_WF_true[4] = {1, 0, 0, 0};
  float elbow_flexion_true_deg = 0, pronation_true_deg = 0;
};

// The truth at a frame's time, as the simulated device knows it.
struct FrameTruth {
  double q_WU[4] = {1, 0, 0, 0}, q_WF[4] = {1, 0, 0, 0};  // w-x-y-z
  double elbow_flexion_rad = 0, pronation_rad = 0;      // models/arm.urdf's joints
};

LivePoint to_live_point(const TwinSample& s, int64_t t0_device_us);

// Frames the device sent against frames accepted, from the frames' own sequence numbers (16-bit,
// +1 per frame, 0 for the device's first host frame after power-up) and device clock. A loss
// after the last frame received leaves no trace in the frames: it is known only against a count
// of frames sent given from elsewhere (expected_frames), and at the host through the kernel's
// drop counter (UdpSource::kernel_drops).
struct DeliveryParams {
  double frame_period_s = 2e-3;  // the device's host-frame period [s]
  uint64_t expected_frames = 0;  // frames the device sent in all, when known; 0: unknown
};

struct DeliveryCounts {
  uint64_t received = 0;      // frames whose sequence moved forward (the first included)
  uint64_t out_of_order = 0;  // accepted frames whose sequence repeated or went back (not counted)
  uint64_t first_seq = 0;     // sequence of the first frame received, as sent (16 bits)
  uint64_t last_seq = 0;      // of the last, unwrapped from first_seq (may exceed 65535)
  int64_t first_t_device_us = 0;
  // The device numbers its first frame 0, so first_seq frames came before the first received;
  // exact unless the device clock at the first frame leaves room for 65,536 more (a wrap).
  uint64_t missing_before_first = 0;
  bool before_first_exact = true;
  uint64_t missing_inside = 0;                  // holes between the first and the last received
  std::optional<uint64_t> missing_after_last;   // expected_frames - (last_seq + 1); empty: unknown
  std::optional<uint64_t> expected_frames;      // as given
  std::optional<uint64_t> kernel_drops;         // datagrams the host's kernel dropped (UDP)
  // Frames sent up to the last one received (last_seq + 1), or expected_frames when given.
  uint64_t expected() const;
  // expected() - received.
  uint64_t missing() const;
};

class DeliveryTally {
 public:
  explicit DeliveryTally(const DeliveryParams& params = {}) : params_(params) {}
  // One accepted frame: its sequence number and unwrapped device time [us].
  void add(uint16_t seq, int64_t t_device_us);
  DeliveryCounts counts() const;
  void set_expected_frames(uint64_t n) { params_.expected_frames = n; }

 private:
  DeliveryParams params_;
  bool have_ = false;
  uint16_t last_seq16_ = 0;
  int64_t last_t_us_ = 0;
  DeliveryCounts r_;
};

// delivery in stats.json and /api/status (keys: docs/twin.md).
nlohmann::json delivery_json(const DeliveryCounts& d);

struct LiveImage {
  uint64_t id = 0;            // 1, 2, ... (0: none yet)
  uint64_t sample_index = 0;  // the frame it shows
  std::shared_ptr<const std::vector<uint8_t>> png;
};

struct LiveStatus {
  std::string source;  // "udp://127.0.0.1:9750" ...
  IngestCounters counters;
  double rate_hz = 0.0;  // accepted frames per second over the last second of device time
  bool running = true;   // false once the source has ended
  uint64_t images = 0;   // images published
  // Wall time since the last frame was published [s]; empty before the first. The rate is 0
  // once this passes 1 s: no frame came in the last second.
  std::optional<double> frame_age_s;
  DeliveryCounts delivery;
  bool align_heading = false;  // align_heading() was called
  // The turn about the vertical every reader applies to the attitudes it draws [deg]; empty
  // without align_heading() and until the frame kAlignAfterS into the stream came.
  std::optional<double> heading_alignment_deg;
};

class LiveFeed {
 public:
  explicit LiveFeed(std::size_t capacity = 20000);

  // Receiver side.
  void publish(const TwinSample& s);
  // The same with the truth at the frame's time (null: none known).
  void publish(const TwinSample& s, const FrameTruth* truth);
  void set_counters(const IngestCounters& c);
  void set_source(const std::string& source);
  void set_running(bool running);
  void set_expected_frames(uint64_t n);
  void set_kernel_drops(std::optional<uint64_t> drops);
  // `--align-heading`: the first point published kAlignAfterS or more into the stream is taken
  // as the wearer holding the model's zero pose (heading_alignment.hpp), and its turn is kept
  // for every reader that draws the arm. Call before the first publish().
  void align_heading(const ZeroPoseSites& zero_WS);
  // Mirror side.
  void publish_image(std::shared_ptr<const std::vector<uint8_t>> png, uint64_t sample_index);

  // Reader side. Points with index > after_index (UINT64_MAX: from the oldest still held),
  // oldest first; at most max_points, the newest ones. Indices are TwinSample::index, which the
  // receiver publishes in order, one point per accepted frame.
  std::vector<LivePoint> points_after(uint64_t after_index, std::size_t max_points) const;
  std::vector<LivePoint> all_points(std::size_t max_points) const;
  // Points with index >= first_index (the oldest held when that one is gone), oldest first; at
  // most max_points, the oldest ones: a reader pages through everything held in order.
  std::vector<LivePoint> points_from(uint64_t first_index, std::size_t max_points) const;
  bool latest(LivePoint& out) const;  // false before the first frame
  LiveImage image() const;
  LiveStatus status() const;
  // The turn from align_heading(), once known.
  std::optional<Eigen::Quaterniond> heading_alignment() const;
  std::size_t capacity() const { return ring_.size(); }

 private:
  mutable std::mutex mu_;
  std::vector<LivePoint> ring_;
  uint64_t published_ = 0;   // points published in all
  uint64_t rate_first_ = 0;  // first point of the rate's one-second window
  bool have_t0_ = false;
  int64_t t0_us_ = 0;
  int64_t last_publish_ns_ = 0;  // steady clock
  DeliveryTally delivery_;
  std::optional<ZeroPoseSites> zero_WS_;       // set by align_heading()
  std::optional<Eigen::Quaterniond> q_align_;  // found from the zero pose
  LiveStatus status_;
  LiveImage image_;
};

}  // namespace armtwin::experiments::twin
