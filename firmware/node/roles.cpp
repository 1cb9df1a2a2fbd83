#include "firmware/node/roles.hpp"

namespace armtwin::firmware::node {

namespace {
fusion::EulerAngles<float> euler(const float* rpy) {
  return fusion::EulerAngles<float>{rpy[0], rpy[1], rpy[2]};
}
}  // namespace

void SlaveNode::send(const uint8_t* data, std::size_t n) {
  const std::size_t k = uart_.send(data, n);
  link_.bytes_dropped += static_cast<uint32_t>(n - k);
  ++link_.frames_sent;
}

void SlaveNode::tick(uint32_t tick, uint64_t t_us) {
  core_.tick(tick, t_us);
  if (core_.phase() != NodePhase::kRunning || !core_.output().updated) return;
  uint8_t buf[link::kMaxFrameBytes];
  const uint32_t t32 = static_cast<uint32_t>(t_us);
  if (run_ticks_ % kSyncEveryTicks == 0) {
    link::SlaveSyncPayload s{sync_count_++, tick};
    send(buf, link::encode({link::FrameType::kSlaveSync, seq_sync_++, t32}, s, buf));
  }
  if (run_ticks_ % kEulerEveryTicks == 0) {
    const NodeOutput& o = core_.output();
    link::SlaveEulerPayload p;
    for (int i = 0; i < 3; ++i) {
      p.rpy_ekf[i] = o.rpy_ekf[i];
      p.rpy_mahony[i] = o.rpy_mahony[i];
    }
    p.flags = o.mag_used ? link::kFlagMagValid : 0;
    send(buf, link::encode({link::FrameType::kSlaveEuler, seq_euler_++, t32}, p, buf));
  }
  ++run_ticks_;
}

MasterNode::MasterNode(NodeCore& core, hal::Uart& from_slave, hal::Uart& to_host)
    : core_(core),
      from_slave_(from_slave),
      to_host_(to_host),
      decoder_(&MasterNode::on_frame, this) {}

drivers::Status MasterNode::power_up() {
  const drivers::Status s = core_.power_up();
  phase_ = s == drivers::Status::kOk ? MasterPhase::kCalibrating : MasterPhase::kFault;
  return s;
}

void MasterNode::on_frame(const link::DecodedFrame& f, void* self) {
  static_cast<MasterNode*>(self)->handle(f);
}

void MasterNode::handle(const link::DecodedFrame& f) {
  if (f.header.type == link::FrameType::kSlaveSync) {
    if (syncs_ == 0) {
      slave_offset_us_ = static_cast<int64_t>(f.header.t_us) - static_cast<int64_t>(now_us_);
    }
    ++syncs_;
  } else if (f.header.type == link::FrameType::kSlaveEuler) {
    link::parse(f.payload, slave_);
    slave_t_us_ = f.header.t_us;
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
  poll_uart();
  switch (phase_) {
    case MasterPhase::kPowerUp:
    case MasterPhase::kFault:
      return;
    case MasterPhase::kCalibrating:
      core_.tick(tick, t_us);
      if (core_.phase() == NodePhase::kFault) phase_ = MasterPhase::kFault;
      if (core_.phase() == NodePhase::kRunning) phase_ = MasterPhase::kWaitingForSync;
      return;
    case MasterPhase::kWaitingForSync:
      if (syncs_ == 0) return;
      phase_ = MasterPhase::kRunning;
      break;
    case MasterPhase::kRunning:
      break;
  }
  core_.tick(tick, t_us);
  if (core_.phase() == NodePhase::kFault) {
    phase_ = MasterPhase::kFault;
    return;
  }
  if (run_ticks_ % kHostEveryTicks == 0) send_host(t_us);
  ++run_ticks_;
}

void MasterNode::send_host(uint64_t t_us) {
  const NodeOutput& o = core_.output();
  joint_ = joint_angles(euler(o.rpy_ekf), euler(slave_.rpy_ekf));
  link::HostJointPayload h;
  const fusion::Quat<float> q_WU = fusion::fromEuler(euler(o.rpy_ekf));
  const fusion::Quat<float> q_WF = fusion::fromEuler(euler(slave_.rpy_ekf));
  const float qu[4] = {q_WU.w, q_WU.x, q_WU.y, q_WU.z};
  const float qf[4] = {q_WF.w, q_WF.x, q_WF.y, q_WF.z};
  for (int i = 0; i < 4; ++i) {
    h.q_WU[i] = qu[i];
    h.q_WF[i] = qf[i];
  }
  for (int i = 0; i < 3; ++i) {
    h.rpy_mahony_U[i] = o.rpy_mahony[i];
    h.rpy_mahony_F[i] = slave_.rpy_mahony[i];
    h.joint_paper[i] = joint_.paper_rad[i];
    h.joint_relative[i] = joint_.relative_rad[i];
  }
  h.slave_t_us = slave_t_us_;
  h.flags = static_cast<uint8_t>(
      (o.mag_used ? link::kFlagMagValid : 0) |
      (have_slave_ && t_us - slave_rx_us_ <= kSlaveFreshUs ? link::kFlagSlaveFresh : 0) |
      ((slave_.flags & link::kFlagMagValid) ? link::kFlagSlaveMagValid : 0));
  uint8_t buf[link::kMaxFrameBytes];
  const std::size_t n =
      link::encode({link::FrameType::kHostJoint, seq_host_++, static_cast<uint32_t>(t_us)}, h, buf);
  const std::size_t k = to_host_.send(buf, n);
  link_.bytes_dropped += static_cast<uint32_t>(n - k);
  ++link_.frames_sent;
}

}  // namespace armtwin::firmware::node
