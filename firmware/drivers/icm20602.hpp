// ICM-20602 6-axis IMU over SPI (register map: ../shared/notes/sensors.md, datasheet DS-000176).
// Set to +-2000 dps and +-8 g with the DLPF on and a 1 kHz output rate; read in one 14-byte burst.
#pragma once

#include <cstdint>

#include "firmware/drivers/status.hpp"
#include "firmware/hal/hal.hpp"

namespace armtwin::firmware::drivers {

namespace icm20602 {
inline constexpr uint8_t kSmplrtDiv = 0x19;
inline constexpr uint8_t kConfig = 0x1A;
inline constexpr uint8_t kGyroConfig = 0x1B;
inline constexpr uint8_t kAccelConfig = 0x1C;
inline constexpr uint8_t kAccelConfig2 = 0x1D;
inline constexpr uint8_t kAccelXoutH = 0x3B;
inline constexpr uint8_t kUserCtrl = 0x6A;
inline constexpr uint8_t kPwrMgmt1 = 0x6B;
inline constexpr uint8_t kI2cIf = 0x70;
inline constexpr uint8_t kWhoAmI = 0x75;
inline constexpr uint8_t kWhoAmIValue = 0x12;
inline constexpr uint8_t kReadFlag = 0x80;
inline constexpr uint8_t kBurstBytes = 14;  // accel xyz, temperature, gyro xyz; big-endian int16
}  // namespace icm20602

struct Icm20602Params {
  uint8_t dlpf_cfg = 1;             // CONFIG[2:0]: gyro DLPF, 1 -> 176 Hz at a 1 kHz internal rate
  uint8_t accel_dlpf_cfg = 1;       // ACCEL_CONFIG2[2:0]: accel DLPF, 1 kHz internal rate
  uint8_t smplrt_div = 0;           // output rate = 1 kHz / (1 + div)
  float gravity = 9.80665f;         // [m/s^2 per g] to convert the accelerometer to SI
  uint32_t reset_wait_us = 100000;  // after PWR_MGMT_1.DEVICE_RESET [us]
  uint32_t wake_wait_us = 10000;    // after selecting the PLL clock [us]
};

// One burst read, converted to SI in the chip's axes (= the node's sensor frame S).
struct ImuSample {
  int16_t raw[7] = {};    // ax ay az temp gx gy gz as read
  float f_S[3] = {};      // specific force [m/s^2]
  float omega_S[3] = {};  // angular rate [rad/s]
  float temperature = 0;  // [degC]
};

class Icm20602 {
 public:
  // Full-scale sensitivities of the configuration used (+-8 g, +-2000 dps).
  static constexpr float kAccelLsbPerG = 4096.0f;
  static constexpr float kGyroLsbPerDps = 16.4f;
  static constexpr uint8_t kGyroFsSel2000 = 3;
  static constexpr uint8_t kAccelFsSel8g = 2;

  Icm20602(hal::Spi& spi, hal::Clock& clock, const Icm20602Params& params = {})
      : spi_(spi), clock_(clock), params_(params) {}

  // Reset, wake on the PLL clock, check WHO_AM_I, disable the I2C interface, configure and
  // verify the configuration by reading it back.
  Status init();
  // One 14-byte burst from ACCEL_XOUT_H. Fails if init() did not succeed.
  Status read(ImuSample& out);

  uint8_t who_am_i() const { return who_am_i_; }
  const Icm20602Params& params() const { return params_; }

 private:
  void write_reg(uint8_t reg, uint8_t value);
  uint8_t read_reg(uint8_t reg);

  hal::Spi& spi_;
  hal::Clock& clock_;
  Icm20602Params params_;
  uint8_t who_am_i_ = 0;
  bool ready_ = false;
};

}  // namespace armtwin::firmware::drivers
