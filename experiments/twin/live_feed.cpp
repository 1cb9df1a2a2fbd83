#include "experiments/twin/live_feed.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <utility>

namespace armtwin::experiments::twin {

namespace {
constexpr double kRadToDeg = 57.29577951308232;

int64_t steady_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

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

uint64_t DeliveryCounts::expected() const {
  if (expected_frames) return *expected_frames;
  return received == 0 ? 0 : last_seq + 1;
}

uint64_t DeliveryCounts::missing() const {
  const uint64_t e = expected();
  return e > received ? e - received : 0;
}

void DeliveryTally::add(uint16_t seq, int64_t t_device_us) {
  const double period_us = params_.frame_period_s * 1e6;
  if (!have_) {
    have_ = true;
    r_.first_seq = r_.last_seq = seq;
    r_.first_t_device_us = t_device_us;
    r_.received = 1;
    // Frames the device can have sent before this one by its clock (one per period from
    // power-up): room for first_seq + 65536 leaves the number of sequence wraps open.
    const double sendable_before =
        std::floor(static_cast<double>(std::max<int64_t>(t_device_us, 0)) / period_us);
    r_.before_first_exact = static_cast<double>(seq) + 65536.0 > sendable_before;
    last_seq16_ = seq;
    last_t_us_ = t_device_us;
    return;
  }
  const auto step16 = static_cast<uint16_t>(seq - last_seq16_);
  const int64_t dt_us = t_device_us - last_t_us_;
  uint64_t step = step16;
  // An outage longer than half the sequence range: the device clock says how many wraps.
  const double by_clock = static_cast<double>(dt_us) / period_us;
  if (by_clock > 32768.0) {
    const double wraps = std::round((by_clock - static_cast<double>(step16)) / 65536.0);
    step += static_cast<uint64_t>(std::max(wraps, 0.0)) * 65536;
  } else if (step16 >= 32768) {
    step = 0;
  }
  if (step == 0) {
    ++r_.out_of_order;  // a repeat or a step back: the newest forward one stays the reference
    return;
  }
  r_.last_seq += step;
  ++r_.received;
  last_seq16_ = seq;
  last_t_us_ = t_device_us;
}

DeliveryCounts DeliveryTally::counts() const {
  DeliveryCounts d = r_;
  if (d.received == 0) {
    d.first_seq = d.last_seq = 0;
    d.missing_before_first = 0;
  } else {
    d.missing_before_first = d.first_seq;
    d.missing_inside = d.last_seq - d.first_seq + 1 - d.received;
  }
  if (params_.expected_frames > 0) {
    d.expected_frames = params_.expected_frames;
    const uint64_t through_last = d.received == 0 ? 0 : d.last_seq + 1;
    d.missing_after_last =
        params_.expected_frames > through_last ? params_.expected_frames - through_last : 0;
  }
  return d;
}

nlohmann::json delivery_json(const DeliveryCounts& d) {
  using nlohmann::json;
  const auto opt = [](const std::optional<uint64_t>& v) { return v ? json(*v) : json(nullptr); };
  return json{{"received", d.received},
              {"expected", d.expected()},
              {"missing", d.missing()},
              {"missing_before_first", d.missing_before_first},
              {"before_first_exact", d.before_first_exact},
              {"missing_inside", d.missing_inside},
              {"missing_after_last", opt(d.missing_after_last)},
              {"expected_frames", opt(d.expected_frames)},
              {"kernel_drops", opt(d.kernel_drops)},
              {"out_of_order", d.out_of_order},
              {"first_seq", d.first_seq},
              {"last_seq", d.last_seq}};
}

LiveFeed::LiveFeed(std::size_t capacity) : ring_(std::max<std::size_t>(capacity, 1)) {}

void LiveFeed::publish(const TwinSample& s) { publish(s, nullptr); }

void LiveFeed::publish(const TwinSample& s, const FrameTruth* truth) {
  std::lock_guard<std::mutex> lock(mu_);
  if (!have_t0_) {
    t0_us_ = s.t_device_us;
    have_t0_ = true;
  }
  LivePoint p = to_live_point(s, t0_us_);
  if (truth) {
    p.has_truth = true;
    for (int i = 0; i < 4; ++i) {
      p.q_WU_true[i] = static_cast<float>(truth->q_WU[i]);
      p.q_WF_true[i] = static_cast<float>(truth->q_WF[i]);
    }
    p.elbow_flexion_true_deg = static_cast<float>(truth->elbow_flexion_rad * kRadToDeg);
    p.pronation_true_deg = static_cast<float>(truth->pronation_rad * kRadToDeg);
  }
  if (zero_WS_ && !q_align_ && p.t_s >= kAlignAfterS) {
    const float* u = s.frame.q_WU;
    const float* f = s.frame.q_WF;
    q_align_ = twin::heading_alignment(*zero_WS_, Eigen::Quaterniond(u[0], u[1], u[2], u[3]),
                                       Eigen::Quaterniond(f[0], f[1], f[2], f[3]));
  }
  ring_[published_ % ring_.size()] = p;
  ++published_;
  last_publish_ns_ = steady_ns();
  delivery_.add(s.seq, s.t_device_us);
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

void LiveFeed::set_expected_frames(uint64_t n) {
  std::lock_guard<std::mutex> lock(mu_);
  delivery_.set_expected_frames(n);
}

void LiveFeed::set_kernel_drops(std::optional<uint64_t> drops) {
  std::lock_guard<std::mutex> lock(mu_);
  status_.delivery.kernel_drops = drops;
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

std::vector<LivePoint> LiveFeed::points_from(uint64_t first_index, std::size_t max_points) const {
  std::lock_guard<std::mutex> lock(mu_);
  std::vector<LivePoint> out;
  const uint64_t oldest = published_ - std::min<uint64_t>(published_, ring_.size());
  const uint64_t first = std::max(oldest, first_index);
  if (first >= published_) return out;
  const uint64_t end = first + std::min<uint64_t>(published_ - first, max_points);
  out.reserve(static_cast<std::size_t>(end - first));
  for (uint64_t i = first; i < end; ++i) out.push_back(ring_[i % ring_.size()]);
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

void LiveFeed::align_heading(const ZeroPoseSites& zero_WS) {
  std::lock_guard<std::mutex> lock(mu_);
  zero_WS_ = zero_WS;
}

std::optional<Eigen::Quaterniond> LiveFeed::heading_alignment() const {
  std::lock_guard<std::mutex> lock(mu_);
  return q_align_;
}

LiveStatus LiveFeed::status() const {
  std::lock_guard<std::mutex> lock(mu_);
  LiveStatus s = status_;
  const std::optional<uint64_t> kernel_drops = status_.delivery.kernel_drops;
  s.delivery = delivery_.counts();
  s.delivery.kernel_drops = kernel_drops;
  s.align_heading = zero_WS_.has_value();
  if (q_align_) s.heading_alignment_deg = heading_alignment_deg(*q_align_);
  if (published_ > 0) {
    s.frame_age_s = static_cast<double>(steady_ns() - last_publish_ns_) * 1e-9;
    if (*s.frame_age_s > 1.0) s.rate_hz = 0.0;
  }
  return s;
}

}  // namespace armtwin::experiments::twin
