#include "firmware/drivers/icm20602.hpp"

namespace armtwin::firmware::drivers {

using namespace icm20602;

void Icm20602::write_reg(uint8_t reg, uint8_t value) {
  const uint8_t tx[2] = {static_cast<uint8_t>(reg & 0x7F), value};
  spi_.transaction(tx, nullptr, 2);
}

uint8_t Icm20602::read_reg(uint8_t reg) {
  const uint8_t tx[2] = {static_cast<uint8_t>(reg | kReadFlag), 0};
  uint8_t rx[2] = {0, 0};
  spi_.transaction(tx, rx, 2);
  return rx[1];
}

Status Icm20602::init() {
  begin_init();
  for (;;) {
    uint32_t wait_us = 0;
    const Status s = step_init(wait_us);
    if (s != Status::kInProgress) return s;
    clock_.delay_us(wait_us);
  }
}

void Icm20602::begin_init() {
  ready_ = false;
  step_ = InitStep::kReset;
  polls_ = 0;
}

Status Icm20602::step_init(uint32_t& wait_us) {
  wait_us = 0;
  switch (step_) {
    case InitStep::kIdle:
      return ready_ ? Status::kOk : Status::kNotInitialised;
    case InitStep::kReset:
      write_reg(kPwrMgmt1, 0x80);  // DEVICE_RESET
      wait_us = params_.reset_wait_us;
      step_ = InitStep::kPollReset;
      return Status::kInProgress;
    case InitStep::kPollReset: {
      const uint8_t v = read_reg(kPwrMgmt1);
      if (v == 0xFF) {  // MISO floats high: nothing on the bus
        who_am_i_ = v;
        step_ = InitStep::kIdle;
        return Status::kNoDevice;
      }
      // Still in reset (reads 0x00, or DEVICE_RESET still set): look again, a bounded number of
      // times; then go on, and WHO_AM_I tells what answers.
      if ((v == 0x00 || (v & 0x80) != 0) && ++polls_ < params_.reset_polls) {
        wait_us = params_.reset_poll_us;
        return Status::kInProgress;
      }
      write_reg(kPwrMgmt1, 0x01);  // SLEEP off, CLKSEL = 1 (PLL when ready)
      wait_us = with_clock_margin(params_.wake_wait_us, params_.clock_margin_permille);
      step_ = InitStep::kCheck;
      return Status::kInProgress;
    }
    case InitStep::kCheck: {
      step_ = InitStep::kIdle;
      const Status s = configure();
      ready_ = s == Status::kOk;
      return s;
    }
  }
  return Status::kNotInitialised;
}

Status Icm20602::configure() {
  who_am_i_ = read_reg(kWhoAmI);
  // A floating or absent MISO reads all ones or all zeros.
  if (who_am_i_ == 0x00 || who_am_i_ == 0xFF) return Status::kNoDevice;
  if (who_am_i_ != kWhoAmIValue) return Status::kWrongId;

  write_reg(kI2cIf, 0x40);  // I2C_IF_DIS: SPI only
  write_reg(kSmplrtDiv, params_.smplrt_div);
  write_reg(kConfig, params_.dlpf_cfg & 0x07);
  write_reg(kGyroConfig, static_cast<uint8_t>(kGyroFsSel2000 << 3));  // FCHOICE_B = 0: DLPF on
  write_reg(kAccelConfig, static_cast<uint8_t>(kAccelFsSel8g << 3));
  write_reg(kAccelConfig2, params_.accel_dlpf_cfg & 0x07);  // ACCEL_FCHOICE_B = 0

  if (read_reg(kSmplrtDiv) != params_.smplrt_div ||
      (read_reg(kConfig) & 0x07) != (params_.dlpf_cfg & 0x07) ||
      (read_reg(kGyroConfig) & 0x1B) != (kGyroFsSel2000 << 3) ||
      (read_reg(kAccelConfig) & 0x18) != (kAccelFsSel8g << 3)) {
    return Status::kConfigMismatch;
  }
  return Status::kOk;
}

Status Icm20602::read(ImuSample& out) {
  if (!ready_) return Status::kNotInitialised;
  uint8_t tx[1 + kBurstBytes] = {static_cast<uint8_t>(kAccelXoutH | kReadFlag)};
  uint8_t rx[1 + kBurstBytes] = {};
  spi_.transaction(tx, rx, sizeof tx);
  bool all_low = true, all_high = true;
  for (int i = 1; i <= kBurstBytes; ++i) {
    all_low = all_low && rx[i] == 0x00;
    all_high = all_high && rx[i] == 0xFF;
  }
  if (all_low || all_high) return Status::kBusError;
  for (int i = 0; i < 7; ++i) {
    out.raw[i] = static_cast<int16_t>(static_cast<uint16_t>(rx[1 + 2 * i] << 8) | rx[2 + 2 * i]);
  }
  // Constants folded once so host and target perform the same single multiplication.
  constexpr float kDegToRad = 0.017453292519943295f;
  const float accel_scale = params_.gravity / kAccelLsbPerG;
  const float gyro_scale = kDegToRad / kGyroLsbPerDps;
  for (int i = 0; i < 3; ++i) {
    out.f_S[i] = static_cast<float>(out.raw[i]) * accel_scale;
    out.omega_S[i] = static_cast<float>(out.raw[4 + i]) * gyro_scale;
  }
  out.temperature = static_cast<float>(out.raw[3]) / 326.8f + 25.0f;
  return Status::kOk;
}

}  // namespace armtwin::firmware::drivers
