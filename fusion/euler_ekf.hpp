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

#include "fusion/filter_base.hpp"
#include "fusion/portable_math.hpp"
#include "fusion/scalar.hpp"
#include "fusion/value_ops.hpp"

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

// The EKF's state as its step reads it, on any value type V (value_ops.hpp): x and the upper
// triangle of the symmetric P. The filter below and the tuner's SIMD lanes run the same step
// functions on it.
template <typename V>
struct EkfValues {
  V x0, x1, x2;                    // roll, pitch, yaw [rad]
  V p00, p01, p02, p11, p12, p22;  // [rad^2]
};

// EulerEkf::normaliseAngles on (roll, pitch, yaw); negate(mask) flips P's pitch couplings where
// the pitch was folded.
template <typename V, typename Negate>
inline void normaliseAnglesOf(V& roll, V& pitch, V& yaw, Negate&& negate) {
  using O = ValueOps<V>;
  using S = typename O::Scalar;
  using C = pm::Consts<S>;
  V p = O::wrapPi(pitch);
  const typename O::Mask fold = (p > C::pio2_hi) | (p < -C::pio2_hi);
  if (O::any(fold)) {
    p = O::select(fold, O::select(p > S(0), O::splat(C::pi_hi), O::splat(-C::pi_hi)) - p, p);
    roll = O::select(fold, roll + C::pi_hi, roll);
    yaw = O::select(fold, yaw + C::pi_hi, yaw);
    negate(fold);
  }
  pitch = p;
  roll = O::wrapPi(roll);
  yaw = O::wrapPi(yaw);
}

template <typename V>
inline void normaliseValues(EkfValues<V>& k) {
  using O = ValueOps<V>;
  normaliseAnglesOf(k.x0, k.x1, k.x2, [&](typename O::Mask fold) {
    k.p01 = O::select(fold, -k.p01, k.p01);
    k.p12 = O::select(fold, -k.p12, k.p12);
  });
}

// The adaptive-R factor 1 + c * max(0, dev - d)^2 of the deviation dev = | |f| - g | / g.
template <typename V, typename D>
inline V rScaleOf(D dev, V deadzone, V gain) {
  using O = ValueOps<V>;
  using S = typename O::Scalar;
  const V ex = dev - deadzone;
  return O::select(ex > S(0), S(1) + gain * ex * ex, O::splat(S(1)));
}

// Eq 21 and P- = Phi P Phi^T + Q (EulerEkf::predict) on the values, angles not yet normalised.
// Written out on the structure of W and Phi (their zeros and ones skipped) and on the symmetry of
// P: only P's upper triangle is read and written.
template <typename V>
inline void predictValues(EkfValues<V>& k, const Values3<V>& omega_S,
                          typename ValueOps<V>::Scalar dt_s, const Values3<V>& q_step_rad2) {
  using O = ValueOps<V>;
  using S = typename O::Scalar;
  V sr, cr, sp, cp;
  O::sinCos(k.x0, sr, cr);
  O::sinCos(k.x1, sp, cp);
  const V sec = S(1) / cp;
  const V tp = sp * sec;
  const V wy = omega_S.y;
  const V wz = omega_S.z;
  // x- = x + W(x) * omega * dt, W = [[1, sr tp, cr tp], [0, cr, -sr], [0, sr sec, cr sec]].
  const V ux = omega_S.x * dt_s;
  const V uy = wy * dt_s;
  const V uz = wz * dt_s;
  k.x0 += ux + ((sr * tp) * uy + (cr * tp) * uz);
  k.x1 += cr * uy - sr * uz;
  k.x2 += (sr * sec) * uy + (cr * sec) * uz;
  // Phi (eq 23) = [[f00, f01, 0], [f10, 1, 0], [f20, f21, 1]], as predictionMatrices.
  const V a = sr * wy + cr * wz;
  const V b = cr * wy - sr * wz;
  const V f00 = S(1) + b * tp * dt_s;
  const V f01 = a * dt_s * sec * sec;
  const V f10 = -a * dt_s;
  const V f20 = b * dt_s * sec;
  const V f21 = a * sp * dt_s * sec * sec;
  const V p00 = k.p00, p01 = k.p01, p02 = k.p02, p11 = k.p11, p12 = k.p12, p22 = k.p22;
  // M = Phi P (P symmetric).
  const V m00 = f00 * p00 + f01 * p01, m01 = f00 * p01 + f01 * p11, m02 = f00 * p02 + f01 * p12;
  const V m10 = f10 * p00 + p01, m11 = f10 * p01 + p11, m12 = f10 * p02 + p12;
  const V m20 = f20 * p00 + f21 * p01 + p02, m21 = f20 * p01 + f21 * p11 + p12,
          m22 = f20 * p02 + f21 * p12 + p22;
  // P- = M Phi^T + Q, upper triangle.
  k.p00 = m00 * f00 + m01 * f01 + q_step_rad2.x;
  k.p01 = m00 * f10 + m01;
  k.p02 = m00 * f20 + m01 * f21 + m02;
  k.p11 = m10 * f10 + m11 + q_step_rad2.y;
  k.p12 = m10 * f20 + m11 * f21 + m12;
  k.p22 = m20 * f20 + m21 * f21 + m22 + q_step_rad2.z;
}

// Eqs 17-19 with H = I and R = diag(r) (EulerEkf::correct) on the values, angles not yet
// normalised; roll and yaw innovations wrapped to +-pi. S = P- + R is symmetric, so
// S^-1 = adj(S) / det(S) (symmetricInverse); K = P- S^-1; x = x- + K y; P = (I - K) P- = P- - K P-,
// which is symmetric (P- S^-1 P-): its upper triangle is computed.
template <typename V>
inline void correctValues(EkfValues<V>& k, const Values3<V>& z_rad, const Values3<V>& r_rad2) {
  using O = ValueOps<V>;
  const V y0 = O::wrapPi(z_rad.x - k.x0);
  const V y1 = z_rad.y - k.x1;
  const V y2 = O::wrapPi(z_rad.z - k.x2);
  const V p00 = k.p00, p01 = k.p01, p02 = k.p02, p11 = k.p11, p12 = k.p12, p22 = k.p22;
  const V s00 = p00 + r_rad2.x, s11 = p11 + r_rad2.y, s22 = p22 + r_rad2.z;
  const Symmetric3<V> inv = symmetricInverse(Symmetric3<V>{s00, p01, p02, s11, p12, s22});
  const V i00 = inv.m00, i01 = inv.m01, i02 = inv.m02, i11 = inv.m11, i12 = inv.m12, i22 = inv.m22;
  // K = P- S^-1 (not symmetric).
  const V k00 = p00 * i00 + p01 * i01 + p02 * i02;
  const V k01 = p00 * i01 + p01 * i11 + p02 * i12;
  const V k02 = p00 * i02 + p01 * i12 + p02 * i22;
  const V k10 = p01 * i00 + p11 * i01 + p12 * i02;
  const V k11 = p01 * i01 + p11 * i11 + p12 * i12;
  const V k12 = p01 * i02 + p11 * i12 + p12 * i22;
  const V k20 = p02 * i00 + p12 * i01 + p22 * i02;
  const V k21 = p02 * i01 + p12 * i11 + p22 * i12;
  const V k22 = p02 * i02 + p12 * i12 + p22 * i22;
  k.x0 += k00 * y0 + k01 * y1 + k02 * y2;
  k.x1 += k10 * y0 + k11 * y1 + k12 * y2;
  k.x2 += k20 * y0 + k21 * y1 + k22 * y2;
  // P = P- - K P-, upper triangle.
  k.p00 = p00 - (k00 * p00 + k01 * p01 + k02 * p02);
  k.p01 = p01 - (k00 * p01 + k01 * p11 + k02 * p12);
  k.p02 = p02 - (k00 * p02 + k01 * p12 + k02 * p22);
  k.p11 = p11 - (k10 * p01 + k11 * p11 + k12 * p12);
  k.p12 = p12 - (k10 * p02 + k11 * p12 + k12 * p22);
  k.p22 = p22 - (k20 * p02 + k21 * p12 + k22 * p22);
}

// One step of an initialised EKF (EulerEkf::update past its first call) on the values: where
// |pitch| of x or of z exceeds gimbal_pitch_rad (or is NaN), x = z and P = diag(r); elsewhere
// predict with omega_S, then correct with z and r. Returns the mask of the predicted ones.
template <typename V>
inline typename ValueOps<V>::Mask stepValues(EkfValues<V>& k, const Values3<V>& omega_S,
                                             const Values3<V>& z_rad, const Values3<V>& r_rad2,
                                             typename ValueOps<V>::Scalar dt_s,
                                             const Values3<V>& q_step_rad2,
                                             typename ValueOps<V>::Scalar gimbal_pitch_rad) {
  using O = ValueOps<V>;
  using S = typename O::Scalar;
  const typename O::Mask normal =
      (O::fabs(k.x1) <= gimbal_pitch_rad) & (O::fabs(z_rad.y) <= gimbal_pitch_rad);
  auto predict_correct = [&] {
    predictValues(k, omega_S, dt_s, q_step_rad2);
    normaliseValues(k);
    correctValues(k, z_rad, r_rad2);
    normaliseValues(k);
  };
  if (O::all(normal)) {
    predict_correct();
    return normal;
  }
  const V zero = O::splat(S(0));
  EkfValues<V> g{z_rad.x, z_rad.y, z_rad.z, r_rad2.x, zero, zero, r_rad2.y, zero, r_rad2.z};
  normaliseValues(g);
  if (O::any(normal)) {
    predict_correct();
    g = EkfValues<V>{O::select(normal, k.x0, g.x0),   O::select(normal, k.x1, g.x1),
                     O::select(normal, k.x2, g.x2),   O::select(normal, k.p00, g.p00),
                     O::select(normal, k.p01, g.p01), O::select(normal, k.p02, g.p02),
                     O::select(normal, k.p11, g.p11), O::select(normal, k.p12, g.p12),
                     O::select(normal, k.p22, g.p22)};
  }
  k = g;
  return normal;
}

template <typename T>
class EulerEkf : public FilterParts<EulerEkfParams<T>, EulerEkfState<T>, EulerEkfCoefficients<T>> {
  using Parts = FilterParts<EulerEkfParams<T>, EulerEkfState<T>, EulerEkfCoefficients<T>>;
  using Parts::params_, Parts::coeffs_, Parts::state_;

 public:
  using typename Parts::Params, typename Parts::State, typename Parts::Coefficients;

  EulerEkf() { setup(Params{}, T(0.001)); }
  EulerEkf(const Params& params, T dt_s) { setup(params, dt_s); }

  void setup(const Params& params, T dt_s) {
    params_ = params;
    coeffs_.dt_s = dt_s;
    coeffs_.q_step_rad2 = params.q_rad2_s * dt_s;
    coeffs_.inv_g = T(1) / params.gravity_mps2;
  }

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
    return rScaleOf(dev, params_.r_accel_deadzone, params_.r_accel_gain);
  }

  // True if v (a state or a measurement, pitch in [-pi/2, pi/2]) is in the near-gimbal-lock
  // band |pitch| > gimbal_pitch_rad; NaN counts as inside (then x = z, nothing is amplified).
  bool nearGimbal(const Vec3<T>& v_rad) const {
    return !(pm::fabs(v_rad.y()) <= params_.gimbal_pitch_rad);
  }

  // Eq 21 and P- = Phi P Phi^T + Q (predictValues). Caller guarantees the state is not near
  // gimbal lock. Only P's upper triangle is read, and P- is written symmetric.
  void predict(const Vec3<T>& omega_S, T dt_s) {
    EkfValues<T> k = values();
    predictValues(k, values3(omega_S), dt_s, values3(qStep(dt_s)));
    normaliseValues(k);
    setValues(k);
  }

  // Eqs 17-19 with H = I and R = diag(r_rad2) (correctValues); P stays exactly symmetric.
  void correct(const Vec3<T>& z_rad, const Vec3<T>& r_rad2) {
    EkfValues<T> k = values();
    correctValues(k, values3(z_rad), values3(r_rad2));
    normaliseValues(k);
    setValues(k);
  }

  // One full step: the first call initialises from z; near gimbal lock x = z, P = R; otherwise
  // predict with omega_S then correct with z, R = R0 * rScale(f_S), times the rejected-scales
  // while the measurement's tilt / heading went uncorrected (stepValues).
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
    EkfValues<T> k = values();
    last_gimbal_ = !stepValues(k, values3(omega_S), values3(z_rad), values3(r), dt_s,
                               values3(qStep(dt_s)), params_.gimbal_pitch_rad);
    setValues(k);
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
    normaliseAnglesOf(x.x(), x.y(), x.z(), [&](bool) {
      p(0, 1) = -p(0, 1);
      p(1, 0) = -p(1, 0);
      p(1, 2) = -p(1, 2);
      p(2, 1) = -p(2, 1);
    });
  }

 private:
  static Values3<T> values3(const Vec3<T>& v) { return Values3<T>{v.x(), v.y(), v.z()}; }
  // Q per step: the coefficient at the nominal period.
  Vec3<T> qStep(T dt_s) const {
    return dt_s == coeffs_.dt_s ? coeffs_.q_step_rad2 : Vec3<T>(params_.q_rad2_s * dt_s);
  }
  EkfValues<T> values() const {
    const Vec3<T>& x = state_.x_rad;
    const Mat3<T>& p = state_.P_rad2;
    return EkfValues<T>{x.x(),   x.y(),   x.z(),   p(0, 0), p(0, 1),
                        p(0, 2), p(1, 1), p(1, 2), p(2, 2)};
  }
  void setValues(const EkfValues<T>& k) {
    state_.x_rad = Vec3<T>(k.x0, k.x1, k.x2);
    Mat3<T>& p = state_.P_rad2;
    p(0, 0) = k.p00;
    p(0, 1) = p(1, 0) = k.p01;
    p(0, 2) = p(2, 0) = k.p02;
    p(1, 1) = k.p11;
    p(1, 2) = p(2, 1) = k.p12;
    p(2, 2) = k.p22;
  }

  T last_r_scale_ = T(1);
  bool last_gimbal_ = false;
};

}  // namespace armtwin::fusion
