#include "firmware/ports/host/simulated_system.hpp"

#include <stdexcept>
#include <string>

#include "firmware/ports/host/bus_adapters.hpp"
#include "firmware/record/record_format.hpp"
#include "firmware/record/replay_hal.hpp"
#include "sim/bus/i2c.hpp"
#include "sim/sensors/random.hpp"

namespace armtwin::firmware::host {

namespace {

// Node time; a delay moves simulated time on and lets the chips run (held truth).
class HostClock final : public hal::Clock {
 public:
  using Advance = void (*)(void* user, int64_t t_ns);
  HostClock(Advance advance, void* user) : advance_(advance), user_(user) {}
  uint64_t micros() const override { return static_cast<uint64_t>(t_ns_ / 1000); }
  void delay_us(uint32_t us) override {
    t_ns_ += static_cast<int64_t>(us) * 1000;
    advance_(user_, t_ns_);
  }
  void set(int64_t t_ns) { t_ns_ = t_ns; }
  int64_t t_ns() const { return t_ns_; }

 private:
  Advance advance_;
  void* user_;
  int64_t t_ns_ = 0;
};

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
        clock(&NodeRig::on_delay, this),
        core(rec_spi, rec_i2c, clock, s.firmware),
        system(sys),
        node(index) {
    if (s.mag_attached) bus.attach(mag_chip);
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
  node::NodeCore core;
  SimulatedSystem* system;
  int node;
  sim::NodeTruth held{};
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

SimulatedSystem::SimulatedSystem(const SimulatedSystemParams& params)
    : params_(params), host_decoder_(&on_host_frame, &host_frames_) {
  for (int i = 0; i < 2; ++i) {
    rig_[i] =
        std::make_unique<NodeRig>(params.node[i], sim::sensors::node_seed(params.seed, i), this, i);
    if (params.record) {
      rig_[i]->rec.resize(record::kFileHeaderBytes);
      record::write_file_header(rig_[i]->rec.data(), static_cast<uint8_t>(i));
    }
  }
  lines_[0] = std::make_unique<SerialLine>(params.slave_uart_baud);
  lines_[1] = std::make_unique<SerialLine>(params.host_uart_baud);
  slave_to_master_ = lines_[0].get();
  master_to_host_ = lines_[1].get();
  slave_port_ = std::make_unique<SerialPort>(slave_to_master_, nullptr);
  master_link_port_ = std::make_unique<SerialPort>(nullptr, slave_to_master_);
  master_host_port_ = std::make_unique<SerialPort>(master_to_host_, nullptr);
  master_ =
      std::make_unique<node::MasterNode>(rig_[0]->core, *master_link_port_, *master_host_port_);
  slave_ = std::make_unique<node::SlaveNode>(rig_[1]->core, *slave_port_);
}

SimulatedSystem::~SimulatedSystem() = default;

void SimulatedSystem::advance_chips(int i, const sim::NodeTruth& truth, int64_t t_ns) {
  NodeRig& r = *rig_[i];
  if (r.chip_started && t_ns <= r.chip_t_ns) return;  // still ahead from the boot delays
  r.imu_chip.advance(truth, t_ns);
  r.mag_chip.advance(truth, t_ns);
  r.chip_t_ns = t_ns;
  r.chip_started = true;
}

void SimulatedSystem::power_up(const sim::TruthSample& s) {
  int64_t end = s.t_ns;
  for (int i = 0; i < 2; ++i) {
    NodeRig& r = *rig_[i];
    r.held = s.node[i];
    r.clock.set(s.t_ns);
    advance_chips(i, r.held, s.t_ns);
    r.block.clear();
    status_[i] = i == 0 ? master_->power_up() : slave_->power_up();
    if (params_.record) append_block(r.rec, record::kKindInit, 0, r.block);
    r.block.clear();
    end = std::max(end, r.clock.t_ns());
  }
  boot_end_ns_ = end;
  powered_ = true;
}

void SimulatedSystem::step(const sim::TruthSample& s) {
  if (powered_ && s.t_ns <= last_t_ns_) {
    throw std::invalid_argument("SimulatedSystem::step: sample time " + std::to_string(s.t_ns) +
                                " ns does not increase");
  }
  last_t_ns_ = s.t_ns;
  if (!powered_) {
    power_up(s);
    return;
  }
  for (int i = 0; i < 2; ++i) advance_chips(i, s.node[i], s.t_ns);
  slave_to_master_->advance(s.t_ns);
  master_to_host_->advance(s.t_ns);
  // Bytes that reached the host side.
  uint8_t buf[256];
  for (std::size_t n; (n = master_to_host_->receive(buf, sizeof buf)) > 0;) {
    host_decoder_.push(buf, n);
  }
  if (s.t_ns < boot_end_ns_) return;  // the nodes are still starting up

  const uint32_t tick = static_cast<uint32_t>(s.k);
  const uint64_t t_us = static_cast<uint64_t>(s.t_ns / 1000);
  // The slave first: its frame of this tick starts on the line now.
  for (int i : {1, 0}) {
    NodeRig& r = *rig_[i];
    r.clock.set(s.t_ns);
    r.block.clear();
    if (i == 1) {
      slave_->tick(tick, t_us);
    } else {
      master_->tick(tick, t_us);
    }
    if (r.block.overrun) throw std::logic_error("SimulatedSystem: record block overrun");
    if (params_.record && r.block.n > 0) {
      append_block(r.rec, record::kKindTick, tick, r.block);
      ++r.rec_ticks;
    }
  }
}

std::vector<HostFrame> SimulatedSystem::take_host_frames() {
  std::vector<HostFrame> out;
  out.swap(host_frames_);
  return out;
}

const node::NodeCore& SimulatedSystem::core(sim::Node n) const {
  return rig_[static_cast<int>(n)]->core;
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

std::vector<uint8_t> SimulatedSystem::record(sim::Node n) const {
  const NodeRig& r = *rig_[static_cast<int>(n)];
  if (!params_.record) throw std::logic_error("SimulatedSystem::record: recording is off");
  std::vector<uint8_t> out = r.rec;
  record::Block end;
  append_block(out, record::kKindEnd, r.rec_ticks, end);
  return out;
}

}  // namespace armtwin::firmware::host
