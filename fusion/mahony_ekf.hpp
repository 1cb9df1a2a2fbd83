// The paper's Mahony-EKF: Mahony's quaternion filter runs on gyro, accelerometer and
// magnetometer; its output as z-y-x Euler angles is the measurement z of the Euler-angle EKF,
// whose prediction is driven by the same gyro sample. Both outputs are exposed:
// "before correction" (Mahony alone) and "after correction" (Mahony-EKF).
#pragma once

#include "fusion/euler_ekf.hpp"
#include "fusion/finite_guard.hpp"
#include "fusion/mahony.hpp"
#include "fusion/quaternion.hpp"
#include "fusion/scalar.hpp"

namespace armtwin::fusion {

template <typename T>
struct MahonyEkfParams {
  MahonyParams<T> mahony{};
  EulerEkfParams<T> ekf{};
  // false (the paper): the EKF predicts with the raw gyro sample. true: with the gyro minus
  // Mahony's bias estimates, Mahony::biasCorrectedRate, so a constant bias does not drift x.
  bool ekf_uses_bias_corrected_gyro = true;
};

// The paper's algorithm exactly: its Mahony (paperMahonyParams), the EKF on the raw gyro, R
// adapted to the specific force only.
template <typename T>
inline MahonyEkfParams<T> paperMahonyEkfParams() {
  MahonyEkfParams<T> p;
  p.mahony = paperMahonyParams<T>();
  p.ekf.r_tilt_rejected_scale = T(1);
  p.ekf.r_heading_rejected_scale = T(1);
  p.ekf_uses_bias_corrected_gyro = false;
  return p;
}

template <typename T>
struct MahonyEkfState {
  MahonyState<T> mahony{};
  EulerEkfState<T> ekf{};
};

// What the Mahony-EKF's EKF takes from Mahony after an update of an initialised Mahony: the
// measurement z (Mahony's Euler angles), the rate its prediction integrates (the gyro sample, or
// with bias_corrected Mahony::biasCorrectedRate of it) and whether Mahony's tilt / heading went
// uncorrected (the EKF's R scales).
template <typename T>
struct EkfInput {
  Vec3<T> z_rad;
  Vec3<T> omega_S;
  bool tilt_rejected;
  bool heading_rejected;
};
template <typename T>
inline EkfInput<T> ekfInput(const Mahony<T>& mahony, const Vec3<T>& omega_S, bool bias_corrected) {
  return EkfInput<T>{toVector(toEuler(mahony.quat_WS())),
                     bias_corrected ? mahony.biasCorrectedRate(omega_S) : omega_S,
                     mahony.lastAccelRejected(), mahony.lastMagRejected()};
}

template <typename T>
class MahonyEkf {
 public:
  using Params = MahonyEkfParams<T>;
  using State = MahonyEkfState<T>;

  MahonyEkf() { setup(Params{}, T(0.001)); }
  MahonyEkf(const Params& params, T dt_s) { setup(params, dt_s); }

  // Params and nominal sample period [s]; computes both filters' coefficients, keeps the state.
  void setup(const Params& params, T dt_s) {
    params_ = params;
    mahony_.setup(params.mahony, dt_s);
    ekf_.setup(params.ekf, dt_s);
  }

  void reset() {
    mahony_.reset();
    ekf_.reset();
    z_rad_ = Vec3<T>::Zero();
  }
  State getState() const { return State{mahony_.getState(), ekf_.getState()}; }
  void setState(const State& s) {
    mahony_.setState(s.mahony);
    ekf_.setState(s.ekf);
    z_rad_ = toVector(toEuler(s.mahony.q_WS));
  }
  const Params& params() const { return params_; }

  // One node update: omega_S [rad/s], f_S [m/s^2], m_S [uT], dt_s [s], m_fresh as in Mahony.
  // The EKF starts on the step Mahony initialises (x = Mahony's Euler angles, P = P0).
  // A non-finite result restarts both filters (reset(): Mahony initialises again on the next
  // valid accelerometer sample, the EKF with it) and is counted in guardCounters(), so every
  // output stays finite.
  void update(const Vec3<T>& omega_S, const Vec3<T>& f_S, const Vec3<T>& m_S, T dt_s,
              bool m_fresh = true) {
    step(omega_S, f_S, m_S, dt_s, m_fresh);
    // Mahony's attitude, integral and bias, the EKF's angles: a non-finite input that would
    // reach the estimate reaches one of them within the step (the gyro through the bias or the
    // EKF's prediction, an infinite accelerometer through the EKF's R, dt through both); a NaN
    // accelerometer or magnetometer sample fails its norm band and is not used.
    const T probe = mahony_.stateProbe() + finiteProbe(ekf_.getState().x_rad);
    if (!probeFinite(probe)) {
      reset();
      ++guard_.state_resets;
    }
  }
  const FiniteGuardCounters& guardCounters() const { return guard_; }

  // Same with the nominal period given to setup().
  void update(const Vec3<T>& omega_S, const Vec3<T>& f_S, const Vec3<T>& m_S) {
    update(omega_S, f_S, m_S, mahony_.coefficients().dt_s, true);
  }

  bool initialised() const { return ekf_.getState().initialised; }

  // Before correction: Mahony alone.
  const Quat<T>& quatBefore_WS() const { return mahony_.quat_WS(); }
  EulerAngles<T> eulerBefore() const { return toEulerAngles(z_rad_); }
  // After correction: the EKF state, and the same as q_WS (computed on call).
  EulerAngles<T> eulerAfter() const { return ekf_.euler(); }
  Quat<T> quatAfter_WS() const { return fromEuler(ekf_.euler()); }

  const Mahony<T>& mahony() const { return mahony_; }
  const EulerEkf<T>& ekf() const { return ekf_; }

 private:
  void step(const Vec3<T>& omega_S, const Vec3<T>& f_S, const Vec3<T>& m_S, T dt_s, bool m_fresh) {
    mahony_.updateUnguarded(omega_S, f_S, m_S, dt_s, m_fresh);
    if (!mahony_.getState().initialised) {
      return;
    }
    const EkfInput<T> in = ekfInput(mahony_, omega_S, params_.ekf_uses_bias_corrected_gyro);
    z_rad_ = in.z_rad;
    ekf_.update(in.omega_S, in.z_rad, f_S, dt_s, in.tilt_rejected, in.heading_rejected);
  }

  Params params_{};
  FiniteGuardCounters guard_{};
  Mahony<T> mahony_{};
  EulerEkf<T> ekf_{};
  Vec3<T> z_rad_ = Vec3<T>::Zero();  // last measurement = Mahony's Euler angles
};

}  // namespace armtwin::fusion
