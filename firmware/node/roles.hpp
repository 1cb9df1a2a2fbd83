// The two node programs. Both run NodeCore at 1 kHz; they differ in what they send.
//   Slave (forearm): after calibration, Euler angles to the master at 500 Hz over the UART and a
//   sync frame every SlaveParams::sync_every_ticks (1 Hz; the first one on the first running
//   tick).
//   Master (upper arm): after calibration it waits for the slave's first sync before it starts
//   its scheduler; then fusion at 1 kHz and a host frame at 500 Hz with both segments'
//   orientation and the joint angles. From the syncs it estimates the slave's clock
//   (SlaveClockEstimate) and, with JointPairing::kSameInstant, pairs the slave's angles with its
//   own angles of the same instant.
#pragma once

#include <cstdint>

#include "firmware/hal/hal.hpp"
#include "firmware/link/budget.hpp"
#include "firmware/link/decoder.hpp"
#include "firmware/link/frames.hpp"
#include "firmware/node/joint_angles.hpp"
#include "firmware/node/node_core.hpp"

namespace armtwin::firmware::node {

struct LinkCounters {
  uint32_t frames_sent = 0;
  uint32_t bytes_dropped = 0;  // the UART transmitter did not accept them (overrun)
};

struct SlaveParams {
  // A sync frame every this many running ticks (1000: the paper's 1 Hz); 0: only the first one,
  // which the master needs to start (no time synchronisation after that).
  uint32_t sync_every_ticks = 1000;
};

class SlaveNode {
 public:
  static constexpr uint32_t kEulerEveryTicks = 2;  // 500 Hz

  SlaveNode(NodeCore& core, hal::Uart& to_master, const SlaveParams& params = {})
      : core_(core), uart_(to_master), params_(params) {}
  // boots_before: NodeCore::power_up's (the port's boot count).
  drivers::Status power_up(uint32_t boots_before = 0);
  // Frames from the first tick after calibration, or from the first tick when the IMU did not
  // come up (angles flagged invalid, the status word saying why), then on every tick.
  void tick(uint32_t tick, uint64_t t_us);

  const NodeCore& core() const { return core_; }
  const LinkCounters& link() const { return link_; }

 private:
  void send(const uint8_t* data, std::size_t n);

  NodeCore& core_;
  hal::Uart& uart_;
  SlaveParams params_;
  uint32_t run_ticks_ = 0;
  uint16_t seq_euler_ = 0;
  uint16_t seq_sync_ = 0;
  uint32_t sync_count_ = 0;
  bool sending_ = false;
  LinkCounters link_;
};

// The master's estimate of the slave's clock from the sync frames. Each sync gives one pair
// (master time it was read minus the expected delay, slave time stamp); the offset
// o = t_slave - t_master comes from the newest pair, its rate do/dt_master from the newest and
// the oldest of the last kWindow pairs:
//   t_slave(t) = t + o_new + rate * (t - t_new).
// With one pair the rate is 0 (both clocks nominal). Fixed-size storage, 64-bit times (the
// frames' u32 stamps are unwrapped).
class SlaveClockEstimate {
 public:
  static constexpr int kWindow = 16;

  void add(int64_t t_master_us, int64_t t_slave_us);
  uint32_t count() const { return count_; }
  bool valid() const { return count_ > 0; }
  double offset_us() const { return offset_us_; }  // slave minus master at the newest pair
  double rate_ppm() const { return rate_ * 1e6; }  // slave's rate relative to the master's
  double slave_at_master_us(int64_t t_master_us) const;
  double master_at_slave_us(int64_t t_slave_us) const;

 private:
  int64_t t_master_us_[kWindow] = {};
  int64_t t_slave_us_[kWindow] = {};
  int head_ = 0;  // next slot
  int n_ = 0;     // pairs stored
  uint32_t count_ = 0;
  int64_t t_new_us_ = 0;  // master time of the newest pair
  double offset_us_ = 0.0;
  double rate_ = 0.0;
};

// How the master pairs the slave's angles with its own for the joint angles.
enum class JointPairing : uint8_t {
  kLatest = 0,       // its own newest angles with the slave's newest (whatever their instants)
  kSameInstant = 1,  // its own angles at the slave angles' instant, in master time by the
                     // clock estimate: interpolated from a short history of its own angles
};

struct MasterParams {
  JointPairing pairing = JointPairing::kSameInstant;
  // From the slave's stamp of a sync to the master's tick that reads it [us]: the frame's bits on
  // the line (20 bytes, 400 us at 500 kbit/s) and half a master tick on average (it polls the
  // UART once per 1 ms tick).
  uint32_t sync_delay_us = static_cast<uint32_t>(link::frame_bytes(link::FrameType::kSlaveSync) *
                                                 10u * 1000000u / link::kSlaveUartBaud) +
                           500u;
  // Without a sync this long after its own calibration the master runs anyway, the slave link
  // flagged lost (0: wait for ever, the paper's master) [ticks].
  uint32_t sync_wait_ticks = 2000;
  // A slave time stamp this far behind the previous one means the slave restarted [us].
  uint32_t slave_restart_step_us = 500000;
};

// kFault is not entered: a node without its IMU keeps running and reports it (node/health.hpp).
enum class MasterPhase : uint8_t { kPowerUp, kCalibrating, kWaitingForSync, kRunning, kFault };

class MasterNode {
 public:
  static constexpr uint32_t kHostEveryTicks = 2;    // 500 Hz
  static constexpr uint32_t kSlaveFreshUs = 10000;  // slave angles older than this are stale
  static constexpr int kHistory = 32;               // own angles kept for pairing: 32 ms

  MasterNode(NodeCore& core, hal::Uart& from_slave, hal::Uart& to_host,
             const MasterParams& params = {});
  // boots_before: NodeCore::power_up's (the port's boot count). The master runs whatever its
  // IMU does (its status is the core's, returned).
  drivers::Status power_up(uint32_t boots_before = 0);
  void tick(uint32_t tick, uint64_t t_us);

  MasterPhase phase() const { return phase_; }
  const NodeCore& core() const { return core_; }
  const link::DecoderCounters& slave_link() const { return decoder_.counters(); }
  const LinkCounters& host_link() const { return link_; }
  // Slave clock minus master clock at the first sync [us] (time synchronisation).
  int64_t slave_clock_offset_us() const { return slave_offset_us_; }
  uint32_t syncs_received() const { return syncs_; }
  const SlaveClockEstimate& slave_clock() const { return clock_; }
  const JointAngles& joint() const { return joint_; }
  // Master time of the own angles the last joint angles used [us]; the slave's are stamped
  // slave_t_us in the host frame.
  double joint_master_t_us() const { return joint_t_us_; }
  // The slave's status word and fault-event count as in its last Euler frame.
  uint32_t slave_status() const { return slave_.status; }
  uint16_t slave_fault_events() const { return slave_.fault_events; }
  // The master's status word as in its last host frame.
  uint32_t status_word() const { return status_word_; }

 private:
  static void on_frame(const link::DecodedFrame& f, void* self);
  void handle(const link::DecodedFrame& f);
  void poll_uart();
  void send_host(uint32_t tick, uint64_t t_us);
  // The slave link's health on a running tick: lost, damaged frames.
  void check_link(uint32_t tick, uint64_t t_us);
  // The slave started again: its clock estimate and angles are dropped.
  void slave_restarted();
  // Own EKF angles at master time t_us, interpolated from the history (clamped to its ends).
  void own_angles_at(double t_us, float rpy[3]) const;

  NodeCore& core_;
  hal::Uart& from_slave_;
  hal::Uart& to_host_;
  MasterParams params_;
  link::Decoder decoder_;
  MasterPhase phase_ = MasterPhase::kPowerUp;
  uint64_t now_us_ = 0;
  uint32_t syncs_ = 0;
  int64_t slave_offset_us_ = 0;
  bool have_slave_ = false;
  link::SlaveEulerPayload slave_{};
  uint32_t slave_t_us_ = 0;
  int64_t slave_t64_us_ = 0;          // slave_t_us_ unwrapped
  int64_t last_slave_stamp_us_ = -1;  // newest slave stamp seen (for unwrapping), -1: none
  uint64_t slave_rx_us_ = 0;          // master time the last slave Euler frame arrived
  SlaveClockEstimate clock_;
  // Own EKF angles of the last kHistory running ticks (ring).
  uint64_t hist_t_us_[kHistory] = {};
  float hist_rpy_[kHistory][3] = {};
  int hist_head_ = 0, hist_n_ = 0;
  double joint_t_us_ = 0.0;
  uint32_t run_ticks_ = 0;
  uint32_t tick_ = 0;  // the tick being run (for the health records)
  uint32_t wait_start_tick_ = 0;
  uint64_t run_start_us_ = 0;
  bool link_lost_ = false;
  uint32_t last_sync_count_ = 0;
  uint32_t link_damage_seen_ = 0;  // the decoder's damaged-frame count at the last tick
  uint32_t status_word_ = 0;
  uint16_t seq_host_ = 0;
  JointAngles joint_{};
  LinkCounters link_;
};

}  // namespace armtwin::firmware::node
