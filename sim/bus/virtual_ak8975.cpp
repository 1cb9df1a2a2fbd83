#include "sim/bus/virtual_ak8975.hpp"

namespace armtwin::sim::bus {
namespace {
namespace r = ak8975_reg;
}  // namespace

VirtualAk8975::VirtualAk8975(const sensors::Ak8975Params& p, uint64_t seed, uint8_t address7)
    : model_(p, seed), address7_(address7) {}

void VirtualAk8975::power_cycle() {
  pointer_ = 0;
  mode_ = r::kModePowerDown;
  astc_ = 0;
  i2c_disabled_ = false;
  drdy_ = derr_ = hofl_ = false;
  data_.fill(0);
  measuring_ = false;
}

void VirtualAk8975::advance(const NodeTruth& truth, int64_t t_ns) {
  now_ns_ = t_ns;
  if (!measuring_ || t_ns < conversion_end_ns_) return;
  // The field is taken at the first truth sample at or after the end of the conversion.
  last_ = model_.measure(truth, t_ns, self_test_ && (astc_ & r::kAstcSelf) != 0);
  using K = ChipFaultKind;
  if (faults_.active(K::kStuck, t_ns)) {
    faults_.count(K::kStuck);  // the conversion ends, its data registers keep the last value
  } else {
    for (int i = 0; i < 3; ++i) {
      const auto u = static_cast<uint16_t>(last_.counts[i]);
      data_[2 * i] = static_cast<uint8_t>(u & 0xFF);  // little-endian: low byte first
      data_[2 * i + 1] = static_cast<uint8_t>(u >> 8);
    }
  }
  hofl_ = last_.overflow;
  if (!faults_.empty()) {
    if (faults_.hit(K::kHofl, t_ns)) hofl_ = true;
    if (faults_.hit(K::kDerr, t_ns)) derr_ = true;
  }
  drdy_ = true;
  measuring_ = false;
  mode_ = r::kModePowerDown;  // single and self-test measurements end in power-down
}

bool VirtualAk8975::unanswered() {
  if (faults_.empty()) return false;
  using K = ChipFaultKind;
  bool silent = false;
  for (K k : {K::kAbsent, K::kStop}) {
    if (faults_.active(k, now_ns_)) {
      faults_.count(k);
      silent = true;
    }
  }
  return silent || faults_.hit(K::kTransient, now_ns_);
}

uint8_t VirtualAk8975::next_pointer(uint8_t p) {
  if (p == r::kAstc) return 0x00;      // 0x00..0x0C wraps
  if (p == r::kAsaz) return r::kAsax;  // 0x10..0x12 wraps
  return static_cast<uint8_t>(p + 1);
}

uint8_t VirtualAk8975::peek(uint8_t reg) const {
  const auto& p = model_.params();
  switch (reg) {
    case r::kWia: {
      const ChipFault* f = faults_.find(ChipFaultKind::kWrongId, now_ns_);
      return f ? f->id : p.wia;
    }
    case r::kInfo:
      return p.info;
    case r::kSt1:
      return drdy_ ? r::kSt1Drdy : 0;
    case r::kSt2:
      return static_cast<uint8_t>((hofl_ ? r::kSt2Hofl : 0) | (derr_ ? r::kSt2Derr : 0));
    case r::kCntl:
      return mode_;
    case r::kAstc:
      return astc_;
    default:
      break;
  }
  if (reg >= r::kHxl && reg <= r::kHzh) return data_[reg - r::kHxl];
  if (reg >= r::kAsax && reg <= r::kAsaz) {
    return mode_ == r::kModeFuseRom ? model_.fuse_asa()[reg - r::kAsax] : 0;
  }
  return 0;  // RSV, TS1, TS2, I2CDIS and unknown addresses read 0
}

bool VirtualAk8975::read(uint8_t* data, std::size_t n) {
  if (unanswered() || i2c_disabled_) return false;
  const bool fresh = drdy_;
  bool touched = false, read_st2 = false;
  for (std::size_t i = 0; i < n; ++i) {
    const uint8_t reg = pointer_;
    if (reg >= r::kHxl && reg <= r::kHzh) {
      touched = true;
      if (!fresh) derr_ = true;  // data read outside the data-readable period
    }
    data[i] = peek(reg);
    if (reg == r::kWia && faults_.active(ChipFaultKind::kWrongId, now_ns_))
      faults_.count(ChipFaultKind::kWrongId);
    if (reg == r::kSt2) {
      touched = true;
      read_st2 = true;
    }
    pointer_ = next_pointer(pointer_);
  }
  if (touched) drdy_ = false;
  if (read_st2) derr_ = false;
  return true;
}

bool VirtualAk8975::write(const uint8_t* data, std::size_t n) {
  if (unanswered() || i2c_disabled_) return false;
  if (n == 0) return true;
  pointer_ = data[0];
  for (std::size_t i = 1; i < n; ++i) {
    write_reg(pointer_, data[i]);
    pointer_ = next_pointer(pointer_);
  }
  return true;
}

void VirtualAk8975::write_reg(uint8_t reg, uint8_t v) {
  switch (reg) {
    case r::kCntl: {
      const uint8_t m = v & 0x0F;
      if (m == r::kModePowerDown) {
        mode_ = m;
        measuring_ = false;  // abandons a conversion in progress
        return;
      }
      // Other modes only from power-down (the datasheet asks for power-down in between).
      if (mode_ != r::kModePowerDown || measuring_) return;
      if (m == r::kModeSingle || m == r::kModeSelfTest) {
        mode_ = m;
        measuring_ = true;
        self_test_ = (m == r::kModeSelfTest);
        conversion_end_ns_ =
            now_ns_ + static_cast<int64_t>(model_.params().conversion_time_s * 1e9 + 0.5);
      } else if (m == r::kModeFuseRom) {
        mode_ = m;
      }
      return;  // undefined mode values are ignored
    }
    case r::kAstc:
      astc_ = v & r::kAstcSelf;
      return;
    case r::kI2cDis:
      if ((v & 0x01) != 0) i2c_disabled_ = true;
      return;
    default:
      return;  // read-only and unknown registers ignore writes
  }
}

}  // namespace armtwin::sim::bus
