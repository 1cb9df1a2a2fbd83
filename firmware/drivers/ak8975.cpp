#include "firmware/drivers/ak8975.hpp"

namespace armtwin::firmware::drivers {

using namespace ak8975;

Status Ak8975::init() {
  counters_ = Ak8975Counters{};
  phase_ = Phase::kInitFuseRom;
  for (;;) {
    uint32_t wait_us = 0;
    const Status s = step_init(wait_us);
    if (s != Status::kInProgress) {
      restart_status_ = s;
      return s;
    }
    clock_.delay_us(wait_us);
  }
}

void Ak8975::begin_restart(uint64_t t_us) {
  phase_ = Phase::kInitFuseRom;
  ready_ = false;
  t_start_us_ = t_us;
  step_wait_us_ = 0;
  restart_status_ = Status::kInProgress;
}

Status Ak8975::step_init(uint32_t& wait_us) {
  const uint8_t a = params_.address7;
  const uint32_t mode_wait = with_clock_margin(params_.mode_wait_us, params_.clock_margin_permille);
  wait_us = mode_wait;
  ready_ = false;
  switch (phase_) {
    case Phase::kInitFuseRom:
      if (!hal::i2c_read_regs(i2c_, a, kWia, &wia_, 1)) break;
      if (wia_ != kWiaValue) {
        phase_ = Phase::kIdle;
        return Status::kWrongId;
      }
      if (!hal::i2c_write_reg(i2c_, a, kCntl, kModeFuseRom)) {
        phase_ = Phase::kIdle;
        return Status::kBusError;
      }
      phase_ = Phase::kInitPowerDown;
      return Status::kInProgress;
    case Phase::kInitPowerDown:
      if (!hal::i2c_read_regs(i2c_, a, kAsax, asa_, 3) ||
          !hal::i2c_write_reg(i2c_, a, kCntl, kModePowerDown)) {
        phase_ = Phase::kIdle;
        return Status::kBusError;
      }
      phase_ = Phase::kInitDone;
      return Status::kInProgress;
    case Phase::kInitDone:
      for (int i = 0; i < 3; ++i) {
        adjust_[i] = (static_cast<float>(asa_[i]) - 128.0f) * 0.5f / 128.0f + 1.0f;
      }
      phase_ = Phase::kIdle;
      ready_ = true;
      return Status::kOk;
    case Phase::kIdle:
    case Phase::kMeasuring:
      break;
  }
  phase_ = Phase::kIdle;
  return Status::kNoDevice;  // WIA not acknowledged
}

bool Ak8975::read_regs_retry(uint8_t reg, uint8_t* out, std::size_t n) {
  for (uint32_t k = 0;; ++k) {
    if (hal::i2c_read_regs(i2c_, params_.address7, reg, out, n)) return true;
    if (k >= params_.read_retries) return false;
    ++counters_.retries;
  }
}

bool Ak8975::poll(uint64_t t_us, MagSample& out) {
  if (restart_status_ == Status::kInProgress) {
    if (t_us - t_start_us_ < step_wait_us_) return false;
    uint32_t wait_us = 0;
    restart_status_ = step_init(wait_us);
    t_start_us_ = t_us;
    step_wait_us_ = wait_us;
    return false;
  }
  if (!ready_) return false;
  const uint8_t a = params_.address7;
  if (phase_ == Phase::kIdle) {
    if (hal::i2c_write_reg(i2c_, a, kCntl, kModeSingle)) {
      phase_ = Phase::kMeasuring;
      t_start_us_ = t_us;
    } else {
      ++counters_.bus_errors;
    }
    return false;
  }

  const uint64_t elapsed = t_us - t_start_us_;
  if (elapsed < params_.measure_wait_us) return false;
  if (elapsed > params_.measure_timeout_us) {
    ++counters_.timeouts;
    phase_ = Phase::kIdle;
    return false;
  }
  uint8_t st1 = 0;
  if (!read_regs_retry(kSt1, &st1, 1)) {
    ++counters_.bus_errors;
    return false;
  }
  if ((st1 & kSt1Drdy) == 0) return false;  // not yet: look again next tick

  // HXL..HZH then ST2; reading ST2 ends the measurement and returns the chip to power-down.
  uint8_t d[7] = {};
  phase_ = Phase::kIdle;
  if (!read_regs_retry(kHxl, d, 7)) {
    ++counters_.bus_errors;
    return false;
  }
  const uint8_t st2 = d[6];
  if (st2 & kSt2Hofl) {
    ++counters_.overflows;
    return false;
  }
  if (st2 & kSt2Derr) {
    ++counters_.read_errors;
    return false;
  }
  float m_ak[3];
  for (int i = 0; i < 3; ++i) {
    out.raw[i] = static_cast<int16_t>(static_cast<uint16_t>(d[2 * i + 1] << 8) | d[2 * i]);
    m_ak[i] = static_cast<float>(out.raw[i]) * adjust_[i] * params_.ut_per_lsb;
  }
  for (int r = 0; r < 3; ++r) {
    float v = 0.0f;
    for (int c = 0; c < 3; ++c) {
      if (params_.R_S_AK[r][c] > 0) v += m_ak[c];
      if (params_.R_S_AK[r][c] < 0) v -= m_ak[c];
    }
    out.m_S[r] = v;
  }
  out.t_us = t_us;
  ++counters_.samples;
  return true;
}

}  // namespace armtwin::firmware::drivers
