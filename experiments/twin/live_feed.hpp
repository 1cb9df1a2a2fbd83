// What the live view shows, shared between the threads of a twin session: the receiver publishes
// every accepted frame (a short, bounded lock; old points fall off the end of a fixed-size ring),
// the mirror publishes its latest rendered PNG, and any number of readers (the web server's
// threads) copy out what they need. A slow reader only ever costs itself time: nothing here waits
// on a reader, and the ring never grows.
#pragma once

#include "experiments/twin/ingest.hpp"

#include <cstdint>
#include <memory>
#include <mutex>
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
};

LivePoint to_live_point(const TwinSample& s, int64_t t0_device_us);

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
};

class LiveFeed {
 public:
  explicit LiveFeed(std::size_t capacity = 20000);

  // Receiver side.
  void publish(const TwinSample& s);
  void set_counters(const IngestCounters& c);
  void set_source(const std::string& source);
  void set_running(bool running);
  // Mirror side.
  void publish_image(std::shared_ptr<const std::vector<uint8_t>> png, uint64_t sample_index);

  // Reader side. Points with index > after_index (UINT64_MAX: from the oldest still held),
  // oldest first; at most max_points, the newest ones. Indices are TwinSample::index, which the
  // receiver publishes in order, one point per accepted frame.
  std::vector<LivePoint> points_after(uint64_t after_index, std::size_t max_points) const;
  std::vector<LivePoint> all_points(std::size_t max_points) const;
  bool latest(LivePoint& out) const;  // false before the first frame
  LiveImage image() const;
  LiveStatus status() const;
  std::size_t capacity() const { return ring_.size(); }

 private:
  mutable std::mutex mu_;
  std::vector<LivePoint> ring_;
  uint64_t published_ = 0;   // points published in all
  uint64_t rate_first_ = 0;  // first point of the rate's one-second window
  bool have_t0_ = false;
  int64_t t0_us_ = 0;
  LiveStatus status_;
  LiveImage image_;
};

}  // namespace armtwin::experiments::twin
