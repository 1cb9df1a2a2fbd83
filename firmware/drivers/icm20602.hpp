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
  uint8_t dlpf_cfg = 1;        // CONFIG[2:0]: gyro DLPF, 1 -> 176 Hz at a 1 kHz internal rate
  uint8_t accel_dlpf_cfg = 1;  // ACCEL_CONFIG2[2:0]: accel DLPF, 1 kHz internal rate
  uint8_t smplrt_div = 0;      // output rate = 1 kHz / (1 + div)
  float gravity = 9.80665f;    // [m/s^2 per g] to convert the accelerometer to SI
  // After PWR_MGMT_1.DEVICE_RESET the driver waits reset_wait_us, then reads PWR_MGMT_1 until the
  // reset bit has cleared (a chip still in reset reads 0x00), every reset_poll_us, at most
  // reset_polls times: a node clock running fast ends the first wait early, the poll does not.
  uint32_t reset_wait_us = 100000;  // [us]
  uint32_t reset_poll_us = 1000;    // [us]
  uint32_t reset_polls = 20;
  uint32_t wake_wait_us = 10000;  // after selecting the PLL clock, nominal [us]
  // The nominal waits are lengthened by this on the node's clock [1/1000]: 50 = 5 %, beyond
  // the STM32 HSI RC's +-1 % and a crystal's tens of ppm.
  uint32_t clock_margin_permille = 50;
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
  // verify the configuration by reading it back. Blocks for the waits (power-up).
  Status init();
  // The same sequence without blocking, for a reinitialisation while the loop runs:
  // begin_init(), then step_init() each time the wait it returned in wait_us has passed, until
  // it returns something other than kInProgress (the init's result).
  void begin_init();
  Status step_init(uint32_t& wait_us);
  bool initialising() const { return step_ != InitStep::kIdle; }
  // One 14-byte burst from ACCEL_XOUT_H. Fails if init() did not succeed (kNotInitialised), or
  // with kBusError if the 14 bytes are all 0x00 or all 0xFF (no chip drives MISO: absent, in
  // reset or off the bus); `out` is then unchanged.
  Status read(ImuSample& out);

  uint8_t who_am_i() const { return who_am_i_; }
  const Icm20602Params& params() const { return params_; }

 private:
  enum class InitStep : uint8_t { kIdle, kReset, kPollReset, kCheck };
  void write_reg(uint8_t reg, uint8_t value);
  uint8_t read_reg(uint8_t reg);
  Status configure();

  hal::Spi& spi_;
  hal::Clock& clock_;
  Icm20602Params params_;
  uint8_t who_am_i_ = 0;
  bool ready_ = false;
  InitStep step_ = InitStep::kIdle;
  uint32_t polls_ = 0;
};

}  // namespace armtwin::firmware::drivers
