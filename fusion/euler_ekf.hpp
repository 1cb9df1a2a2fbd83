// The paper's Euler-angle EKF (section 2.4), state x = [roll pitch yaw] [rad], covariance P
// [rad^2]. Prediction from the body rates (eq 21), Jacobian Phi (eq 23), H = I, measurement z =
// Euler angles (the Mahony output in MahonyEkf). Measurement noise adapted to the
// non-gravitational acceleration:
//   R = R0 * (1 + c * max(0, | |f_S| - g | / g - d)^2)
// with c = r_accel_gain and d = r_accel_deadzone (docs/fusion.md).
//
// Near pitch +-90 deg (tan, sec of eq 21/23 blow up): when |pitch| of the state or of the
// measurement exceeds gimbal_pitch_rad, the prediction is skipped and the state takes the
// measurement directly (x = z, P = R); W and Phi are never evaluated there, so no NaN, no blow-up.
// Angles are kept wrapped: roll, yaw in (-pi, pi], pitch in [-pi/2, pi/2] (a pitch pushed past
// +-90 deg by the prediction is re-expressed as the equivalent (roll + pi, pi - pitch, yaw + pi)).
// Innovations of roll and yaw are wrapped to +-pi.
#pragma once

#include <Eigen/LU>

#include "fusion/portable_math.hpp"
#include "fusion/scalar.hpp"

namespace armtwin::fusion {

template <typename T>
struct EulerEkfParams {
  // Process noise spectral density per angle [rad^2/s]; per step Q = q_rad2_s * dt.
  Vec3<T> q_rad2_s = Vec3<T>::Constant(T(1e-5));
  Vec3<T> r0_rad2 = Vec3<T>::Constant(T(1e-4));  // base measurement noise per angle [rad^2]
  T r_accel_gain = T(400);                       // c in the adaptive-R formula [-]
  T r_accel_deadzone = T(0.02);                  // d: tolerated | |f| - g | / g [-]
  T gravity_mps2 = T(9.80665);                   // g [m/s^2]
  Vec3<T> p0_rad2 = Vec3<T>::Constant(T(0.03));  // initial covariance per angle [rad^2]
  T gimbal_pitch_rad = T(87.0 * 3.14159265358979323846 / 180.0);  // see header comment [rad]
};

template <typename T>
struct EulerEkfState {
  Vec3<T> x_rad = Vec3<T>::Zero();  // [roll pitch yaw]
  Mat3<T> P_rad2 = Mat3<T>::Zero();
  bool initialised = false;  // false until the first measurement
};

template <typename T>
struct EulerEkfCoefficients {
  T dt_s = T(0.001);
  Vec3<T> q_step_rad2 = Vec3<T>::Zero();  // q_rad2_s * dt_s
  T inv_g = T(1);
};

// W(x) of eq 21 (Euler-angle rates = W * omega_S) and Phi of eq 23 (d/dx of
// x + W(x) * omega_S * dt) from one evaluation of sin/cos. Needs cos(pitch) != 0.
template <typename T>
inline void predictionMatrices(const Vec3<T>& x_rad, const Vec3<T>& omega_S, T dt_s, Mat3<T>& w,
                               Mat3<T>& phi) {
  T sr, cr, sp, cp;
  pm::sinCos(x_rad.x(), sr, cr);
  pm::sinCos(x_rad.y(), sp, cp);
  const T sec = T(1) / cp;
  const T tp = sp * sec;
  w << T(1), sr * tp, cr * tp,  //
      T(0), cr, -sr,            //
      T(0), sr * sec, cr * sec;
  const T wy = omega_S.y();
  const T wz = omega_S.z();
  const T a = sr * wy + cr * wz;  // appears in Phi12, Phi21 and Phi32
  const T b = cr * wy - sr * wz;  // appears in Phi11 (times tan) and Phi31
  phi << T(1) + b * tp * dt_s, a * dt_s * sec * sec, T(0),  //
      -a * dt_s, T(1), T(0),                                //
      b * dt_s * sec, a * sp * dt_s * sec * sec, T(1);
}

template <typename T>
inline Mat3<T> eulerRateMatrix(const Vec3<T>& x_rad) {
  Mat3<T> w;
  Mat3<T> phi;
  predictionMatrices(x_rad, Vec3<T>::Zero().eval(), T(0), w, phi);
  return w;
}

template <typename T>
inline Mat3<T> predictionJacobian(const Vec3<T>& x_rad, const Vec3<T>& omega_S, T dt_s) {
  Mat3<T> w;
  Mat3<T> phi;
  predictionMatrices(x_rad, omega_S, dt_s, w, phi);
  return phi;
}

template <typename T>
class EulerEkf {
 public:
  using Params = EulerEkfParams<T>;
  using State = EulerEkfState<T>;
  using Coefficients = EulerEkfCoefficients<T>;

  EulerEkf() { setup(Params{}, T(0.001)); }
  EulerEkf(const Params& params, T dt_s) { setup(params, dt_s); }

  void setup(const Params& params, T dt_s) {
    params_ = params;
    coeffs_.dt_s = dt_s;
    coeffs_.q_step_rad2 = params.q_rad2_s * dt_s;
    coeffs_.inv_g = T(1) / params.gravity_mps2;
  }

  void reset() { state_ = State{}; }
  const State& getState() const { return state_; }
  void setState(const State& s) { state_ = s; }
  const Params& params() const { return params_; }
  const Coefficients& coefficients() const { return coeffs_; }

  // State from a first measurement, P = diag(p0).
  void initialise(const Vec3<T>& z_rad) {
    state_.x_rad = z_rad;
    state_.P_rad2 = params_.p0_rad2.asDiagonal();
    normaliseAngles(state_.x_rad, state_.P_rad2);
    state_.initialised = true;
  }

  // Factor on R0 from the specific force: 1 + c * max(0, | |f| - g | / g - d)^2.
  T rScale(const Vec3<T>& f_S) const {
    const T dev = pm::abs(pm::sqrt(f_S.squaredNorm()) - params_.gravity_mps2) * coeffs_.inv_g;
    const T ex = dev - params_.r_accel_deadzone;
    return ex > T(0) ? T(1) + params_.r_accel_gain * ex * ex : T(1);
  }

  // True if v (a state or a measurement, pitch in [-pi/2, pi/2]) is in the near-gimbal-lock
  // band |pitch| > gimbal_pitch_rad; NaN counts as inside (then x = z, nothing is amplified).
  bool nearGimbal(const Vec3<T>& v_rad) const {
    return !(pm::abs(v_rad.y()) <= params_.gimbal_pitch_rad);
  }

  // Eq 21 and P- = Phi P Phi^T + Q. Caller guarantees the state is not near gimbal lock.
  void predict(const Vec3<T>& omega_S, T dt_s) {
    Mat3<T> w;
    Mat3<T> phi;
    predictionMatrices(state_.x_rad, omega_S, dt_s, w, phi);
    state_.x_rad += w * (omega_S * dt_s);
    const Vec3<T> q_step =
        dt_s == coeffs_.dt_s ? coeffs_.q_step_rad2 : Vec3<T>(params_.q_rad2_s * dt_s);
    Mat3<T> p = phi * state_.P_rad2 * phi.transpose();
    p.diagonal() += q_step;
    state_.P_rad2 = p;
    normaliseAngles(state_.x_rad, state_.P_rad2);
  }

  // Eqs 17-19 with H = I and R = diag(r_rad2); roll and yaw innovations wrapped to +-pi.
  void correct(const Vec3<T>& z_rad, const Vec3<T>& r_rad2) {
    Vec3<T> y = z_rad - state_.x_rad;
    y.x() = pm::wrapPi(y.x());
    y.z() = pm::wrapPi(y.z());
    Mat3<T> s = state_.P_rad2;
    s.diagonal() += r_rad2;
    const Mat3<T> k = state_.P_rad2 * s.inverse();
    state_.x_rad += k * y;
    Mat3<T> p = (Mat3<T>::Identity() - k) * state_.P_rad2;
    state_.P_rad2 = T(0.5) * (p + p.transpose());  // keep P symmetric against rounding
    normaliseAngles(state_.x_rad, state_.P_rad2);
  }

  // One full step: the first call initialises from z; near gimbal lock x = z, P = R; otherwise
  // predict with omega_S then correct with z, R = R0 * rScale(f_S).
  void update(const Vec3<T>& omega_S, const Vec3<T>& z_rad, const Vec3<T>& f_S, T dt_s) {
    if (!state_.initialised) {
      initialise(z_rad);
      last_r_scale_ = T(1);
      return;
    }
    const T r_scale = rScale(f_S);
    last_r_scale_ = r_scale;
    const Vec3<T> r = params_.r0_rad2 * r_scale;
    if (nearGimbal(state_.x_rad) || nearGimbal(z_rad)) {
      state_.x_rad = z_rad;
      state_.P_rad2 = r.asDiagonal();
      normaliseAngles(state_.x_rad, state_.P_rad2);
      last_gimbal_ = true;
      return;
    }
    last_gimbal_ = false;
    predict(omega_S, dt_s);
    correct(z_rad, r);
  }

  const Vec3<T>& x_rad() const { return state_.x_rad; }
  EulerAngles<T> euler() const {
    return EulerAngles<T>{state_.x_rad.x(), state_.x_rad.y(), state_.x_rad.z()};
  }
  // Diagnostics of the last update(): R factor used, and whether the gimbal branch was taken.
  T lastRScale() const { return last_r_scale_; }
  bool lastNearGimbal() const { return last_gimbal_; }

  // Wrap roll, yaw to (-pi, pi] and bring pitch into [-pi/2, pi/2] via the equivalent triple
  // (roll + pi, pi - pitch, yaw + pi); that map has Jacobian diag(1, -1, 1), applied to P.
  static void normaliseAngles(Vec3<T>& x, Mat3<T>& p) {
    using C = pm::Consts<T>;
    T pitch = pm::wrapPi(x.y());
    if (pitch > C::pio2_hi || pitch < -C::pio2_hi) {
      pitch = (pitch > T(0) ? C::pi_hi : -C::pi_hi) - pitch;
      x.x() += C::pi_hi;
      x.z() += C::pi_hi;
      p(0, 1) = -p(0, 1);
      p(1, 0) = -p(1, 0);
      p(1, 2) = -p(1, 2);
      p(2, 1) = -p(2, 1);
    }
    x.y() = pitch;
    x.x() = pm::wrapPi(x.x());
    x.z() = pm::wrapPi(x.z());
  }

 private:
  Params params_{};
  Coefficients coeffs_{};
  State state_{};
  T last_r_scale_ = T(1);
  bool last_gimbal_ = false;
};

}  // namespace armtwin::fusion
