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
  ready_ = false;
  write_reg(kPwrMgmt1, 0x80);  // DEVICE_RESET
  clock_.delay_us(params_.reset_wait_us);
  write_reg(kPwrMgmt1, 0x01);  // SLEEP off, CLKSEL = 1 (PLL when ready)
  clock_.delay_us(params_.wake_wait_us);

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
  ready_ = true;
  return Status::kOk;
}

Status Icm20602::read(ImuSample& out) {
  if (!ready_) return Status::kNotInitialised;
  uint8_t tx[1 + kBurstBytes] = {static_cast<uint8_t>(kAccelXoutH | kReadFlag)};
  uint8_t rx[1 + kBurstBytes] = {};
  spi_.transaction(tx, rx, sizeof tx);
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
