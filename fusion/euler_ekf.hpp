// The paper's Euler-angle EKF (section 2.4), state x = [roll pitch yaw] [rad], covariance P
// [rad^2]. Prediction from the body rates (eq 21), Jacobian Phi (eq 23), H = I, measurement z =
// Euler angles (the Mahony output in MahonyEkf). Measurement noise adapted to the
// non-gravitational acceleration:
//   R = R0 * (1 + c * max(0, | |f_S| - g | / g - d)^2)
// with c = r_accel_gain and d = r_accel_deadzone (docs/fusion.md), and further by the disturbance
// signals of the measurement's source: roll and pitch by r_tilt_rejected_scale while its
// accelerometer correction is rejected, yaw by r_heading_rejected_scale while its field is
// disturbed (the measurement then carries only integrated gyro on those angles).
//
// Near pitch +-90 deg (tan, sec of eq 21/23 blow up): when |pitch| of the state or of the
// measurement exceeds gimbal_pitch_rad, the prediction is skipped and the state takes the
// measurement directly (x = z, P = R); W and Phi are never evaluated there, so no NaN, no blow-up.
// Angles are kept wrapped: roll, yaw in (-pi, pi], pitch in [-pi/2, pi/2] (a pitch pushed past
// +-90 deg by the prediction is re-expressed as the equivalent (roll + pi, pi - pitch, yaw + pi)).
// Innovations of roll and yaw are wrapped to +-pi.
#pragma once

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
  T r_tilt_rejected_scale = T(10);     // factor on R of roll and pitch, tilt uncorrected [-]
  T r_heading_rejected_scale = T(10);  // factor on R of yaw, heading uncorrected [-]
  T gravity_mps2 = T(9.80665);                   // g [m/s^2]
  Vec3<T> p0_rad2 = Vec3<T>::Constant(T(0.03));  // initial covariance per angle [rad^2]
  T gimbal_pitch_rad = T(87.0 * 3.14159265358979323846 / 180.0);  // see header comment [rad]
};

template <typename T>
struct EulerEkfState {
  Vec3<T> x_rad = Vec3<T>::Zero();  // [roll pitch yaw]
  Mat3<T> P_rad2 = Mat3<T>::Zero();  // symmetric; predict() and correct() read its upper triangle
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
    const T dev = pm::fabs(pm::sqrt(f_S.squaredNorm()) - params_.gravity_mps2) * coeffs_.inv_g;
    const T ex = dev - params_.r_accel_deadzone;
    return ex > T(0) ? T(1) + params_.r_accel_gain * ex * ex : T(1);
  }

  // True if v (a state or a measurement, pitch in [-pi/2, pi/2]) is in the near-gimbal-lock
  // band |pitch| > gimbal_pitch_rad; NaN counts as inside (then x = z, nothing is amplified).
  bool nearGimbal(const Vec3<T>& v_rad) const {
    return !(pm::fabs(v_rad.y()) <= params_.gimbal_pitch_rad);
  }

  // Eq 21 and P- = Phi P Phi^T + Q. Caller guarantees the state is not near gimbal lock.
  // Written out on the structure of W and Phi (their zeros and ones skipped) and on the symmetry
  // of P: only P's upper triangle is read, and P- is written symmetric.
  void predict(const Vec3<T>& omega_S, T dt_s) {
    T sr, cr, sp, cp;
    pm::sinCos(state_.x_rad.x(), sr, cr);
    pm::sinCos(state_.x_rad.y(), sp, cp);
    const T sec = T(1) / cp;
    const T tp = sp * sec;
    const T wy = omega_S.y();
    const T wz = omega_S.z();
    // x- = x + W(x) * omega * dt, W = [[1, sr tp, cr tp], [0, cr, -sr], [0, sr sec, cr sec]].
    const T ux = omega_S.x() * dt_s;
    const T uy = wy * dt_s;
    const T uz = wz * dt_s;
    state_.x_rad.x() += ux + ((sr * tp) * uy + (cr * tp) * uz);
    state_.x_rad.y() += cr * uy - sr * uz;
    state_.x_rad.z() += (sr * sec) * uy + (cr * sec) * uz;
    // Phi (eq 23) = [[f00, f01, 0], [f10, 1, 0], [f20, f21, 1]], as predictionMatrices.
    const T a = sr * wy + cr * wz;
    const T b = cr * wy - sr * wz;
    const T f00 = T(1) + b * tp * dt_s;
    const T f01 = a * dt_s * sec * sec;
    const T f10 = -a * dt_s;
    const T f20 = b * dt_s * sec;
    const T f21 = a * sp * dt_s * sec * sec;
    Mat3<T>& p = state_.P_rad2;
    const T p00 = p(0, 0), p01 = p(0, 1), p02 = p(0, 2), p11 = p(1, 1), p12 = p(1, 2),
            p22 = p(2, 2);
    // M = Phi P (P symmetric).
    const T m00 = f00 * p00 + f01 * p01, m01 = f00 * p01 + f01 * p11, m02 = f00 * p02 + f01 * p12;
    const T m10 = f10 * p00 + p01, m11 = f10 * p01 + p11, m12 = f10 * p02 + p12;
    const T m20 = f20 * p00 + f21 * p01 + p02, m21 = f20 * p01 + f21 * p11 + p12,
            m22 = f20 * p02 + f21 * p12 + p22;
    // P- = M Phi^T + Q, upper triangle, mirrored.
    const Vec3<T> q_step =
        dt_s == coeffs_.dt_s ? coeffs_.q_step_rad2 : Vec3<T>(params_.q_rad2_s * dt_s);
    p(0, 0) = m00 * f00 + m01 * f01 + q_step.x();
    p(0, 1) = p(1, 0) = m00 * f10 + m01;
    p(0, 2) = p(2, 0) = m00 * f20 + m01 * f21 + m02;
    p(1, 1) = m10 * f10 + m11 + q_step.y();
    p(1, 2) = p(2, 1) = m10 * f20 + m11 * f21 + m12;
    p(2, 2) = m20 * f20 + m21 * f21 + m22 + q_step.z();
    normaliseAngles(state_.x_rad, state_.P_rad2);
  }

  // Eqs 17-19 with H = I and R = diag(r_rad2); roll and yaw innovations wrapped to +-pi.
  // S = P- + R is symmetric, so S^-1 = adj(S) / det(S) from 6 cofactors; K = P- S^-1;
  // x = x- + K y; P = (I - K) P- = P- - K P-, which is symmetric (P- S^-1 P-): its upper
  // triangle is computed and mirrored, so P stays exactly symmetric.
  void correct(const Vec3<T>& z_rad, const Vec3<T>& r_rad2) {
    Vec3<T> y = z_rad - state_.x_rad;
    y.x() = pm::wrapPi(y.x());
    y.z() = pm::wrapPi(y.z());
    Mat3<T>& p = state_.P_rad2;
    const T p00 = p(0, 0), p01 = p(0, 1), p02 = p(0, 2), p11 = p(1, 1), p12 = p(1, 2),
            p22 = p(2, 2);
    const T s00 = p00 + r_rad2.x(), s11 = p11 + r_rad2.y(), s22 = p22 + r_rad2.z();
    // Cofactors of S (symmetric), then S^-1.
    const T c00 = s11 * s22 - p12 * p12;
    const T c01 = p12 * p02 - p01 * s22;
    const T c02 = p01 * p12 - s11 * p02;
    const T inv_det = T(1) / (s00 * c00 + p01 * c01 + p02 * c02);
    const T i00 = c00 * inv_det, i01 = c01 * inv_det, i02 = c02 * inv_det;
    const T i11 = (s00 * s22 - p02 * p02) * inv_det;
    const T i12 = (p01 * p02 - s00 * p12) * inv_det;
    const T i22 = (s00 * s11 - p01 * p01) * inv_det;
    // K = P- S^-1 (not symmetric).
    const T k00 = p00 * i00 + p01 * i01 + p02 * i02;
    const T k01 = p00 * i01 + p01 * i11 + p02 * i12;
    const T k02 = p00 * i02 + p01 * i12 + p02 * i22;
    const T k10 = p01 * i00 + p11 * i01 + p12 * i02;
    const T k11 = p01 * i01 + p11 * i11 + p12 * i12;
    const T k12 = p01 * i02 + p11 * i12 + p12 * i22;
    const T k20 = p02 * i00 + p12 * i01 + p22 * i02;
    const T k21 = p02 * i01 + p12 * i11 + p22 * i12;
    const T k22 = p02 * i02 + p12 * i12 + p22 * i22;
    state_.x_rad.x() += k00 * y.x() + k01 * y.y() + k02 * y.z();
    state_.x_rad.y() += k10 * y.x() + k11 * y.y() + k12 * y.z();
    state_.x_rad.z() += k20 * y.x() + k21 * y.y() + k22 * y.z();
    // P = P- - K P-, upper triangle, mirrored.
    p(0, 0) = p00 - (k00 * p00 + k01 * p01 + k02 * p02);
    p(0, 1) = p(1, 0) = p01 - (k00 * p01 + k01 * p11 + k02 * p12);
    p(0, 2) = p(2, 0) = p02 - (k00 * p02 + k01 * p12 + k02 * p22);
    p(1, 1) = p11 - (k10 * p01 + k11 * p11 + k12 * p12);
    p(1, 2) = p(2, 1) = p12 - (k10 * p02 + k11 * p12 + k12 * p22);
    p(2, 2) = p22 - (k20 * p02 + k21 * p12 + k22 * p22);
    normaliseAngles(state_.x_rad, state_.P_rad2);
  }

  // One full step: the first call initialises from z; near gimbal lock x = z, P = R; otherwise
  // predict with omega_S then correct with z, R = R0 * rScale(f_S), times the rejected-scales
  // while the measurement's tilt / heading went uncorrected.
  void update(const Vec3<T>& omega_S, const Vec3<T>& z_rad, const Vec3<T>& f_S, T dt_s,
              bool tilt_rejected = false, bool heading_rejected = false) {
    if (!state_.initialised) {
      initialise(z_rad);
      last_r_scale_ = T(1);
      return;
    }
    const T r_scale = rScale(f_S);
    last_r_scale_ = r_scale;
    Vec3<T> r = params_.r0_rad2 * r_scale;
    if (tilt_rejected) {
      r.x() *= params_.r_tilt_rejected_scale;
      r.y() *= params_.r_tilt_rejected_scale;
    }
    if (heading_rejected) r.z() *= params_.r_heading_rejected_scale;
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
