// The two node programs. Both run NodeCore at 1 kHz; they differ in what they send.
//   Slave (forearm): after calibration, Euler angles to the master at 500 Hz over the UART and a
//   sync frame every second (the first one on the first running tick).
//   Master (upper arm): after calibration it waits for the slave's first sync before it starts
//   its scheduler; then fusion at 1 kHz and a host frame at 500 Hz with both segments'
//   orientation and the joint angles.
#pragma once

#include <cstdint>

#include "firmware/hal/hal.hpp"
#include "firmware/link/decoder.hpp"
#include "firmware/link/frames.hpp"
#include "firmware/node/joint_angles.hpp"
#include "firmware/node/node_core.hpp"

namespace armtwin::firmware::node {

struct LinkCounters {
  uint32_t frames_sent = 0;
  uint32_t bytes_dropped = 0;  // the UART transmitter did not accept them (overrun)
};

class SlaveNode {
 public:
  static constexpr uint32_t kEulerEveryTicks = 2;    // 500 Hz
  static constexpr uint32_t kSyncEveryTicks = 1000;  // 1 Hz

  SlaveNode(NodeCore& core, hal::Uart& to_master) : core_(core), uart_(to_master) {}
  drivers::Status power_up() { return core_.power_up(); }
  void tick(uint32_t tick, uint64_t t_us);

  const NodeCore& core() const { return core_; }
  const LinkCounters& link() const { return link_; }

 private:
  void send(const uint8_t* data, std::size_t n);

  NodeCore& core_;
  hal::Uart& uart_;
  uint32_t run_ticks_ = 0;
  uint16_t seq_euler_ = 0;
  uint16_t seq_sync_ = 0;
  uint32_t sync_count_ = 0;
  LinkCounters link_;
};

enum class MasterPhase : uint8_t { kPowerUp, kCalibrating, kWaitingForSync, kRunning, kFault };

class MasterNode {
 public:
  static constexpr uint32_t kHostEveryTicks = 2;    // 500 Hz
  static constexpr uint32_t kSlaveFreshUs = 10000;  // slave angles older than this are stale

  MasterNode(NodeCore& core, hal::Uart& from_slave, hal::Uart& to_host);
  drivers::Status power_up();
  void tick(uint32_t tick, uint64_t t_us);

  MasterPhase phase() const { return phase_; }
  const NodeCore& core() const { return core_; }
  const link::DecoderCounters& slave_link() const { return decoder_.counters(); }
  const LinkCounters& host_link() const { return link_; }
  // Slave clock minus master clock at the first sync [us] (time synchronisation).
  int64_t slave_clock_offset_us() const { return slave_offset_us_; }
  uint32_t syncs_received() const { return syncs_; }
  const JointAngles& joint() const { return joint_; }

 private:
  static void on_frame(const link::DecodedFrame& f, void* self);
  void handle(const link::DecodedFrame& f);
  void poll_uart();
  void send_host(uint64_t t_us);

  NodeCore& core_;
  hal::Uart& from_slave_;
  hal::Uart& to_host_;
  link::Decoder decoder_;
  MasterPhase phase_ = MasterPhase::kPowerUp;
  uint64_t now_us_ = 0;
  uint32_t syncs_ = 0;
  int64_t slave_offset_us_ = 0;
  bool have_slave_ = false;
  link::SlaveEulerPayload slave_{};
  uint32_t slave_t_us_ = 0;
  uint64_t slave_rx_us_ = 0;  // master time the last slave Euler frame arrived
  uint32_t run_ticks_ = 0;
  uint16_t seq_host_ = 0;
  JointAngles joint_{};
  LinkCounters link_;
};

}  // namespace armtwin::firmware::node
