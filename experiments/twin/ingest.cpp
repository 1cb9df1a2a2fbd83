#include "experiments/twin/ingest.hpp"

#include <cmath>
#include <utility>

namespace armtwin::experiments::twin {

namespace link = firmware::link;

Ingest::Ingest(Sink sink, const IngestParams& params)
    : sink_(std::move(sink)), params_(params), decoder_(&Ingest::on_frame, this) {}

void Ingest::push(const uint8_t* data, std::size_t n, int64_t rx_ns) {
  rx_ns_ = rx_ns;
  counters_.bytes += n;
  decoder_.push(data, n);
}

void Ingest::finish() {
  decoder_.finish();
}

IngestCounters Ingest::counters() const {
  IngestCounters c = counters_;
  c.link = decoder_.counters();
  return c;
}

FrameJointAngles joint_angles(const link::HostJointPayload& p) {
  FrameJointAngles j;
  j.pronation_rad = p.joint_relative[0];
  j.elbow_flexion_rad = -p.joint_relative[1];
  j.carrying_rad = p.joint_relative[2];
  j.pronation_paper_rad = p.joint_paper[0];
  j.elbow_flexion_paper_rad = -p.joint_paper[1];
  return j;
}

bool Ingest::plausible(const link::HostJointPayload& p, float max_quat_norm_error) {
  for (const float* q : {p.q_WU, p.q_WF}) {
    float n2 = 0.0f;
    for (int i = 0; i < 4; ++i) {
      if (!std::isfinite(q[i])) return false;
      n2 += q[i] * q[i];
    }
    if (!(std::fabs(std::sqrt(n2) - 1.0f) <= max_quat_norm_error)) return false;
  }
  constexpr float kTwoPi = 6.2831855f;
  for (const float* a : {p.rpy_before_U, p.rpy_before_F, p.joint_paper, p.joint_relative})
    for (int i = 0; i < 3; ++i)
      if (!(std::fabs(a[i]) <= kTwoPi)) return false;  // also false for NaN
  return true;
}

std::vector<std::string> status_flag_names(uint32_t status) {
  std::vector<std::string> names;
  for (int i = 0; i < firmware::node::kHealthBitCount; ++i)
    if (status & (1u << i)) names.emplace_back(firmware::node::health_bit_name(i));
  return names;
}

void Ingest::note_status(const TwinSample& s) {
  namespace node = firmware::node;
  const link::HostJointPayload& p = s.frame;
  const uint32_t words[2] = {p.status_U, p.status_F};
  const uint16_t events[2] = {p.fault_events_U, p.fault_events_F};
  const bool invalid[2] = {(p.flags & link::kFlagAttitudeInvalid) != 0,
                           (p.flags & link::kFlagSlaveAttitudeInvalid) != 0};
  const uint32_t reset = node::health_mask(node::HealthBit::kResetSeen);
  for (int n = 0; n < 2; ++n) {
    NodeStatus& st = counters_.node[n];
    const bool first = s.index == 0;
    // A node that booted again: reset_seen comes on, or its event count starts lower.
    if (!first && (((words[n] & reset) && !(st.status & reset)) || events[n] < st.fault_events))
      ++st.resets;
    st.status = words[n];
    st.seen |= words[n];
    st.fault_events = events[n];
    if (words[n] != 0) ++st.frames_flagged;
    if (invalid[n]) ++st.frames_invalid;
    for (int i = 0; i < node::kHealthBitCount; ++i) {
      if (!(words[n] & (1u << i))) continue;
      if (st.first_us[i] < 0) st.first_us[i] = s.t_device_us;
      st.last_us[i] = s.t_device_us;
    }
  }
}

void Ingest::on_frame(const link::DecodedFrame& f, void* self) {
  static_cast<Ingest*>(self)->accept(f);
}

void Ingest::accept(const link::DecodedFrame& f) {
  if (f.header.type != link::FrameType::kHostJoint) {
    ++counters_.other_types;
    return;
  }
  TwinSample s;
  link::parse(f.payload, s.frame);
  if (!plausible(s.frame, params_.max_quat_norm_error)) {
    ++counters_.rejected;
    return;
  }
  // Unwrap the device clock: steps are taken modulo 2^32, read as signed.
  if (have_time_) {
    const int32_t step_us = static_cast<int32_t>(f.header.t_us - last_t_us_);
    if (step_us <= 0) {
      ++counters_.time_backwards;
    } else {
      if (step_us > counters_.longest_gap_us) counters_.longest_gap_us = step_us;
      if (static_cast<double>(step_us) > params_.gap_factor * params_.frame_period_s * 1e6)
        ++counters_.gaps;
    }
    unwrapped_us_ += step_us;
  } else {
    unwrapped_us_ = f.header.t_us;
    have_time_ = true;
  }
  last_t_us_ = f.header.t_us;
  s.index = counters_.accepted++;
  s.rx_ns = rx_ns_;
  s.seq = f.header.seq;
  s.t_device_us = unwrapped_us_;
  note_status(s);
  if (sink_) sink_(s);
}

}  // namespace armtwin::experiments::twin
