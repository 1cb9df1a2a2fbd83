// The two-node system on the host: virtual chips (sim/bus) behind the firmware's HAL, the
// slave -> master UART and the master -> ESP-01S line as timed serial lines, and the host end of
// the Wi-Fi link as a byte queue decoded by link::Decoder. step() advances everything by one
// 1 kHz truth sample: truth -> chips -> firmware -> frames. Each node runs on its own oscillator
// (node_clock.hpp): its 1 kHz loop ticks at its own true instants, between the truth samples,
// and its chips see the truth interpolated to those instants (q slerped, the vectors linearly).
// Optionally records each node's raw bus bytes (firmware/record/record_format.hpp) for replay on
// the target. Faults (NodeSetup, docs/faults.md) act on the chips, on the lines and on the nodes'
// power, never inside the firmware.
#pragma once

#include <cstdint>
#include <deque>
#include <memory>
#include <vector>

#include "firmware/link/budget.hpp"
#include "firmware/link/decoder.hpp"
#include "firmware/node/roles.hpp"
#include "firmware/ports/host/node_clock.hpp"
#include "firmware/ports/host/serial_line.hpp"
#include "sim/bus/faults.hpp"
#include "sim/bus/virtual_ak8975.hpp"
#include "sim/bus/virtual_icm20602.hpp"
#include "sim/sensors/ak8975.hpp"
#include "sim/sensors/icm20602.hpp"
#include "sim/truth/truth_sample.hpp"

namespace armtwin::firmware::host {

struct NodeSetup {
  sim::sensors::Icm20602Params imu{};  // the virtual chip (who_am_i can be overridden)
  sim::sensors::Ak8975Params mag{};    // the virtual chip (wia can be overridden)
  bool imu_attached = true;            // false: nothing answers on SPI (MISO reads 0xFF)
  bool mag_attached = true;            // false: address 0x0C NACKs
  node::NodeParams firmware{};         // the node program's parameters
  NodeClockParams clock{};             // its oscillator (default ideal: node time = true time)
  // Faults (docs/faults.md): on its chips; on the line it transmits on (the forearm's: to the
  // master, the upper arm's: to the host); and the true times at which it resets, each a
  // power-on of the node (firmware restarted, chips power-cycled, node time from offset_ns).
  std::vector<sim::bus::ChipFault> imu_faults;
  std::vector<sim::bus::ChipFault> mag_faults;
  std::vector<LinkFault> link_faults;
  std::vector<int64_t> reset_at_ns;
};

struct SimulatedSystemParams {
  uint64_t seed = 1;    // scenario seed; each node's chips get sensors::node_seed(seed, node)
  NodeSetup node[2]{};  // index sim::Node: 0 upper arm (master), 1 forearm (slave)
  uint32_t slave_uart_baud = link::kSlaveUartBaud;
  uint32_t host_uart_baud = link::kHostUartBaud;
  node::SlaveParams slave{};    // the slave program's sync rate
  node::MasterParams master{};  // the master's joint-angle pairing
  bool record = false;          // keep each node's raw bus bytes for replay
};

// The master's estimate of slave time against the slave's true clock, at the master's last tick.
struct ClockSkew {
  bool valid = false;    // the master runs and has a clock estimate
  double skew_us = 0.0;  // estimated minus true slave time [us]
};

// What one boot of a node left: its health and counters (a reset re-creates the firmware, so the
// port keeps those of the boots before).
struct BootSummary {
  int64_t start_true_ns = 0;  // true time the boot began (its power-up)
  node::NodeHealth health;
  drivers::Ak8975Counters mag{};
  node::LinkCounters link{};           // frames sent, bytes the UART did not accept
  link::DecoderCounters slave_link{};  // master: its decoder of the slave's frames
};

// A host frame as the host receives it.
struct HostFrame {
  link::FrameHeader header;
  link::HostJointPayload payload;
};

class SimulatedSystem {
 public:
  explicit SimulatedSystem(const SimulatedSystemParams& params);
  ~SimulatedSystem();
  SimulatedSystem(const SimulatedSystem&) = delete;
  SimulatedSystem& operator=(const SimulatedSystem&) = delete;

  // One 1 kHz truth sample. The first call powers both nodes up: their chips see this sample held
  // still while the drivers' start-up delays (about 110 ms) pass, and each node ticks from its
  // first tick at or after the later node's boot end. Each node's ticks in (previous sample,
  // this sample] run in true-time order (at equal instants the slave first), those before this
  // sample on the interpolated truth. With ideal clocks the ticks fall on the samples:
  // tick = sample.k, t_us = t_ns / 1000. sample.t_ns must increase from call to call.
  void step(const sim::TruthSample& sample);

  // Host frames decoded so far (taken out of the queue), and the decoder's counters.
  std::vector<HostFrame> take_host_frames();
  const link::DecoderCounters& host_link() const { return host_decoder_.counters(); }

  const node::NodeCore& core(sim::Node n) const;
  const node::MasterNode& master() const;
  const node::SlaveNode& slave() const;
  drivers::Status power_up_status(sim::Node n) const;
  bool booted() const;
  const sim::bus::VirtualIcm20602* imu_chip(sim::Node n) const;
  const sim::bus::VirtualAk8975* mag_chip(sim::Node n) const;
  const NodeClock& clock(sim::Node n) const;
  const ClockSkew& slave_clock_skew() const { return skew_; }
  // The line node n transmits on: the forearm's to the master, the upper arm's to the host.
  const SerialLine& tx_line(sim::Node n) const;
  // Resets of node n injected so far (boots after the first).
  uint32_t resets(sim::Node n) const;
  // Every boot of node n so far, the present one last.
  std::vector<BootSummary> boots(sim::Node n) const;

  // The raw record of node n so far, completed with its end block (record_format.hpp).
  std::vector<uint8_t> record(sim::Node n) const;

 private:
  struct NodeRig;
  void advance_chips(int i, const sim::NodeTruth& truth, int64_t t_ns);
  void power_up(const sim::TruthSample& s);
  void advance_lines(int64_t t_ns);
  void tick_node(int i);  // node i's next tick (its clock moves there)
  void reboot(int i);     // node i powers on again at its clock's present instant
  void make_role(int i);  // node i's program on its (new) core
  BootSummary present_boot(int i) const;
  double next_tick_true_ns(int i) const;  // true time of node i's next tick

  SimulatedSystemParams params_;
  std::unique_ptr<NodeRig> rig_[2];
  std::unique_ptr<node::MasterNode> master_;
  std::unique_ptr<node::SlaveNode> slave_;
  SerialLine* slave_to_master_ = nullptr;
  SerialLine* master_to_host_ = nullptr;
  std::unique_ptr<SerialLine> lines_[2];  // [0] slave -> master, [1] master -> host
  std::unique_ptr<SerialPort> slave_port_, master_link_port_, master_host_port_;
  link::Decoder host_decoder_;
  std::vector<HostFrame> host_frames_;
  bool powered_ = false;
  bool ticking_ = false;  // the nodes' next ticks are set
  int64_t boot_end_ns_ = 0;
  int64_t last_t_ns_ = 0;
  sim::TruthSample prev_{};  // the previous sample, for the truth between samples
  ClockSkew skew_;
  drivers::Status status_[2] = {drivers::Status::kNotInitialised, drivers::Status::kNotInitialised};
};

}  // namespace armtwin::firmware::host
