#include "firmware/node/node_core.hpp"

namespace armtwin::firmware::node {

using drivers::Status;

NodeCore::NodeCore(hal::Spi& spi, hal::I2c& i2c, hal::Clock& clock, const NodeParams& params)
    : params_(params),
      imu_(spi, clock, params.imu),
      mag_(i2c, clock, params.mag),
      fusion_(params.fusion, params.dt_s),
      mahony_(params.fusion.mahony, params.dt_s),
      madgwick_(params.madgwick, params.dt_s),
      vqf_(params.vqf, params.dt_s, magnetometer_period_s(params)) {
  out_.algorithm = params.algorithm;
}

void NodeCore::setup_filters(bool use_mag) {
  auto p = params_.fusion;
  auto g = params_.madgwick;
  auto v = params_.vqf;
  if (!use_mag) {
    p.mahony.use_magnetometer = false;
    g.use_magnetometer = false;
    v.use_magnetometer = false;
  }
  fusion_.setup(p, params_.dt_s);
  mahony_.setup(p.mahony, params_.dt_s);
  madgwick_.setup(g, params_.dt_s);
  vqf_.setup(v, params_.dt_s, magnetometer_period_s(params_));
}

Status NodeCore::power_up() {
  imu_status_ = imu_.init();
  mag_status_ = mag_.init();
  if (mag_status_ != Status::kOk) {
    // Never silently use a missing or wrong magnetometer: whichever filter runs, 6-axis.
    setup_filters(false);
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
  // The other filters out of line, so the Mahony-EKF's path stays as it is.
  if (params_.algorithm != FusionAlgorithm::kMahonyEkf) {
    update_other_filter();
    return;
  }
  using V = fusion::Vec3<Real>;
  fusion_.update(V(sample_.omega_S[0], sample_.omega_S[1], sample_.omega_S[2]),
                 V(sample_.f_S[0], sample_.f_S[1], sample_.f_S[2]),
                 V(sample_.m_S[0], sample_.m_S[1], sample_.m_S[2]), params_.dt_s, sample_.m_fresh);
  set_output(fusion_.eulerBefore(), fusion_.eulerAfter(), fusion_.quatBefore_WS(),
             fusion_.mahony().lastMagUsed());
}

void NodeCore::update_other_filter() {
  using V = fusion::Vec3<Real>;
  const V omega_S(sample_.omega_S[0], sample_.omega_S[1], sample_.omega_S[2]);
  const V f_S(sample_.f_S[0], sample_.f_S[1], sample_.f_S[2]);
  const V m_S(sample_.m_S[0], sample_.m_S[1], sample_.m_S[2]);
  switch (params_.algorithm) {
    case FusionAlgorithm::kMahonyEkf:
      return;  // update() runs it
    case FusionAlgorithm::kMahony: {
      mahony_.update(omega_S, f_S, m_S, params_.dt_s, sample_.m_fresh);
      const auto e = mahony_.euler();
      set_output(e, e, mahony_.quat_WS(), mahony_.lastMagUsed());
      return;
    }
    case FusionAlgorithm::kMadgwick: {
      madgwick_.update(omega_S, f_S, m_S, params_.dt_s, sample_.m_fresh);
      const auto e = madgwick_.euler();
      set_output(e, e, madgwick_.quat_WS(), madgwick_.lastMagUsed());
      return;
    }
    case FusionAlgorithm::kVqf: {
      vqf_.update(omega_S, f_S, m_S, params_.dt_s, sample_.m_fresh);
      const auto q = vqf_.quat_WS();
      const auto e = fusion::toEuler(q);
      set_output(e, e, q, sample_.m_fresh && vqf_.params().use_magnetometer);
      return;
    }
  }
}

void NodeCore::set_output(const fusion::EulerAngles<Real>& before,
                          const fusion::EulerAngles<Real>& after, const fusion::Quat<Real>& q_WS,
                          bool mag_used) {
  out_.rpy_mahony[0] = before.roll_rad;
  out_.rpy_mahony[1] = before.pitch_rad;
  out_.rpy_mahony[2] = before.yaw_rad;
  out_.rpy_ekf[0] = after.roll_rad;
  out_.rpy_ekf[1] = after.pitch_rad;
  out_.rpy_ekf[2] = after.yaw_rad;
  out_.q_mahony_WS[0] = q_WS.w;
  out_.q_mahony_WS[1] = q_WS.x;
  out_.q_mahony_WS[2] = q_WS.y;
  out_.q_mahony_WS[3] = q_WS.z;
  out_.mag_used = mag_used;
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
  // Madgwick initialises the same way; VQF starts its low-pass filters on these means.
  const auto zero = fusion::Vec3<Real>::Zero();
  const bool m_have = calib_mag_n_ > 0;
  auto start = [&](auto& filter) {
    filter.reset();
    filter.update(zero, f_mean, m_mean, params_.dt_s, m_have);
  };
  switch (params_.algorithm) {
    case FusionAlgorithm::kMahonyEkf:
      start(fusion_);
      break;
    case FusionAlgorithm::kMahony:
      start(mahony_);
      break;
    case FusionAlgorithm::kMadgwick:
      start(madgwick_);
      break;
    case FusionAlgorithm::kVqf:
      start(vqf_);
      break;
  }
  phase_ = NodePhase::kRunning;
}

}  // namespace armtwin::firmware::node
