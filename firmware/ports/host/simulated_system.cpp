#include "firmware/ports/host/simulated_system.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>

#include "firmware/ports/host/bus_adapters.hpp"
#include "firmware/record/record_format.hpp"
#include "firmware/record/replay_hal.hpp"
#include "sim/bus/i2c.hpp"
#include "sim/sensors/random.hpp"

namespace armtwin::firmware::host {

namespace {

// Node time from the node's oscillator; a delay moves node time on, true time follows, and the
// chips run to that true time (held truth).
class HostClock final : public hal::Clock {
 public:
  using Advance = void (*)(void* user, int64_t t_true_ns);
  HostClock(const NodeClockParams& p, uint64_t seed, Advance advance, void* user)
      : osc_(p, seed), advance_(advance), user_(user) {}
  uint64_t micros() const override { return static_cast<uint64_t>(osc_.state().t_node_ns / 1000); }
  void delay_us(uint32_t us) override {
    osc_.advance_node(static_cast<int64_t>(us) * 1000);
    advance_(user_, true_ns());
  }
  int64_t true_ns() const { return std::llround(osc_.state().t_true_ns); }
  NodeClock& osc() { return osc_; }
  const NodeClock& osc() const { return osc_; }

 private:
  NodeClock osc_;
  Advance advance_;
  void* user_;
};

// The truth between two samples at true time t_ns: q slerped, every vector linear, Euler angles
// of the slerped q.
sim::NodeTruth truth_between(const sim::NodeTruth& a, int64_t ta_ns, const sim::NodeTruth& b,
                             int64_t tb_ns, double t_ns) {
  const double u = (t_ns - static_cast<double>(ta_ns)) / static_cast<double>(tb_ns - ta_ns);
  sim::NodeTruth n;
  n.q_WS = a.q_WS.slerp(u, b.q_WS).normalized();
  n.p_WS_W = a.p_WS_W + u * (b.p_WS_W - a.p_WS_W);
  n.v_WS_W = a.v_WS_W + u * (b.v_WS_W - a.v_WS_W);
  n.omega_S = a.omega_S + u * (b.omega_S - a.omega_S);
  n.alpha_S = a.alpha_S + u * (b.alpha_S - a.alpha_S);
  n.f_S = a.f_S + u * (b.f_S - a.f_S);
  n.m_S = a.m_S + u * (b.m_S - a.m_S);
  n.rpy = sim::euler_zyx_rpy(n.q_WS);
  return n;
}

void append_block(std::vector<uint8_t>& out, uint8_t kind, uint32_t tick, const record::Block& b) {
  uint8_t h[record::kBlockHeaderBytes];
  h[0] = kind;
  record::put_u32(h + 1, tick);
  record::put_u16(h + 5, static_cast<uint16_t>(b.n));
  out.insert(out.end(), h, h + sizeof h);
  out.insert(out.end(), b.bytes, b.bytes + b.n);
}

}  // namespace

struct SimulatedSystem::NodeRig {
  NodeRig(const NodeSetup& s, uint64_t seed, SimulatedSystem* sys, int index)
      : imu_chip(s.imu, seed),
        mag_chip(s.mag, seed),
        spi(s.imu_attached ? &imu_chip : nullptr),
        i2c(bus),
        rec_spi(spi, block),
        rec_i2c(i2c, block),
        clock(s.clock, seed, &NodeRig::on_delay, this),
        system(sys),
        node(index),
        reset_at_ns(s.reset_at_ns) {
    core.emplace(rec_spi, rec_i2c, clock, s.firmware);
    if (s.mag_attached) bus.attach(mag_chip);
    using sim::bus::FaultChip;
    if (!s.imu_faults.empty())
      imu_chip.set_faults(sim::bus::ChipFaults(s.imu_faults, seed, FaultChip::kIcm20602));
    if (!s.mag_faults.empty())
      mag_chip.set_faults(sim::bus::ChipFaults(s.mag_faults, seed, FaultChip::kAk8975));
    std::sort(reset_at_ns.begin(), reset_at_ns.end());
  }
  static void on_delay(void* user, int64_t t_ns) {
    auto* r = static_cast<NodeRig*>(user);
    r->system->advance_chips(r->node, r->held, t_ns);
  }

  sim::bus::VirtualIcm20602 imu_chip;
  sim::bus::VirtualAk8975 mag_chip;
  sim::bus::I2cBus bus;
  HostSpi spi;
  HostI2c i2c;
  record::Block block;
  record::RecordingSpi rec_spi;
  record::RecordingI2c rec_i2c;
  HostClock clock;
  std::optional<node::NodeCore> core;  // re-created when the node resets
  SimulatedSystem* system;
  int node;
  std::vector<int64_t> reset_at_ns;  // ascending
  std::size_t next_reset = 0;        // index of the next reset to come
  uint32_t boots = 0;                // boots after the first
  std::vector<BootSummary> earlier;   // the boots before the present one
  int64_t boot_start_ns = 0;         // true time the present boot began
  sim::NodeTruth held{};
  sim::NodeTruth chip_truth{};    // the truth the chips last ran to
  int64_t next_tick_node_ns = 0;  // node time of the next tick
  int64_t chip_t_ns = 0;
  bool chip_started = false;
  std::vector<uint8_t> rec;
  uint32_t rec_ticks = 0;
};

namespace {
void on_host_frame(const link::DecodedFrame& f, void* user) {
  if (f.header.type != link::FrameType::kHostJoint) return;
  HostFrame h;
  h.header = f.header;
  link::parse(f.payload, h.payload);
  static_cast<std::vector<HostFrame>*>(user)->push_back(h);
}
}  // namespace

namespace {

// The firmware's stuck-reading tests rely on sensor noise: a chip simulated without it repeats
// its counts exactly at rest, which is what a stuck chip does, so they are off for such a chip.
SimulatedSystemParams with_stuck_tests_for_chips(SimulatedSystemParams p) {
  for (auto& node : p.node) {
    const auto noiseless = [](const sim::sensors::InertialErrorParams& e) {
      return !e.enable.white_noise || !(e.noise_density > 0);
    };
    if (noiseless(node.imu.gyro) || noiseless(node.imu.accel))
      node.firmware.health.imu_stuck_samples = 0;
    if (!node.mag.enable.noise || !(node.mag.noise_sigma_uT > 0))
      node.firmware.health.mag_stuck_samples = 0;
  }
  return p;
}

}  // namespace

SimulatedSystem::SimulatedSystem(const SimulatedSystemParams& params)
    : params_(with_stuck_tests_for_chips(params)), host_decoder_(&on_host_frame, &host_frames_) {
  for (int i = 0; i < 2; ++i) {
    rig_[i] = std::make_unique<NodeRig>(params_.node[i], sim::sensors::node_seed(params_.seed, i),
                                        this, i);
    if (params.record) {
      rig_[i]->rec.resize(record::kFileHeaderBytes);
      record::write_file_header(rig_[i]->rec.data(), static_cast<uint8_t>(i));
    }
  }
  lines_[0] = std::make_unique<SerialLine>(params.slave_uart_baud);
  lines_[1] = std::make_unique<SerialLine>(params.host_uart_baud);
  // Line faults: the forearm (node 1) transmits on lines_[0], the upper arm (node 0) on lines_[1].
  for (int i = 0; i < 2; ++i) {
    const auto& f = params.node[i].link_faults;
    if (f.empty()) continue;
    const auto chip = i == 1 ? sim::bus::FaultChip::kSlaveLink : sim::bus::FaultChip::kHostLink;
    std::vector<uint64_t> seeds;
    for (std::size_t k = 0; k < f.size(); ++k)
      seeds.push_back(sim::bus::fault_seed(sim::sensors::node_seed(params.seed, i), chip, k));
    lines_[i == 1 ? 0 : 1]->set_faults(f, seeds);
  }
  if (params.record && (!params.node[0].reset_at_ns.empty() || !params.node[1].reset_at_ns.empty()))
    throw std::invalid_argument("SimulatedSystem: a node reset cannot be recorded for replay");
  slave_to_master_ = lines_[0].get();
  master_to_host_ = lines_[1].get();
  slave_port_ = std::make_unique<SerialPort>(slave_to_master_, nullptr);
  master_link_port_ = std::make_unique<SerialPort>(nullptr, slave_to_master_);
  master_host_port_ = std::make_unique<SerialPort>(master_to_host_, nullptr);
  make_role(0);
  make_role(1);
}

void SimulatedSystem::make_role(int i) {
  if (i == 0) {
    master_ = std::make_unique<node::MasterNode>(*rig_[0]->core, *master_link_port_,
                                                 *master_host_port_, params_.master);
  } else {
    slave_ = std::make_unique<node::SlaveNode>(*rig_[1]->core, *slave_port_, params_.slave);
  }
}

SimulatedSystem::~SimulatedSystem() = default;

void SimulatedSystem::advance_chips(int i, const sim::NodeTruth& truth, int64_t t_ns) {
  NodeRig& r = *rig_[i];
  if (r.chip_started && t_ns <= r.chip_t_ns) return;  // still ahead from the boot delays
  r.imu_chip.advance(truth, t_ns);
  r.mag_chip.advance(truth, t_ns);
  r.chip_truth = truth;
  r.chip_t_ns = t_ns;
  r.chip_started = true;
}

void SimulatedSystem::power_up(const sim::TruthSample& s) {
  int64_t end = s.t_ns;
  for (int i = 0; i < 2; ++i) {
    NodeRig& r = *rig_[i];
    r.held = s.node[i];
    r.clock.osc().start(s.t_ns);
    r.boot_start_ns = s.t_ns;
    advance_chips(i, r.held, s.t_ns);
    r.block.clear();
    status_[i] = i == 0 ? master_->power_up() : slave_->power_up();
    if (params_.record) append_block(r.rec, record::kKindInit, 0, r.block);
    r.block.clear();
    end = std::max(end, r.clock.true_ns());
  }
  boot_end_ns_ = end;
  powered_ = true;
}

void SimulatedSystem::advance_lines(int64_t t_ns) {
  slave_to_master_->advance(t_ns);
  master_to_host_->advance(t_ns);
}

double SimulatedSystem::next_tick_true_ns(int i) const {
  return rig_[i]->clock.osc().true_at_node(rig_[i]->next_tick_node_ns);
}

void SimulatedSystem::reboot(int i) {
  NodeRig& r = *rig_[i];
  NodeClock& osc = r.clock.osc();
  // Power off: what the node's UART had queued is lost, and so is what the master had received
  // and not yet read; the chips lose their configuration.
  if (i == 0) {
    slave_to_master_->clear_received();
    master_to_host_->clear_queued();
  } else {
    slave_to_master_->clear_queued();
  }
  r.earlier.push_back(present_boot(i));
  r.imu_chip.power_cycle();
  r.mag_chip.power_cycle();
  ++r.boots;
  r.boot_start_ns = std::llround(osc.state().t_true_ns);
  // Power on, as at the start: the chips hold the truth of this instant through the boot.
  osc.restart(osc.state().t_true_ns);
  r.held = r.chip_truth;
  if (i == 0)
    master_.reset();
  else
    slave_.reset();
  r.core.emplace(r.rec_spi, r.rec_i2c, r.clock, params_.node[i].firmware);
  make_role(i);
  r.block.clear();
  status_[i] = i == 0 ? master_->power_up(r.boots) : slave_->power_up(r.boots);
  r.block.clear();
  // The first tick: the next multiple of the tick period in node time after the boot.
  const int64_t tick_ns = static_cast<int64_t>(params_.node[i].firmware.tick_us) * 1000;
  const int64_t now = osc.state().t_node_ns;
  r.next_tick_node_ns = (now + tick_ns - 1) / tick_ns * tick_ns;
}

void SimulatedSystem::tick_node(int i) {
  NodeRig& r = *rig_[i];
  NodeClock& osc = r.clock.osc();
  osc.advance_node(r.next_tick_node_ns - osc.state().t_node_ns);
  if (r.next_reset < r.reset_at_ns.size() &&
      osc.state().t_true_ns >= static_cast<double>(r.reset_at_ns[r.next_reset])) {
    // Every reset due by now happens once, at this instant.
    while (r.next_reset < r.reset_at_ns.size() &&
           osc.state().t_true_ns >= static_cast<double>(r.reset_at_ns[r.next_reset]))
      ++r.next_reset;
    reboot(i);
    return;
  }
  const int64_t tick_ns = static_cast<int64_t>(params_.node[i].firmware.tick_us) * 1000;
  const uint32_t tick = static_cast<uint32_t>(r.next_tick_node_ns / tick_ns);
  const uint64_t t_us = static_cast<uint64_t>(r.next_tick_node_ns / 1000);
  r.next_tick_node_ns += tick_ns;
  r.block.clear();
  if (i == 1) {
    slave_->tick(tick, t_us);
  } else {
    master_->tick(tick, t_us);
    const auto& est = master_->slave_clock();
    skew_.valid = master_->phase() == node::MasterPhase::kRunning && est.valid();
    if (skew_.valid) {
      const double slave_true_us = rig_[1]->clock.osc().node_at_true(osc.state().t_true_ns) * 1e-3;
      skew_.skew_us = est.slave_at_master_us(static_cast<int64_t>(t_us)) - slave_true_us;
    }
  }
  if (r.block.overrun) throw std::logic_error("SimulatedSystem: record block overrun");
  if (params_.record && r.block.n > 0) {
    append_block(r.rec, record::kKindTick, tick, r.block);
    ++r.rec_ticks;
  }
}

void SimulatedSystem::step(const sim::TruthSample& s) {
  if (powered_ && s.t_ns <= last_t_ns_) {
    throw std::invalid_argument("SimulatedSystem::step: sample time " + std::to_string(s.t_ns) +
                                " ns does not increase");
  }
  last_t_ns_ = s.t_ns;
  if (!powered_) {
    power_up(s);
    prev_ = s;
    return;
  }
  if (s.t_ns >= boot_end_ns_ && !ticking_) {
    // Each node's first tick: the first multiple of its tick period, in its own time, at or after
    // the later boot end.
    for (int i = 0; i < 2; ++i) {
      NodeRig& r = *rig_[i];
      const NodeClock& osc = r.clock.osc();
      const int64_t tick_ns = static_cast<int64_t>(params_.node[i].firmware.tick_us) * 1000;
      const double boot_end_node = osc.node_at_true(static_cast<double>(boot_end_ns_));
      int64_t k = static_cast<int64_t>(std::ceil(boot_end_node / static_cast<double>(tick_ns)));
      while (osc.true_at_node(k * tick_ns) < static_cast<double>(boot_end_ns_)) ++k;
      while (osc.true_at_node((k - 1) * tick_ns) >= static_cast<double>(boot_end_ns_)) --k;
      r.next_tick_node_ns = std::max(k * tick_ns, osc.state().t_node_ns);
    }
    ticking_ = true;
  }
  // Ticks between the previous sample and this one, in true-time order, on the truth between.
  while (ticking_) {
    const int i = next_tick_true_ns(0) < next_tick_true_ns(1) ? 0 : 1;
    const double t = next_tick_true_ns(i);
    if (!(t < static_cast<double>(s.t_ns))) break;
    const int64_t t_ns = std::llround(t);
    advance_chips(i, truth_between(prev_.node[i], prev_.t_ns, s.node[i], s.t_ns, t), t_ns);
    advance_lines(t_ns);
    tick_node(i);
  }
  for (int i = 0; i < 2; ++i) advance_chips(i, s.node[i], s.t_ns);
  advance_lines(s.t_ns);
  // Bytes that reached the host side.
  uint8_t buf[256];
  for (std::size_t n; (n = master_to_host_->receive(buf, sizeof buf)) > 0;) {
    host_decoder_.push(buf, n);
  }
  prev_ = s;
  if (!ticking_) return;  // the nodes are still starting up

  // Ticks at this sample's instant: the slave first (its frame of this tick starts on the line
  // now).
  for (int i : {1, 0}) {
    if (next_tick_true_ns(i) == static_cast<double>(s.t_ns)) tick_node(i);
  }
}

std::vector<HostFrame> SimulatedSystem::take_host_frames() {
  std::vector<HostFrame> out;
  out.swap(host_frames_);
  return out;
}

const node::NodeCore& SimulatedSystem::core(sim::Node n) const {
  return *rig_[static_cast<int>(n)]->core;
}
const SerialLine& SimulatedSystem::tx_line(sim::Node n) const {
  return n == sim::Node::kForearm ? *slave_to_master_ : *master_to_host_;
}
uint32_t SimulatedSystem::resets(sim::Node n) const {
  return rig_[static_cast<int>(n)]->boots;
}
BootSummary SimulatedSystem::present_boot(int i) const {
  const NodeRig& r = *rig_[i];
  BootSummary b;
  b.start_true_ns = r.boot_start_ns;
  b.health = r.core->health();
  b.mag = r.core->mag_counters();
  if (i == 0) {
    b.link = master_->host_link();
    b.slave_link = master_->slave_link();
  } else {
    b.link = slave_->link();
  }
  return b;
}
std::vector<BootSummary> SimulatedSystem::boots(sim::Node n) const {
  std::vector<BootSummary> out = rig_[static_cast<int>(n)]->earlier;
  out.push_back(present_boot(static_cast<int>(n)));
  return out;
}
const node::MasterNode& SimulatedSystem::master() const {
  return *master_;
}
const node::SlaveNode& SimulatedSystem::slave() const {
  return *slave_;
}
drivers::Status SimulatedSystem::power_up_status(sim::Node n) const {
  return status_[static_cast<int>(n)];
}
bool SimulatedSystem::booted() const {
  return powered_ && last_t_ns_ >= boot_end_ns_;
}
const sim::bus::VirtualIcm20602* SimulatedSystem::imu_chip(sim::Node n) const {
  return &rig_[static_cast<int>(n)]->imu_chip;
}
const sim::bus::VirtualAk8975* SimulatedSystem::mag_chip(sim::Node n) const {
  return &rig_[static_cast<int>(n)]->mag_chip;
}
const NodeClock& SimulatedSystem::clock(sim::Node n) const {
  return rig_[static_cast<int>(n)]->clock.osc();
}

std::vector<uint8_t> SimulatedSystem::record(sim::Node n) const {
  const NodeRig& r = *rig_[static_cast<int>(n)];
  if (!params_.record) throw std::logic_error("SimulatedSystem::record: recording is off");
  std::vector<uint8_t> out = r.rec;
  record::Block end;
  append_block(out, record::kKindEnd, r.rec_ticks, end);
  return out;
}

}  // namespace armtwin::firmware::host
