#include "sim/bus/virtual_icm20602.hpp"

namespace armtwin::sim::bus {
namespace {

namespace r = icm20602_reg;

sensors::Icm20602Params with_reset_config(sensors::Icm20602Params p) {
  p.config = sensors::Icm20602Config{0, 0, 0, 0, 0, 0, 0};
  return p;
}

// Registers a driver may write; every other address ignores writes.
bool writable(uint8_t reg) {
  switch (reg) {
    case r::kSmplrtDiv:
    case r::kConfig:
    case r::kGyroConfig:
    case r::kAccelConfig:
    case r::kAccelConfig2:
    case r::kLpModeCfg:
    case 0x20:
    case 0x21:
    case 0x22:  // ACCEL_WOM_X/Y/Z_THR: stored, no wake-on-motion
    case r::kFifoEn:
    case r::kIntPinCfg:
    case r::kIntEnable:
    case r::kAccelIntelCtrl:
    case r::kUserCtrl:
    case r::kPwrMgmt1:
    case r::kPwrMgmt2:
    case r::kI2cIf:
      return true;
    default:
      return false;
  }
}

void put_be(std::array<uint8_t, 128>& regs, uint8_t at, int16_t v) {
  const auto u = static_cast<uint16_t>(v);
  regs[at] = static_cast<uint8_t>(u >> 8);
  regs[at + 1] = static_cast<uint8_t>(u & 0xFF);
}

}  // namespace

VirtualIcm20602::VirtualIcm20602(const sensors::Icm20602Params& p, uint64_t seed)
    : p_(p), model_(with_reset_config(p), seed) {
  reset_registers();
}

void VirtualIcm20602::reset_registers() {
  regs_.fill(0);
  regs_[r::kPwrMgmt1] = r::kPwrMgmt1Reset;
  shown_ = sensors::Icm20602Sample{};
  apply_config();
}

void VirtualIcm20602::power_cycle() {
  reset_registers();
  in_reset_ = false;
  pending_ = false;
  byte_index_ = 0;
}

void VirtualIcm20602::apply_config() {
  sensors::Icm20602Config c;
  c.smplrt_div = regs_[r::kSmplrtDiv];
  c.dlpf_cfg = regs_[r::kConfig] & 0x07;
  c.gyro_fchoice_b = regs_[r::kGyroConfig] & 0x03;
  c.gyro_fs_sel = (regs_[r::kGyroConfig] >> 3) & 0x03;
  c.accel_fs_sel = (regs_[r::kAccelConfig] >> 3) & 0x03;
  c.a_dlpf_cfg = regs_[r::kAccelConfig2] & 0x07;
  c.accel_fchoice_b = (regs_[r::kAccelConfig2] >> 3) & 0x01;
  if (!(c == model_.config())) model_.configure(c);
}

void VirtualIcm20602::show(const sensors::Icm20602Sample& s) {
  // PWR_MGMT_2 standby bits and TEMP_DIS hold the affected registers at their last value.
  const uint8_t stby = regs_[r::kPwrMgmt2];
  for (int i = 0; i < 3; ++i) {
    if ((stby & (0x20 >> i)) == 0) {
      put_be(regs_, static_cast<uint8_t>(r::kAccelXoutH + 2 * i), s.accel_counts[i]);
      shown_.accel_counts[i] = s.accel_counts[i];
      shown_.f_S[i] = s.f_S[i];
    }
    if ((stby & (0x04 >> i)) == 0) {
      put_be(regs_, static_cast<uint8_t>(r::kGyroXoutH + 2 * i), s.gyro_counts[i]);
      shown_.gyro_counts[i] = s.gyro_counts[i];
      shown_.omega_S[i] = s.omega_S[i];
    }
  }
  if ((regs_[r::kPwrMgmt1] & r::kPwr1TempDis) == 0) {
    put_be(regs_, r::kTempOutH, s.temp_counts);
    shown_.temp_counts = s.temp_counts;
    shown_.temp_C = s.temp_C;
  }
  shown_.t_ns = s.t_ns;
  regs_[r::kIntStatus] |= 0x01;  // DATA_RDY_INT
}

void VirtualIcm20602::show_faulted(sensors::Icm20602Sample s) {
  if (!faults_.empty()) {
    using K = ChipFaultKind;
    if (faults_.active(K::kStuck, now_ns_)) {
      faults_.count(K::kStuck);
      regs_[r::kIntStatus] |= 0x01;  // a new sample is signalled, its registers do not change
      return;
    }
    const auto full_scale = [](int16_t c) { return c >= 0 ? int16_t{32767} : int16_t{-32768}; };
    if (faults_.active(K::kSaturateAcc, now_ns_)) {
      faults_.count(K::kSaturateAcc);
      for (auto& c : s.accel_counts) c = full_scale(c);
    }
    if (faults_.active(K::kSaturateGyro, now_ns_)) {
      faults_.count(K::kSaturateGyro);
      for (auto& c : s.gyro_counts) c = full_scale(c);
    }
  }
  show(s);
}

void VirtualIcm20602::advance(const NodeTruth& truth, int64_t t_ns) {
  now_ns_ = t_ns;
  if (in_reset_ && t_ns >= reset_until_ns_) in_reset_ = false;
  // The model runs whatever the power state, so the noise streams do not depend on driver timing.
  const int n = model_.advance(truth, t_ns);
  const bool clock_stopped = (regs_[r::kPwrMgmt1] & 0x07) == 0x07;
  if (n == 0 || in_reset_ || asleep() || clock_stopped) return;
  if (selected_) {
    pending_ = true;  // keep a burst read consistent: update when CS is released
    pending_sample_ = model_.latest();
  } else {
    show_faulted(model_.latest());
  }
}

void VirtualIcm20602::select() {
  selected_ = true;
  byte_index_ = 0;
  silent_ = false;
  if (faults_.empty()) return;
  using K = ChipFaultKind;
  for (K k : {K::kAbsent, K::kStop}) {
    if (faults_.active(k, now_ns_)) {
      faults_.count(k);
      silent_ = true;
    }
  }
  if (!silent_) silent_ = faults_.hit(K::kTransient, now_ns_);
}

void VirtualIcm20602::deselect() {
  selected_ = false;
  if (pending_) {
    pending_ = false;
    show_faulted(pending_sample_);
  }
}

uint8_t VirtualIcm20602::transfer(uint8_t mosi) {
  if (!selected_ || silent_) return 0xFF;  // CS high or no answer: MISO floats (pulled up)
  if (byte_index_++ == 0) {
    reading_ = (mosi & r::kReadFlag) != 0;
    addr_ = mosi & 0x7F;
    return 0x00;
  }
  uint8_t out = 0x00;
  if (reading_) {
    out = read_reg(addr_);
  } else {
    write_reg(addr_, mosi);
  }
  if (addr_ != r::kFifoRW) addr_ = (addr_ + 1) & 0x7F;  // auto-increment, wraps at 0x7F
  return out;
}

uint8_t VirtualIcm20602::peek(uint8_t reg) const {
  reg &= 0x7F;
  if (in_reset_) return 0x00;
  if (reg == r::kWhoAmI) {
    const ChipFault* f = faults_.find(ChipFaultKind::kWrongId, now_ns_);
    return f ? f->id : p_.who_am_i;
  }
  return regs_[reg];  // unknown and unmodelled addresses hold 0
}

uint8_t VirtualIcm20602::read_reg(uint8_t reg) {
  const uint8_t v = peek(reg);
  if (!in_reset_ && reg == r::kWhoAmI && faults_.active(ChipFaultKind::kWrongId, now_ns_))
    faults_.count(ChipFaultKind::kWrongId);
  if (!in_reset_ && reg == r::kIntStatus) regs_[r::kIntStatus] = 0;  // cleared by reading
  return v;
}

void VirtualIcm20602::write_reg(uint8_t reg, uint8_t v) {
  if (in_reset_ || !writable(reg)) return;
  if (reg == r::kPwrMgmt1 && (v & r::kPwr1DeviceReset) != 0) {
    reset_registers();  // the reset bit clears itself
    in_reset_ = true;
    reset_until_ns_ = now_ns_ + static_cast<int64_t>(p_.reset_time_s * 1e9);
    return;
  }
  regs_[reg] = v;
  if (reg >= r::kSmplrtDiv && reg <= r::kAccelConfig2) apply_config();
}

}  // namespace armtwin::sim::bus
