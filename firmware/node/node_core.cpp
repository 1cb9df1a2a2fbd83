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

Status NodeCore::power_up(uint32_t boots_before) {
  // All state from scratch, as after a reset of the chip.
  health_ = NodeHealth(params_.health);
  health_.counters().boots = boots_before;
  status_word_ = 0;
  imu_fail_ticks_ = 0;
  imu_lost_ = false;
  acc_gate_ = gyro_stuck_ = false;
  acc_same_ = gyro_same_ = mag_same_ = 0;
  held_run_ticks_ = 0;
  first_tick_ = true;
  imu_ok_ = false;
  sample_ = NodeSample{};
  out_ = NodeOutput{};
  out_.algorithm = params_.algorithm;
  for (int i = 0; i < 3; ++i) gyro_bias_[i] = accel_offset_[i] = Real(0);
  fusion_.reset();
  mahony_.reset();
  madgwick_.reset();
  vqf_.reset();
  guard_seen_ = guard_resets();

  imu_status_ = imu_.init();
  mag_status_ = mag_.init();
  mag_seen_ = mag_.counters();
  // Never silently use a missing or wrong magnetometer: whichever filter runs, 6-axis.
  setup_filters(mag_status_ == Status::kOk);
  calib_restarts_ = 0;
  start_calibration();
  phase_ = imu_status_ == Status::kOk ? NodePhase::kCalibrating : NodePhase::kFault;
  return imu_status_;
}

namespace {
HealthBit imu_fault_bit(Status s) {
  switch (s) {
    case Status::kWrongId:
      return HealthBit::kImuWrongId;
    case Status::kConfigMismatch:
      return HealthBit::kImuConfigMismatch;
    default:
      return HealthBit::kImuAbsent;
  }
}
}  // namespace

void NodeCore::sample(uint32_t tick, uint64_t t_us) {
  out_.tick = tick;
  out_.t_us = t_us;
  imu_ok_ = false;
  sample_.m_fresh = false;
  if (phase_ == NodePhase::kOff) return;
  if (first_tick_) {
    // The periods of the retries and the magnetometer's age count from the loop's start.
    first_tick_ = false;
    imu_next_reinit_tick_ = tick + params_.health.imu_reinit_every_ticks;
    mag_next_reinit_tick_ = tick + params_.health.mag_reinit_every_ticks;
    mag_last_us_ = t_us;
  }
  if (health_.counters().boots > 0) raise(HealthBit::kResetSeen, HealthAction::kReport);
  sample_imu(tick, t_us);
  sample_mag(tick, t_us);
}

void NodeCore::step_imu_reinit(uint32_t tick, uint64_t t_us) {
  const HealthParams& hp = params_.health;
  if (!imu_.initialising()) {
    if (tick < imu_next_reinit_tick_) return;
    imu_.begin_init();
    ++health_.counters().imu_reinit_attempts;
    imu_step_due_us_ = t_us;
  }
  raise(HealthBit::kReinitialising, HealthAction::kReinitialise);
  if (t_us < imu_step_due_us_) return;
  // Every step of the sequence is a few short transactions: nothing here waits.
  uint32_t wait_us = 0;
  const Status s = imu_.step_init(wait_us);
  if (s == Status::kInProgress) {
    imu_step_due_us_ = t_us + wait_us;
    return;
  }
  imu_next_reinit_tick_ = tick + hp.imu_reinit_every_ticks;
  imu_status_ = s;
  if (s != Status::kOk) return;
  ++health_.counters().imu_reinit_ok;
  imu_fail_ticks_ = 0;
  acc_same_ = gyro_same_ = 0;
  if (phase_ == NodePhase::kFault) {
    // First time up: calibrate as at power-up.
    start_calibration();
    phase_ = NodePhase::kCalibrating;
  }
  imu_lost_ = false;
}

void NodeCore::sample_imu(uint32_t tick, uint64_t t_us) {
  const HealthParams& hp = params_.health;
  if (phase_ == NodePhase::kFault) {
    raise(imu_fault_bit(imu_status_), HealthAction::kReinitialise);
    step_imu_reinit(tick, t_us);
    if (phase_ == NodePhase::kFault || imu_.initialising()) return;
  }
  if (imu_lost_ || imu_.initialising()) {
    raise(HealthBit::kImuLost, HealthAction::kReinitialise);
    step_imu_reinit(tick, t_us);
    if (imu_lost_ || imu_.initialising()) return;
  }
  // A failed burst (all 0x00 / 0xFF) is repeated within the tick, a bounded number of times.
  Status s = imu_.read(imu_raw_);
  for (uint32_t k = 0; s == Status::kBusError && k < hp.imu_read_retries; ++k) {
    ++health_.counters().imu_bus_errors;
    ++health_.counters().imu_retries;
    raise(HealthBit::kImuBusError, HealthAction::kRetry);
    s = imu_.read(imu_raw_);
  }
  if (s != Status::kOk) {
    ++health_.counters().imu_bus_errors;
    raise(HealthBit::kImuBusError, HealthAction::kHold);
    if (++imu_fail_ticks_ >= hp.imu_lost_ticks) {
      // Stopped answering: hold the estimate and reinitialise (now, then periodically).
      imu_lost_ = true;
      imu_status_ = s;
      imu_next_reinit_tick_ = tick;
      raise(HealthBit::kImuLost, HealthAction::kReinitialise);
    }
    return;
  }
  imu_fail_ticks_ = 0;
  imu_ok_ = true;
  check_imu();
}

void NodeCore::check_imu() {
  const HealthParams& hp = params_.health;
  const int16_t* r = imu_raw_.raw;
  // Saturation: an axis at its full-scale count.
  auto saturated = [](int16_t v) { return v == INT16_MAX || v == INT16_MIN; };
  const bool acc_sat = saturated(r[0]) || saturated(r[1]) || saturated(r[2]);
  const bool gyro_sat = saturated(r[4]) || saturated(r[5]) || saturated(r[6]);
  // Stuck: the same accel (gyro) triple as the previous burst; run lengths in samples. A clipped
  // triple repeats because it is saturated, which has its own flag and action.
  const bool acc_same = !acc_sat && r[0] == prev_raw_[0] && r[1] == prev_raw_[1] && r[2] == prev_raw_[2];
  const bool gyro_same =
      !gyro_sat && r[4] == prev_raw_[4] && r[5] == prev_raw_[5] && r[6] == prev_raw_[6];
  acc_same_ = acc_same ? acc_same_ + 1 : 1;
  gyro_same_ = gyro_same ? gyro_same_ + 1 : 1;
  for (int i = 0; i < 7; ++i) prev_raw_[i] = r[i];
  const bool running = phase_ == NodePhase::kRunning;
  const uint32_t n_stuck = hp.imu_stuck_samples;
  const bool acc_stuck = n_stuck > 0 && acc_same_ >= n_stuck;
  gyro_stuck_ = n_stuck > 0 && gyro_same_ >= n_stuck;
  if (acc_stuck || gyro_stuck_) {
    ++health_.counters().imu_stuck_samples;
    // During calibration it is reported only (the node must come up); then a stuck gyro holds
    // the estimate, a stuck accelerometer is gated.
    raise(HealthBit::kImuStuck, !running      ? HealthAction::kReport
                                : gyro_stuck_ ? HealthAction::kHold
                                              : HealthAction::kGate);
  }
  if (!running) gyro_stuck_ = false;
  if (acc_sat) {
    ++health_.counters().acc_saturated_samples;
    raise(HealthBit::kAccSaturated, HealthAction::kGate);
  }
  // A clipped rate integrates into a wrong angle (beyond +-2000 dps no arm moves): the estimate
  // is held for that sample while running, so the accelerometer can pull it back afterwards.
  if (gyro_sat) {
    ++health_.counters().gyro_saturated_samples;
    raise(HealthBit::kGyroSaturated, running ? HealthAction::kHold : HealthAction::kReport);
  }
  // Near zero g, in exact integer counts: |a|^2 < (max_g * LSB/g)^2.
  const int64_t a2 = int64_t{r[0]} * r[0] + int64_t{r[1]} * r[1] + int64_t{r[2]} * r[2];
  const float lim = hp.acc_zero_g_max_g * drivers::Icm20602::kAccelLsbPerG;
  const bool zero_g = static_cast<float>(a2) < lim * lim;
  acc_gate_ = running && (acc_sat || zero_g || acc_stuck);
  if (acc_gate_) {
    ++health_.counters().acc_gated_samples;
    raise(HealthBit::kAccGated, HealthAction::kGate);
    // update() computes f_S = f - offset: this makes the gated sample exactly zero, which every
    // filter takes as "no accelerometer sample" (outside its norm band).
    for (int i = 0; i < 3; ++i) imu_raw_.f_S[i] = accel_offset_[i];
  }
  if (gyro_stuck_ || (running && gyro_sat)) imu_ok_ = false;
}

void NodeCore::sample_mag(uint32_t tick, uint64_t t_us) {
  const HealthParams& hp = params_.health;
  const bool restarting = mag_.restart_status() == Status::kInProgress;
  if (restarting) raise(HealthBit::kReinitialising, HealthAction::kReinitialise);
  if (mag_status_ == Status::kOk || restarting) {
    if (mag_.poll(t_us, mag_raw_)) {
      // Stuck: the same three counts as the previous sample.
      const int16_t* m = mag_raw_.raw;
      const bool same =
          m[0] == prev_mag_raw_[0] && m[1] == prev_mag_raw_[1] && m[2] == prev_mag_raw_[2];
      mag_same_ = same ? mag_same_ + 1 : 1;
      for (int i = 0; i < 3; ++i) prev_mag_raw_[i] = m[i];
      if (hp.mag_stuck_samples > 0 && mag_same_ >= hp.mag_stuck_samples) {
        ++health_.counters().mag_stuck_samples;
        raise(HealthBit::kMagStuck, HealthAction::kIgnore);
      } else {
        sample_.m_fresh = imu_ok_;  // a held tick drops it (the filter does not run)
        sample_.m_have = true;
        for (int i = 0; i < 3; ++i) sample_.m_S[i] = mag_raw_.m_S[i];
        mag_last_us_ = t_us;
      }
    }
    if (restarting && mag_.restart_status() != Status::kInProgress) {
      const Status s = mag_.restart_status();
      if (s == Status::kOk && mag_status_ != Status::kOk) setup_filters(true);  // 9-axis again
      mag_status_ = s;
      mag_next_reinit_tick_ = tick + hp.mag_reinit_every_ticks;
    }
  }
  // The driver's counters: what happened in this tick's cycle.
  const drivers::Ak8975Counters& c = mag_.counters();
  HealthCounters& hc = health_.counters();
  if (c.read_errors != mag_seen_.read_errors) raise(HealthBit::kMagDataError, HealthAction::kCount);
  if (c.overflows != mag_seen_.overflows) raise(HealthBit::kMagOverflow, HealthAction::kCount);
  if (c.bus_errors != mag_seen_.bus_errors || c.timeouts != mag_seen_.timeouts)
    raise(HealthBit::kMagBusError, HealthAction::kRetry);
  hc.mag_data_errors += c.read_errors - mag_seen_.read_errors;
  hc.mag_overflows += c.overflows - mag_seen_.overflows;
  hc.mag_bus_errors += c.bus_errors - mag_seen_.bus_errors;
  hc.mag_timeouts += c.timeouts - mag_seen_.timeouts;
  mag_seen_ = c;

  if (mag_status_ != Status::kOk) {
    raise(mag_status_ == Status::kWrongId ? HealthBit::kMagWrongId : HealthBit::kMagAbsent,
          HealthAction::kFallback6Axis);
  }
  // Without a usable sample for a while (absent, NACKs, timeouts, DERR/HOFL, stuck) the filter
  // runs 6-axis: flagged; a lost chip is restarted periodically (without waiting).
  const bool lost = mag_status_ != Status::kOk || t_us - mag_last_us_ > hp.mag_lost_us;
  const uint64_t max_age_us =
      static_cast<uint64_t>(params_.fusion.mahony.mag_max_age_s * Real(1e6));
  if (lost || t_us - mag_last_us_ > max_age_us)
    raise(HealthBit::kFallback6Axis, HealthAction::kFallback6Axis);
  if (lost && !restarting && tick >= mag_next_reinit_tick_ &&
      mag_.restart_status() != Status::kInProgress) {
    mag_.begin_restart(t_us);
    mag_next_reinit_tick_ = tick + hp.mag_reinit_every_ticks;
  }
}

void NodeCore::update() {
  out_.updated = false;
  if (!imu_ok_) {  // no usable sample: the estimate is held
    if (phase_ == NodePhase::kRunning) ++held_run_ticks_;
    return;
  }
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
  const uint32_t reseed_after = params_.health.reseed_after_hold_ticks;
  // Only from a usable accelerometer sample: without one the restarted filter would have no
  // estimate at all, and the held one is better than none.
  if (reseed_after > 0 && held_run_ticks_ >= reseed_after && !acc_gate_) {
    fusion_.reset();
    mahony_.reset();
    madgwick_.reset();
    vqf_.reset();
    ++health_.counters().filter_reseeds;
    raise(HealthBit::kHolding, HealthAction::kResetFilter);
  }
  held_run_ticks_ = 0;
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
  out_.rpy_before[0] = before.roll_rad;
  out_.rpy_before[1] = before.pitch_rad;
  out_.rpy_before[2] = before.yaw_rad;
  out_.rpy_after[0] = after.roll_rad;
  out_.rpy_after[1] = after.pitch_rad;
  out_.rpy_after[2] = after.yaw_rad;
  out_.q_before_WS[0] = q_WS.w;
  out_.q_before_WS[1] = q_WS.x;
  out_.q_before_WS[2] = q_WS.y;
  out_.q_before_WS[3] = q_WS.z;
  out_.mag_used = mag_used;
  out_.updated = true;
}

void NodeCore::start_calibration() {
  calib_n_ = calib_mag_n_ = 0;
  for (int i = 0; i < 3; ++i) {
    sum_gyro_[i] = sum_accel_[i] = 0;
    sum_mag_[i] = Real(0);
  }
}

void NodeCore::finish_calibration() {
  // The same scale factors the driver applies, so bias and sample agree to the bit.
  const Real gyro_scale = Real(0.017453292519943295) / drivers::Icm20602::kGyroLsbPerDps;
  // A node that turned during the period would take its mean rate as the bias: begin again.
  const Real n = static_cast<Real>(calib_n_);
  const Real mean_max = params_.health.calibration_mean_max_rad_s;
  Real mean_rad_s[3];
  bool turned = false;
  for (int i = 0; i < 3; ++i) {
    mean_rad_s[i] = static_cast<Real>(sum_gyro_[i]) / n * gyro_scale;
    turned = turned ||
             (mean_max > Real(0) && (mean_rad_s[i] > mean_max || -mean_rad_s[i] > mean_max));
  }
  if (turned) {
    const bool retry = calib_restarts_ < params_.health.calibration_max_restarts;
    raise(HealthBit::kCalibrationMotion, retry ? HealthAction::kRecalibrate : HealthAction::kReport);
    if (retry) {
      ++calib_restarts_;
      ++health_.counters().calibration_restarts;
      start_calibration();
      return;
    }
  }
  // Zero drift: the mean gyro reading over the static period, subtracted from now on.
  const Real accel_scale = params_.imu.gravity / drivers::Icm20602::kAccelLsbPerG;
  fusion::Vec3<Real> f_mean, m_mean = fusion::Vec3<Real>::Zero();
  for (int i = 0; i < 3; ++i) {
    gyro_bias_[i] = mean_rad_s[i];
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

bool NodeCore::filter_initialised() const {
  switch (params_.algorithm) {
    case FusionAlgorithm::kMahonyEkf:
      return fusion_.initialised();
    case FusionAlgorithm::kMahony:
      return mahony_.getState().initialised;
    case FusionAlgorithm::kMadgwick:
      return madgwick_.getState().initialised;
    case FusionAlgorithm::kVqf:
      return true;  // integrates from its start
  }
  return false;
}

uint32_t NodeCore::guard_resets() const {
  return fusion_.guardCounters().state_resets + mahony_.guardCounters().state_resets +
         madgwick_.guardCounters().state_resets + vqf_.guardCounters().state_resets;
}

void NodeCore::review() {
  if (phase_ == NodePhase::kOff) return;
  const uint32_t g = guard_resets();
  if (g != guard_seen_) {
    health_.counters().nonfinite_trips += g - guard_seen_;
    guard_seen_ = g;
    raise(HealthBit::kFusionGuard, HealthAction::kResetFilter);
  }
  if (phase_ == NodePhase::kRunning && !imu_ok_) {
    ++health_.counters().held_ticks;
    raise(HealthBit::kHolding, HealthAction::kHold);
  }
  out_.valid = phase_ == NodePhase::kRunning && filter_initialised();
  // Booting and calibrating are the normal start, not a fault.
  if (!out_.valid && (phase_ == NodePhase::kFault || phase_ == NodePhase::kRunning))
    raise(HealthBit::kNoAttitude, HealthAction::kReport);
  status_word_ = health_.word(out_.tick);
}

}  // namespace armtwin::firmware::node
