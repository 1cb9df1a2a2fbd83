#include "firmware/node/node_core.hpp"

namespace armtwin::firmware::node {

using drivers::Status;

NodeCore::NodeCore(hal::Spi& spi, hal::I2c& i2c, hal::Clock& clock, const NodeParams& params)
    : params_(params),
      imu_(spi, clock, params.imu),
      mag_(i2c, clock, params.mag),
      fusion_(params.fusion, params.dt_s) {}

Status NodeCore::power_up() {
  imu_status_ = imu_.init();
  mag_status_ = mag_.init();
  if (mag_status_ != Status::kOk) {
    // Never silently use a missing or wrong magnetometer: run 6-axis.
    auto p = params_.fusion;
    p.mahony.use_magnetometer = false;
    fusion_.setup(p, params_.dt_s);
  }
  calib_n_ = 0;
  calib_mag_n_ = 0;
  phase_ = imu_status_ == Status::kOk ? NodePhase::kCalibrating : NodePhase::kFault;
  return imu_status_;
}

void NodeCore::sample(uint32_t tick, uint64_t t_us) {
  out_.tick = tick;
  out_.t_us = t_us;
  imu_ok_ = false;
  if (phase_ != NodePhase::kCalibrating && phase_ != NodePhase::kRunning) return;
  const Status s = imu_.read(imu_raw_);
  if (s != Status::kOk) {
    imu_status_ = s;
    phase_ = NodePhase::kFault;
    return;
  }
  imu_ok_ = true;
  sample_.m_fresh = false;
  if (mag_status_ == Status::kOk && mag_.poll(t_us, mag_raw_)) {
    sample_.m_fresh = true;
    sample_.m_have = true;
    for (int i = 0; i < 3; ++i) sample_.m_S[i] = mag_raw_.m_S[i];
  }
}

void NodeCore::update() {
  out_.updated = false;
  if (!imu_ok_) return;
  if (phase_ == NodePhase::kCalibrating) {
    for (int i = 0; i < 3; ++i) {
      sum_gyro_[i] += imu_raw_.raw[4 + i];
      sum_accel_[i] += imu_raw_.raw[i];
      if (sample_.m_fresh) sum_mag_[i] += sample_.m_S[i];
    }
    if (sample_.m_fresh) ++calib_mag_n_;
    if (++calib_n_ >= params_.calibration_ticks) finish_calibration();
    return;
  }
  for (int i = 0; i < 3; ++i) {
    sample_.omega_S[i] = imu_raw_.omega_S[i] - gyro_bias_[i];
    sample_.f_S[i] = imu_raw_.f_S[i] - accel_offset_[i];
  }
  using V = fusion::Vec3<Real>;
  fusion_.update(V(sample_.omega_S[0], sample_.omega_S[1], sample_.omega_S[2]),
                 V(sample_.f_S[0], sample_.f_S[1], sample_.f_S[2]),
                 V(sample_.m_S[0], sample_.m_S[1], sample_.m_S[2]), params_.dt_s, sample_.m_fresh);
  const auto before = fusion_.eulerBefore();
  const auto after = fusion_.eulerAfter();
  const auto& q = fusion_.quatBefore_WS();
  out_.rpy_mahony[0] = before.roll_rad;
  out_.rpy_mahony[1] = before.pitch_rad;
  out_.rpy_mahony[2] = before.yaw_rad;
  out_.rpy_ekf[0] = after.roll_rad;
  out_.rpy_ekf[1] = after.pitch_rad;
  out_.rpy_ekf[2] = after.yaw_rad;
  out_.q_mahony_WS[0] = q.w;
  out_.q_mahony_WS[1] = q.x;
  out_.q_mahony_WS[2] = q.y;
  out_.q_mahony_WS[3] = q.z;
  out_.mag_used = fusion_.mahony().lastMagUsed();
  out_.updated = true;
}

void NodeCore::finish_calibration() {
  // Zero drift: the mean gyro reading over the static period, subtracted from now on.
  const Real n = static_cast<Real>(calib_n_);
  // The same scale factors the driver applies, so bias and sample agree to the bit.
  const Real gyro_scale = Real(0.017453292519943295) / drivers::Icm20602::kGyroLsbPerDps;
  const Real accel_scale = params_.imu.gravity / drivers::Icm20602::kAccelLsbPerG;
  fusion::Vec3<Real> f_mean, m_mean = fusion::Vec3<Real>::Zero();
  for (int i = 0; i < 3; ++i) {
    gyro_bias_[i] = static_cast<Real>(sum_gyro_[i]) / n * gyro_scale;
    f_mean[i] = static_cast<Real>(sum_accel_[i]) / n * accel_scale;
    if (calib_mag_n_ > 0) m_mean[i] = sum_mag_[i] / static_cast<Real>(calib_mag_n_);
  }
  if (params_.level_accel_calibration) {
    // Lying level, the sensor should read (0, 0, g): what it reads across is offset.
    accel_offset_[0] = f_mean[0];
    accel_offset_[1] = f_mean[1];
    f_mean[0] = Real(0);
    f_mean[1] = Real(0);
  }
  // Level start: the first fusion update with the static means initialises Mahony's attitude
  // from gravity and the field (yaw = 0 without a magnetometer) and the EKF from Mahony.
  fusion_.reset();
  fusion_.update(fusion::Vec3<Real>::Zero(), f_mean, m_mean, params_.dt_s, calib_mag_n_ > 0);
  phase_ = NodePhase::kRunning;
}

}  // namespace armtwin::firmware::node
