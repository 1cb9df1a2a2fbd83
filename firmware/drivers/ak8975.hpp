// AK8975 3-axis magnetometer over I2C at 0x0C (register map: ../shared/notes/sensors.md).
// Runs single measurements at its own rate (about 100 Hz) while the IMU loop runs at 1 kHz:
// poll() is called once per 1 kHz tick and performs at most two short transactions, never waits.
#pragma once

#include <cstdint>

#include "firmware/drivers/status.hpp"
#include "firmware/hal/hal.hpp"

namespace armtwin::firmware::drivers {

namespace ak8975 {
inline constexpr uint8_t kAddress = 0x0C;
inline constexpr uint8_t kWia = 0x00;
inline constexpr uint8_t kWiaValue = 0x48;
inline constexpr uint8_t kSt1 = 0x02;
inline constexpr uint8_t kHxl = 0x03;
inline constexpr uint8_t kCntl = 0x0A;
inline constexpr uint8_t kAsax = 0x10;
inline constexpr uint8_t kModePowerDown = 0x00;
inline constexpr uint8_t kModeSingle = 0x01;
inline constexpr uint8_t kModeFuseRom = 0x0F;
inline constexpr uint8_t kSt1Drdy = 0x01;
inline constexpr uint8_t kSt2Derr = 0x04;
inline constexpr uint8_t kSt2Hofl = 0x08;
}  // namespace ak8975

struct Ak8975Params {
  uint8_t address7 = ak8975::kAddress;
  // m_S = R_S_AK * m_AK: the chip's axes into the IMU's axes (x<->y swapped, z negated, as the
  // MPU-9150-family boards mount it). Entries -1, 0, +1.
  int8_t R_S_AK[3][3] = {{0, 1, 0}, {1, 0, 0}, {0, 0, -1}};
  float ut_per_lsb = 0.3f;              // [uT/LSB]
  uint32_t measure_wait_us = 9000;      // first DRDY poll after a start [us]
  uint32_t measure_timeout_us = 20000;  // give up on a measurement and restart [us]
  uint32_t mode_wait_us = 100;          // after a mode change, nominal [us]
  // The mode wait is lengthened by this on the node's clock [1/1000] (5 %, see Icm20602Params).
  uint32_t clock_margin_permille = 50;
  uint32_t read_retries = 1;  // repeats of a NACKed status or data read within one poll
};

struct MagSample {
  int16_t raw[3] = {};  // HX HY HZ as read (chip axes)
  float m_S[3] = {};    // ASA-adjusted, in the IMU's axes [uT]
  uint64_t t_us = 0;    // time the measurement completed (poll that saw DRDY) [us]
};

struct Ak8975Counters {
  uint32_t samples = 0;
  uint32_t overflows = 0;    // ST2.HOFL: |H| beyond range, sample dropped
  uint32_t read_errors = 0;  // ST2.DERR: sample dropped
  uint32_t timeouts = 0;     // no DRDY within measure_timeout_us
  uint32_t bus_errors = 0;   // NACK during a cycle (after the retries)
  uint32_t retries = 0;      // repeated reads after a NACK
};

class Ak8975 {
 public:
  Ak8975(hal::I2c& i2c, hal::Clock& clock, const Ak8975Params& params = {})
      : i2c_(i2c), clock_(clock), params_(params) {}

  // Check WIA, read the fuse-ROM sensitivity adjustment, power down; clears the counters.
  // Blocks for the mode waits (power-up).
  Status init();
  // The same sequence while the loop runs: after begin_restart(t_us), each poll() takes its next
  // step once the mode wait has passed (no waiting); restart_status() is kInProgress until it
  // ends, then the result. The counters are kept.
  void begin_restart(uint64_t t_us);
  Status restart_status() const { return restart_status_; }
  // Advance the single-measurement cycle at time t_us. Returns true when `out` holds a new sample.
  bool poll(uint64_t t_us, MagSample& out);

  bool ready() const { return ready_; }
  uint8_t wia() const { return wia_; }
  const uint8_t* asa() const { return asa_; }
  const Ak8975Counters& counters() const { return counters_; }

 private:
  enum class Phase : uint8_t { kIdle, kMeasuring, kInitFuseRom, kInitPowerDown, kInitDone };
  // One step of the init sequence from phase_ (kInitFuseRom: WIA, fuse-ROM mode;
  // kInitPowerDown: ASA, power-down; kInitDone: the factors). Returns kInProgress with the wait
  // before the next step in wait_us, or the result.
  Status step_init(uint32_t& wait_us);
  bool read_regs_retry(uint8_t reg, uint8_t* out, std::size_t n);

  hal::I2c& i2c_;
  hal::Clock& clock_;
  Ak8975Params params_;
  uint8_t wia_ = 0;
  uint8_t asa_[3] = {128, 128, 128};
  float adjust_[3] = {1, 1, 1};  // ASA factor (ASA - 128) * 0.5 / 128 + 1
  bool ready_ = false;
  Phase phase_ = Phase::kIdle;
  uint64_t t_start_us_ = 0;
  uint32_t step_wait_us_ = 0;  // restart: wait before the next step [us]
  Status restart_status_ = Status::kNotInitialised;
  Ak8975Counters counters_;
};

}  // namespace armtwin::firmware::drivers
