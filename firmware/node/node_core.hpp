// One sensor node's measurement chain, shared by both roles and every port: drivers, power-up
// (level start and zero-drift calibration), and the 1 kHz Mahony-EKF update. Fixed-size storage.
#pragma once

#include <cstdint>

#include "firmware/drivers/ak8975.hpp"
#include "firmware/drivers/icm20602.hpp"
#include "firmware/hal/hal.hpp"
#include "fusion/mahony_ekf.hpp"

namespace armtwin::firmware::node {

using Real = float;  // the firmware runs in float on the host too, so both builds agree bit for bit

struct NodeParams {
  drivers::Icm20602Params imu{};
  drivers::Ak8975Params mag{};
  fusion::MahonyEkfParams<Real> fusion{};
  Real dt_s = Real(0.001);            // loop period [s]
  uint32_t tick_us = 1000;            // loop period [us]
  uint32_t calibration_ticks = 1000;  // static zero-drift period after power-up [ticks]
  // The paper's level power-up taken at its word: the node lies level during calibration, so the
  // horizontal part of the mean specific force is accelerometer offset and is subtracted from
  // then on. Wrong if the node is not level at power-up, hence off by default.
  bool level_accel_calibration = false;
};

enum class NodePhase : uint8_t {
  kOff = 0,          // power_up() not yet called
  kFault = 1,        // the IMU failed init or a read: the node does not run
  kCalibrating = 2,  // static period: averaging gyro (zero drift), accelerometer, magnetometer
  kRunning = 3,      // fusion at 1 kHz
};

// What the node computed on the last tick.
struct NodeOutput {
  uint32_t tick = 0;                   // tick number of the sample
  uint64_t t_us = 0;                   // its time [us]
  Real rpy_mahony[3] = {};             // before correction [rad]
  Real rpy_ekf[3] = {};                // after correction (Mahony-EKF) [rad]
  Real q_mahony_WS[4] = {1, 0, 0, 0};  // Mahony's quaternion, w x y z
  bool mag_used = false;               // the last Mahony update used the magnetometer
  bool updated = false;                // this tick ran a fusion update
};

// The calibrated sensor sample of one tick (after zero-drift subtraction).
struct NodeSample {
  Real omega_S[3] = {};  // [rad/s], gyro bias removed
  Real f_S[3] = {};      // [m/s^2]
  Real m_S[3] = {};      // last magnetometer sample [uT]
  bool m_fresh = false;  // m_S arrived this tick
  bool m_have = false;   // at least one magnetometer sample exists
};

class NodeCore {
 public:
  NodeCore(hal::Spi& spi, hal::I2c& i2c, hal::Clock& clock, const NodeParams& params);

  // Init both chips. An IMU failure is fatal (phase kFault, its status returned); a magnetometer
  // failure is reported by mag_status() and the node runs 6-axis without it.
  drivers::Status power_up();

  // One 1 kHz tick at node time t_us = sample(t_us) then update(). sample() does all bus traffic;
  // update() is pure computation (the part whose instructions the target port counts).
  void tick(uint32_t tick, uint64_t t_us) {
    sample(tick, t_us);
    update();
  }
  void sample(uint32_t tick, uint64_t t_us);
  void update();

  NodePhase phase() const { return phase_; }
  drivers::Status imu_status() const { return imu_status_; }
  drivers::Status mag_status() const { return mag_status_; }
  const NodeOutput& output() const { return out_; }
  const NodeSample& last_sample() const { return sample_; }
  const Real* gyro_bias_rad_s() const { return gyro_bias_; }
  const drivers::Ak8975Counters& mag_counters() const { return mag_.counters(); }
  const fusion::MahonyEkf<Real>& fusion() const { return fusion_; }
  const NodeParams& params() const { return params_; }

 private:
  void finish_calibration();

  NodeParams params_;
  drivers::Icm20602 imu_;
  drivers::Ak8975 mag_;
  fusion::MahonyEkf<Real> fusion_;
  NodePhase phase_ = NodePhase::kOff;
  drivers::Status imu_status_ = drivers::Status::kNotInitialised;
  drivers::Status mag_status_ = drivers::Status::kNotInitialised;

  drivers::ImuSample imu_raw_{};
  drivers::MagSample mag_raw_{};
  bool imu_ok_ = false;
  NodeSample sample_{};
  NodeOutput out_{};

  // Calibration sums of raw counts (exact in integers) and of the magnetometer in uT.
  uint32_t calib_n_ = 0;
  int32_t sum_gyro_[3] = {};
  int32_t sum_accel_[3] = {};
  uint32_t calib_mag_n_ = 0;
  Real sum_mag_[3] = {};
  Real gyro_bias_[3] = {};
  Real accel_offset_[3] = {};  // level calibration: x, y offsets [m/s^2]; z stays 0
};

}  // namespace armtwin::firmware::node
