#include "experiments/twin/live_feed.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace armtwin::experiments::twin {

namespace {
constexpr double kRadToDeg = 57.29577951308232;

// z-y-x (roll, pitch, yaw) of a w-x-y-z quaternion [deg].
void rpy_deg(const float* q, float* out) {
  const double w = q[0], x = q[1], y = q[2], z = q[3];
  const double sp = std::clamp(2.0 * (w * y - z * x), -1.0, 1.0);
  out[0] = static_cast<float>(std::atan2(2.0 * (w * x + y * z), 1.0 - 2.0 * (x * x + y * y)) *
                              kRadToDeg);
  out[1] = static_cast<float>(std::asin(sp) * kRadToDeg);
  out[2] = static_cast<float>(std::atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z)) *
                              kRadToDeg);
}
}  // namespace

LivePoint to_live_point(const TwinSample& s, int64_t t0_device_us) {
  LivePoint p;
  p.index = s.index;
  p.seq = s.seq;
  p.t_s = static_cast<double>(s.t_device_us - t0_device_us) * 1e-6;
  const auto& f = s.frame;
  const FrameJointAngles j = joint_angles(f);
  p.pronation_deg = static_cast<float>(j.pronation_rad * kRadToDeg);
  p.elbow_flexion_deg = static_cast<float>(j.elbow_flexion_rad * kRadToDeg);
  p.carrying_deg = static_cast<float>(j.carrying_rad * kRadToDeg);
  p.elbow_flexion_paper_deg = static_cast<float>(j.elbow_flexion_paper_rad * kRadToDeg);
  for (int i = 0; i < 4; ++i) {
    p.q_WU[i] = f.q_WU[i];
    p.q_WF[i] = f.q_WF[i];
  }
  rpy_deg(f.q_WU, p.ua_rpy_deg);
  rpy_deg(f.q_WF, p.fa_rpy_deg);
  p.flags = f.flags;
  return p;
}

LiveFeed::LiveFeed(std::size_t capacity) : ring_(std::max<std::size_t>(capacity, 1)) {}

void LiveFeed::publish(const TwinSample& s) {
  std::lock_guard<std::mutex> lock(mu_);
  if (!have_t0_) {
    t0_us_ = s.t_device_us;
    have_t0_ = true;
  }
  const LivePoint p = to_live_point(s, t0_us_);
  ring_[published_ % ring_.size()] = p;
  ++published_;
  // Rate over the last second of device time still held in the ring: the window's first point
  // only moves forward, so this is O(1) per frame on average.
  const uint64_t oldest = published_ - std::min<uint64_t>(published_, ring_.size());
  if (rate_first_ < oldest) rate_first_ = oldest;
  while (rate_first_ + 1 < published_ && p.t_s - ring_[rate_first_ % ring_.size()].t_s > 1.0)
    ++rate_first_;
  const double t_first = ring_[rate_first_ % ring_.size()].t_s;
  const uint64_t n = published_ - rate_first_;
  status_.rate_hz = p.t_s > t_first ? static_cast<double>(n - 1) / (p.t_s - t_first) : 0.0;
}

void LiveFeed::set_counters(const IngestCounters& c) {
  std::lock_guard<std::mutex> lock(mu_);
  status_.counters = c;
}

void LiveFeed::set_source(const std::string& source) {
  std::lock_guard<std::mutex> lock(mu_);
  status_.source = source;
}

void LiveFeed::set_running(bool running) {
  std::lock_guard<std::mutex> lock(mu_);
  status_.running = running;
}

void LiveFeed::publish_image(std::shared_ptr<const std::vector<uint8_t>> png,
                             uint64_t sample_index) {
  std::lock_guard<std::mutex> lock(mu_);
  image_.png = std::move(png);
  image_.sample_index = sample_index;
  ++image_.id;
  status_.images = image_.id;
}

std::vector<LivePoint> LiveFeed::points_after(uint64_t after_index, std::size_t max_points) const {
  std::lock_guard<std::mutex> lock(mu_);
  std::vector<LivePoint> out;
  if (published_ == 0) return out;
  const uint64_t held = std::min<uint64_t>(published_, ring_.size());
  const uint64_t oldest = published_ - held;  // sample index of the oldest point held
  uint64_t first = after_index == UINT64_MAX ? oldest : std::max(oldest, after_index + 1);
  if (first >= published_) return out;
  if (published_ - first > max_points) first = published_ - max_points;
  out.reserve(static_cast<std::size_t>(published_ - first));
  for (uint64_t i = first; i < published_; ++i) out.push_back(ring_[i % ring_.size()]);
  return out;
}

std::vector<LivePoint> LiveFeed::all_points(std::size_t max_points) const {
  return points_after(UINT64_MAX, max_points);
}

bool LiveFeed::latest(LivePoint& out) const {
  std::lock_guard<std::mutex> lock(mu_);
  if (published_ == 0) return false;
  out = ring_[(published_ - 1) % ring_.size()];
  return true;
}

LiveImage LiveFeed::image() const {
  std::lock_guard<std::mutex> lock(mu_);
  return image_;
}

LiveStatus LiveFeed::status() const {
  std::lock_guard<std::mutex> lock(mu_);
  return status_;
}

}  // namespace armtwin::experiments::twin
