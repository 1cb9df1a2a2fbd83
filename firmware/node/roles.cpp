#include "firmware/node/roles.hpp"

namespace armtwin::firmware::node {

namespace {
fusion::EulerAngles<float> euler(const float* rpy) {
  return fusion::EulerAngles<float>{rpy[0], rpy[1], rpy[2]};
}

// A u32 time stamp [us] extended to 64 bits next to the previous one (wraps after 71.6 min).
int64_t unwrap_us(uint32_t stamp, int64_t previous) {
  if (previous < 0) return stamp;
  const int32_t step = static_cast<int32_t>(stamp - static_cast<uint32_t>(previous));
  return previous + step;
}
}  // namespace

void SlaveClockEstimate::add(int64_t t_master_us, int64_t t_slave_us) {
  t_master_us_[head_] = t_master_us;
  t_slave_us_[head_] = t_slave_us;
  head_ = (head_ + 1) % kWindow;
  if (n_ < kWindow) ++n_;
  ++count_;
  t_new_us_ = t_master_us;
  offset_us_ = static_cast<double>(t_slave_us - t_master_us);
  const int oldest = (head_ - n_ + kWindow) % kWindow;
  const int64_t span_us = t_master_us - t_master_us_[oldest];
  if (n_ < 2 || span_us <= 0) {
    rate_ = 0.0;
    return;
  }
  const double o_old = static_cast<double>(t_slave_us_[oldest] - t_master_us_[oldest]);
  rate_ = (offset_us_ - o_old) / static_cast<double>(span_us);
}

double SlaveClockEstimate::slave_at_master_us(int64_t t_master_us) const {
  const double dt = static_cast<double>(t_master_us - t_new_us_);
  return static_cast<double>(t_master_us) + offset_us_ + rate_ * dt;
}

double SlaveClockEstimate::master_at_slave_us(int64_t t_slave_us) const {
  // t_slave - t_new = (t - t_new) * (1 + rate) + offset, solved for t.
  const double ds = static_cast<double>(t_slave_us - t_new_us_) - offset_us_;
  return static_cast<double>(t_new_us_) + ds / (1.0 + rate_);
}

void SlaveNode::send(const uint8_t* data, std::size_t n) {
  const std::size_t k = uart_.send(data, n);
  link_.bytes_dropped += static_cast<uint32_t>(n - k);
  ++link_.frames_sent;
}

drivers::Status SlaveNode::power_up(uint32_t boots_before) {
  // All state from scratch, as after a reset of the chip.
  run_ticks_ = 0;
  seq_euler_ = seq_sync_ = 0;
  sync_count_ = 0;
  sending_ = false;
  link_ = LinkCounters{};
  return core_.power_up(boots_before);
}

void SlaveNode::tick(uint32_t tick, uint64_t t_us) {
  core_.tick(tick, t_us);
  // Once sending (after calibration, or at once without an IMU), every tick: a held or
  // recalibrating node still reports.
  const NodePhase ph = core_.phase();
  if (ph == NodePhase::kRunning || ph == NodePhase::kFault) sending_ = true;
  if (!sending_) return;
  uint8_t buf[link::kMaxFrameBytes];
  const uint32_t t32 = static_cast<uint32_t>(t_us);
  const bool sync =
      params_.sync_every_ticks == 0 ? run_ticks_ == 0 : run_ticks_ % params_.sync_every_ticks == 0;
  if (sync) {
    link::SlaveSyncPayload s{sync_count_++, tick};
    send(buf, link::encode({link::FrameType::kSlaveSync, seq_sync_++, t32}, s, buf));
  }
  if (run_ticks_ % kEulerEveryTicks == 0) {
    const NodeOutput& o = core_.output();
    link::SlaveEulerPayload p;
    for (int i = 0; i < 3; ++i) {
      p.rpy_after[i] = o.rpy_after[i];
      p.rpy_before[i] = o.rpy_before[i];
    }
    p.flags = static_cast<uint8_t>((o.mag_used ? link::kFlagMagValid : 0) |
                                   (o.valid ? 0 : link::kFlagAttitudeInvalid));
    p.status = core_.status_word();
    p.fault_events = fault_events(core_.health().counters());
    send(buf, link::encode({link::FrameType::kSlaveEuler, seq_euler_++, t32}, p, buf));
  }
  ++run_ticks_;
}

MasterNode::MasterNode(NodeCore& core, hal::Uart& from_slave, hal::Uart& to_host,
                       const MasterParams& params)
    : core_(core),
      from_slave_(from_slave),
      to_host_(to_host),
      params_(params),
      decoder_(&MasterNode::on_frame, this) {}

drivers::Status MasterNode::power_up(uint32_t boots_before) {
  // All state from scratch, as after a reset of the chip (a restarted master counts its frames
  // from 0 again).
  decoder_ = link::Decoder(&MasterNode::on_frame, this);
  now_us_ = 0;
  syncs_ = 0;
  slave_offset_us_ = 0;
  have_slave_ = false;
  slave_ = link::SlaveEulerPayload{};
  slave_t_us_ = 0;
  slave_t64_us_ = 0;
  last_slave_stamp_us_ = -1;
  slave_rx_us_ = 0;
  clock_ = SlaveClockEstimate{};
  hist_head_ = hist_n_ = 0;
  joint_t_us_ = 0.0;
  run_ticks_ = 0;
  seq_host_ = 0;
  joint_ = JointAngles{};
  link_ = LinkCounters{};
  tick_ = wait_start_tick_ = 0;
  run_start_us_ = 0;
  link_lost_ = false;
  last_sync_count_ = 0;
  link_damage_seen_ = 0;
  status_word_ = 0;
  const drivers::Status s = core_.power_up(boots_before);
  phase_ = MasterPhase::kCalibrating;
  return s;
}

void MasterNode::slave_restarted() {
  clock_ = SlaveClockEstimate{};
  last_slave_stamp_us_ = -1;
  have_slave_ = false;
  ++core_.health().counters().slave_resets;
  core_.health().raise(HealthBit::kSlaveReset, tick_, HealthAction::kResync);
}

void MasterNode::on_frame(const link::DecodedFrame& f, void* self) {
  static_cast<MasterNode*>(self)->handle(f);
}

void MasterNode::handle(const link::DecodedFrame& f) {
  if (f.header.type == link::FrameType::kSlaveSync) {
    link::SlaveSyncPayload s;
    link::parse(f.payload, s);
    // A sync count that does not increase: the slave booted again.
    if (syncs_ > 0 && s.sync_count <= last_sync_count_) slave_restarted();
    last_sync_count_ = s.sync_count;
    if (syncs_ == 0) {
      slave_offset_us_ = static_cast<int64_t>(f.header.t_us) - static_cast<int64_t>(now_us_);
    }
    ++syncs_;
    last_slave_stamp_us_ = unwrap_us(f.header.t_us, last_slave_stamp_us_);
    clock_.add(static_cast<int64_t>(now_us_) - params_.sync_delay_us, last_slave_stamp_us_);
  } else if (f.header.type == link::FrameType::kSlaveEuler) {
    // A time stamp far behind the previous one (its first sync lost): the slave booted again.
    if (last_slave_stamp_us_ >= 0 &&
        unwrap_us(f.header.t_us, last_slave_stamp_us_) - last_slave_stamp_us_ <
            -static_cast<int64_t>(params_.slave_restart_step_us)) {
      slave_restarted();
    }
    link::parse(f.payload, slave_);
    slave_t_us_ = f.header.t_us;
    last_slave_stamp_us_ = unwrap_us(f.header.t_us, last_slave_stamp_us_);
    slave_t64_us_ = last_slave_stamp_us_;
    slave_rx_us_ = now_us_;
    have_slave_ = true;
  }
}

void MasterNode::poll_uart() {
  uint8_t buf[64];
  for (;;) {
    const std::size_t n = from_slave_.receive(buf, sizeof buf);
    if (n == 0) break;
    decoder_.push(buf, n);
  }
}

void MasterNode::tick(uint32_t tick, uint64_t t_us) {
  now_us_ = t_us;
  tick_ = tick;
  poll_uart();
  switch (phase_) {
    case MasterPhase::kPowerUp:
    case MasterPhase::kFault:
      return;
    case MasterPhase::kCalibrating:
      core_.tick(tick, t_us);
      // Calibrated, or without an IMU (no attitude, reported): wait for the slave.
      if (core_.phase() == NodePhase::kRunning || core_.phase() == NodePhase::kFault) {
        phase_ = MasterPhase::kWaitingForSync;
        wait_start_tick_ = tick;
      }
      return;
    case MasterPhase::kWaitingForSync:
      if (syncs_ == 0 &&
          (params_.sync_wait_ticks == 0 || tick - wait_start_tick_ < params_.sync_wait_ticks)) {
        return;
      }
      phase_ = MasterPhase::kRunning;
      run_start_us_ = t_us;
      break;
    case MasterPhase::kRunning:
      break;
  }
  core_.tick(tick, t_us);
  check_link(tick, t_us);
  if (params_.pairing == JointPairing::kSameInstant) {
    const NodeOutput& o = core_.output();
    hist_t_us_[hist_head_] = t_us;
    for (int i = 0; i < 3; ++i) hist_rpy_[hist_head_][i] = o.rpy_after[i];
    hist_head_ = (hist_head_ + 1) % kHistory;
    if (hist_n_ < kHistory) ++hist_n_;
  }
  if (run_ticks_ % kHostEveryTicks == 0) send_host(tick, t_us);
  ++run_ticks_;
}

void MasterNode::check_link(uint32_t tick, uint64_t t_us) {
  NodeHealth& h = core_.health();
  HealthCounters& c = h.counters();
  const uint64_t since_us =
      have_slave_ && slave_rx_us_ > run_start_us_ ? slave_rx_us_ : run_start_us_;
  const bool lost = t_us - since_us > core_.params().health.slave_lost_us;
  if (lost) {
    if (!link_lost_) ++c.link_timeouts;
    h.raise(HealthBit::kSlaveLinkLost, tick, HealthAction::kReport);
  }
  link_lost_ = lost;
  const link::DecoderCounters& d = decoder_.counters();
  const uint32_t damage = d.crc_errors + d.truncated + d.bad_header;
  if (damage != link_damage_seen_) h.raise(HealthBit::kSlaveLinkCrc, tick, HealthAction::kCount);
  link_damage_seen_ = damage;
  c.link_crc_errors = d.crc_errors;
  c.link_lost_frames = d.lost;
}

void MasterNode::own_angles_at(double t_us, float rpy[3]) const {
  // Newest first: entry j is hist_[(head - 1 - j) mod kHistory].
  auto at = [&](int j) { return (hist_head_ - 1 - j + 2 * kHistory) % kHistory; };
  const int newest = at(0);
  int j = 0;
  while (j + 1 < hist_n_ && static_cast<double>(hist_t_us_[at(j)]) > t_us) ++j;
  const int a = at(j);  // the newest entry at or before t_us (or the oldest)
  const double ta = static_cast<double>(hist_t_us_[a]);
  if (j == 0 || ta >= t_us) {
    const int e = j == 0 ? newest : a;
    for (int i = 0; i < 3; ++i) rpy[i] = hist_rpy_[e][i];
    return;
  }
  const int b = at(j - 1);
  const double tb = static_cast<double>(hist_t_us_[b]);
  const float u = static_cast<float>((t_us - ta) / (tb - ta));
  for (int i = 0; i < 3; ++i) {
    const float d = fusion::pm::wrapPi(hist_rpy_[b][i] - hist_rpy_[a][i]);
    rpy[i] = fusion::pm::wrapPi(hist_rpy_[a][i] + u * d);
  }
}

void MasterNode::send_host(uint32_t tick, uint64_t t_us) {
  const NodeOutput& o = core_.output();
  joint_t_us_ = static_cast<double>(t_us);
  if (params_.pairing == JointPairing::kSameInstant && have_slave_ && clock_.valid() &&
      hist_n_ > 0) {
    joint_t_us_ = clock_.master_at_slave_us(slave_t64_us_);
    float rpy_U[3];
    own_angles_at(joint_t_us_, rpy_U);
    joint_ = joint_angles(euler(rpy_U), euler(slave_.rpy_after));
  } else {
    joint_ = joint_angles(euler(o.rpy_after), euler(slave_.rpy_after));
  }
  link::HostJointPayload h;
  const fusion::Quat<float> q_WU = fusion::fromEuler(euler(o.rpy_after));
  const fusion::Quat<float> q_WF = fusion::fromEuler(euler(slave_.rpy_after));
  const float qu[4] = {q_WU.w, q_WU.x, q_WU.y, q_WU.z};
  const float qf[4] = {q_WF.w, q_WF.x, q_WF.y, q_WF.z};
  for (int i = 0; i < 4; ++i) {
    h.q_WU[i] = qu[i];
    h.q_WF[i] = qf[i];
  }
  for (int i = 0; i < 3; ++i) {
    h.rpy_before_U[i] = o.rpy_before[i];
    h.rpy_before_F[i] = slave_.rpy_before[i];
    h.joint_paper[i] = joint_.paper_rad[i];
    h.joint_relative[i] = joint_.relative_rad[i];
  }
  h.slave_t_us = slave_t_us_;
  const bool slave_valid = have_slave_ && (slave_.flags & link::kFlagAttitudeInvalid) == 0;
  h.flags = static_cast<uint8_t>(
      (o.mag_used ? link::kFlagMagValid : 0) |
      (have_slave_ && t_us - slave_rx_us_ <= kSlaveFreshUs ? link::kFlagSlaveFresh : 0) |
      ((slave_.flags & link::kFlagMagValid) ? link::kFlagSlaveMagValid : 0) |
      (o.valid ? 0 : link::kFlagAttitudeInvalid) |
      (slave_valid ? 0 : link::kFlagSlaveAttitudeInvalid));
  status_word_ = core_.health().word(tick);
  h.status_U = status_word_;
  h.status_F = slave_.status;
  h.fault_events_U = fault_events(core_.health().counters());
  h.fault_events_F = slave_.fault_events;
  uint8_t buf[link::kMaxFrameBytes];
  const std::size_t n =
      link::encode({link::FrameType::kHostJoint, seq_host_++, static_cast<uint32_t>(t_us)}, h, buf);
  const std::size_t k = to_host_.send(buf, n);
  link_.bytes_dropped += static_cast<uint32_t>(n - k);
  ++link_.frames_sent;
}

}  // namespace armtwin::firmware::node
