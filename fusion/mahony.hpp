// Mahony's complementary filter in the standard PI form (docs/fusion.md):
//   omega' = omega_S + kp * e + ki * integral(e dt),   q_WS <- q_WS * exp(omega' * dt / 2),
// 9-axis (gravity + magnetic error), falling back to 6-axis (gravity only) when the magnetometer
// is switched off, its sample is stale, or its norm is outside a plausible band.
//
// Mapping of the paper's eq 15, delta_omega = kp * (1 + ki * di) * e with di = 1 us: read as the
// ideal PI form kp_paper * (e + ki_paper * integral(e di)), it is ours with kp = kp_paper and
// ki = kp_paper * ki_paper. Taken literally (the integral over one di), it is a pure P gain
// kp_paper * (1 + ki_paper * 1e-6) ~= kp_paper with no integral action.
// The widely copied Mahony C code adds twoKp * halfe with halfe = e / 2 (it works on half vectors),
// so its "twoKp"/"twoKi" are 2 * our kp / ki: our kp = twoKp / 2, our ki = twoKi / 2.
//
// Robustness (fusion/robust_gates.hpp, docs/fusion.md "Robust fusion"): the gyro bias learned at
// rest is subtracted first; the accelerometer's correction is rejected while its direction is far
// from the predicted gravity, with a recovery that bounds the rejection; the magnetometer's is
// rejected while the field's norm or dip is disturbed, weighted by mag_gain_ratio and bounded in
// rate, so the heading is re-acquired slowly after a disturbance. paperMahonyParams() switches all
// of it off: the paper's filter.
//
// Frames: world ENU. Gravity reference +z (up: a level, resting accelerometer reads +g on z);
// the horizontal magnetic reference points to magnetic north, i.e. +y (geographic north) turned
// by the declination towards east (+x).
#pragma once

#include "fusion/filter_base.hpp"
#include "fusion/portable_math.hpp"
#include "fusion/quaternion.hpp"
#include "fusion/robust_gates.hpp"
#include "fusion/scalar.hpp"
#include "fusion/sensor_gates.hpp"

namespace armtwin::fusion {

template <typename T>
struct MahonyParams {
  T kp = T(0.5);                        // proportional gain [rad/s per unit error]
  T ki = T(0);                          // integral gain [rad/s^2 per unit error]
  T integral_limit_rad_s = T(0.1745);   // anti-windup: |ki * integral(e)| per axis [rad/s]
  bool use_magnetometer = true;         // false: always 6-axis
  T accel_min_mps2 = T(0.1 * 9.80665);  // accel used only if |f_S| in [min, max] [m/s^2]
  T accel_max_mps2 = T(2.0 * 9.80665);  // [m/s^2]
  T mag_min_uT = T(20);                 // magnetometer used only if |m_S| in [min, max] [uT]
  T mag_max_uT = T(80);                 // [uT]
  T mag_max_age_s = T(0.05);            // a magnetometer sample older than this is not used [s]
  T declination_rad = T(0);             // magnetic declination, positive east [rad]
  // The magnetometer's correction: e_m weighted by this against the accelerometer's [-] (1: the
  // paper's single gain), its proportional rate kp * ratio * |e_m| bounded by mag_rate_max_rad_s
  // [rad/s] (0: unbounded).
  T mag_gain_ratio = T(0.5);
  T mag_rate_max_rad_s = T(0.035);
  RestBiasParams<T> rest{};
  AccelRejectionParams<T> accel_rejection{};
  MagDisturbanceParams<T> mag_disturbance{};
};

template <typename T>
struct MahonyState {
  Quat<T> q_WS{};                        // attitude, sensor to world
  Vec3<T> integral_e = Vec3<T>::Zero();  // integral of e dt [unit error * s]
  bool initialised = false;              // false until the first valid accelerometer sample
  T mag_age_s = T(1e9);                  // time since the last fresh magnetometer sample [s]
  RestBiasState<T> rest{};
  AccelRejectionState<T> accel_rejection{};
  MagDisturbanceState<T> mag_disturbance{};
};

// Derived from Params and the nominal sample period by setup().
template <typename T>
struct MahonyCoefficients {
  T dt_s = T(0.001);
  NormBand<T> accel, mag;  // the plausibility gates
  T sin_decl = T(0);
  T cos_decl = T(1);
  T integral_bound = T(0);  // integral_limit_rad_s / ki (ki > 0): the bound on each axis of the
                            // integral itself [unit error * s]
  T accel_cos_tol = T(-1);  // cos(accel_rejection.angle_tol_rad); -1: no angle test
};

// The arithmetic of Mahony's step past its gates, on any value type V (value_ops.hpp), shared by
// Mahony below and the tuner's SIMD lanes. Measured directions (W) may be of V's scalar type.

// The magnetic error m_meas x m_pred: h_W = R m_meas keeps its horizontal magnitude and vertical
// component, its horizontal part is placed on magnetic north (sin_decl, cos_decl), rotated back
// to S (R^T) and compared.
template <typename V, typename W>
inline Values3<V> magErrorOf(const Rotation3<V>& r_WS, const Values3<W>& m_meas,
                             const Values3<V>& h_W, typename ValueOps<V>::Scalar sin_decl,
                             typename ValueOps<V>::Scalar cos_decl) {
  const V b_h = ValueOps<V>::sqrt(h_W.x * h_W.x + h_W.y * h_W.y);
  const Values3<V> b_W{b_h * sin_decl, b_h * cos_decl, h_W.z};
  return crossOf(m_meas, mulColOf(r_WS, b_W));
}

// One axis of the error integral, integral + e dt bounded to [-lim, lim] (anti-windup).
template <typename V>
inline V integralStepOf(V integral, V e, typename ValueOps<V>::Scalar dt_s, V lim) {
  using O = ValueOps<V>;
  const V n = integral + e * dt_s;
  return O::select(n > lim, lim, O::select(n < -lim, -lim, n));
}

// q <- normalise(q * exp(omega' dt / 2)) with the PI rate omega' = omega + kp e + ki integral.
template <typename V, typename W>
inline Quat<V> attitudeStepOf(const Quat<V>& q, const Values3<W>& omega_S, const Values3<V>& e,
                              const Values3<V>& integral, V kp, V ki,
                              typename ValueOps<V>::Scalar dt_s) {
  const V cx = omega_S.x + kp * e.x + ki * integral.x;
  const V cy = omega_S.y + kp * e.y + ki * integral.y;
  const V cz = omega_S.z + kp * e.z + ki * integral.z;
  return normalized(multiply(q, expRotationVectorOf(cx * dt_s, cy * dt_s, cz * dt_s)));
}

// update() (FiniteGuard) runs updateUnguarded() and probes the gyro, dt and stateProbe(); the
// accelerometer's NaN fails the norm band, an infinity there gives a NaN error; the
// magnetometer's fails its band. A non-finite probe restarts the filter (reset(): the next
// valid accelerometer sample initialises it again).
template <typename T>
class Mahony : public FilterParts<MahonyParams<T>, MahonyState<T>, MahonyCoefficients<T>>,
               public FiniteGuard<Mahony<T>, T> {
  using Parts = FilterParts<MahonyParams<T>, MahonyState<T>, MahonyCoefficients<T>>;
  using Parts::params_, Parts::coeffs_, Parts::state_;

 public:
  using typename Parts::Params, typename Parts::State, typename Parts::Coefficients;

  Mahony() { setup(Params{}, T(0.001)); }
  Mahony(const Params& params, T dt_s) { setup(params, dt_s); }

  // Store params and compute the derived coefficients; keeps the state.
  void setup(const Params& params, T dt_s) {
    params_ = params;
    coeffs_.dt_s = dt_s;
    setupGates(params, coeffs_);
    coeffs_.integral_bound = params.ki > T(0) ? params.integral_limit_rad_s / params.ki : T(0);
    coeffs_.accel_cos_tol =
        params.accel_rejection.enabled ? pm::cos(params.accel_rejection.angle_tol_rad) : T(-1);
  }

  // Attitude from one resting sample (the paper's level power-up): roll and pitch from gravity,
  // yaw from the tilt-compensated field if the magnetometer is used and valid, else yaw = 0.
  // Clears the integral. Returns false (state unchanged) if the accelerometer sample is invalid.
  bool initialise(const Vec3<T>& f_S, const Vec3<T>& m_S, bool m_valid = true) {
    return startAtRest(params_, coeffs_, f_S, m_S, m_valid, state_, state_.integral_e);
  }

  // The state's probe (finite_guard.hpp): attitude, integral and rest bias.
  T stateProbe() const {
    return finiteProbe(state_.q_WS) + finiteProbe(state_.integral_e) +
           finiteProbe(state_.rest.bias_S);
  }
  // The inputs' probe plus the state's.
  T probeWith(T inputs) const { return inputs + stateProbe(); }

  // One step without the guard (update() guards it; MahonyEkf guards its whole step instead).
  // omega_S [rad/s], f_S [m/s^2], m_S [uT], dt_s [s]; m_fresh: m_S is a new sample (a repeated
  // old one ages, and is dropped after mag_max_age_s). Until initialised, the first valid
  // accelerometer sample initialises the attitude (and that step does not integrate).
  void updateUnguarded(const Vec3<T>& omega_S, const Vec3<T>& f_S, const Vec3<T>& m_S, T dt_s,
                       bool m_fresh = true) {
    ageMagnetometer(state_.mag_age_s, m_fresh, dt_s);
    const bool accel_plausible = coeffs_.accel.contains(f_S);
    const bool mag_plausible = params_.use_magnetometer &&
                               state_.mag_age_s <= params_.mag_max_age_s &&
                               coeffs_.mag.contains(m_S);
    last_accel_used_ = false;
    last_mag_used_ = false;
    last_accel_rejected_ = false;
    last_mag_rejected_ = false;
    if (!state_.initialised) {
      initialise(f_S, m_S, mag_plausible);
      last_accel_used_ = accel_plausible;
      last_mag_used_ = mag_plausible;
      last_error_ = Vec3<T>::Zero();
      return;
    }
    Vec3<T> omega_b_S = omega_S;
    if (params_.rest.enabled) {
      last_at_rest_ = RestBias<T>::update(params_.rest, state_.rest, omega_S, f_S, dt_s);
      omega_b_S = omega_S - state_.rest.bias_S;
    }
    const Quat<T>& q = state_.q_WS;
    const Rotation3<T> r_WS = rotationOf(q);  // one evaluation for all three rotations below
    Vec3<T> e = Vec3<T>::Zero();
    const T f2 = f_S.squaredNorm();
    const bool accel_candidate =
        accel_plausible ||
        (params_.accel_rejection.enabled && state_.accel_rejection.recovering && f2 > T(0));
    if (accel_candidate) {
      // Eq 11: world up seen in S, [2(q1q3 - q0q2), 2(q2q3 + q0q1), 1 - 2(q1^2 + q2^2)] (the
      // third row of R(q_WS)); eqs 12-14: e_g = v_meas x v_pred.
      const Vec3<T> v_pred(r_WS.r20, r_WS.r21, r_WS.r22);
      const Vec3<T> v_meas = f_S * (T(1) / pm::sqrt(f2));
      bool use = accel_plausible;
      if (params_.accel_rejection.enabled) {
        const bool far = !accel_plausible || v_meas.dot(v_pred) < coeffs_.accel_cos_tol;
        use = AccelRejection<T>::update(params_.accel_rejection, state_.accel_rejection, far, dt_s);
      }
      if (use) e += cross(v_meas, v_pred);
      last_accel_used_ = use;
      last_accel_rejected_ = !use;
    } else if (params_.accel_rejection.enabled && f2 > T(0)) {
      AccelRejection<T>::update(params_.accel_rejection, state_.accel_rejection, true, dt_s);
      last_accel_rejected_ = true;
    }
    if (mag_plausible) {
      // Measured direction to W, then magErrorOf.
      const T m2 = m_S.squaredNorm();
      const T inv_m = T(1) / pm::sqrt(m2);
      const Values3<T> m_meas = values3(m_S * inv_m);
      const Values3<T> h_W = mulRowOf(r_WS, m_meas);
      bool use = true;
      if (params_.mag_disturbance.enabled) {
        // The dip in the current attitude: the field's up component (negative in the north).
        use = MagDisturbance<T>::update(params_.mag_disturbance, state_.mag_disturbance, m2 * inv_m,
                                        pm::asin(h_W.z), dt_s);
      }
      if (use) {
        const Values3<T> e_m =
            magErrorOf(r_WS, m_meas, h_W, coeffs_.sin_decl, coeffs_.cos_decl);
        e += magCorrection(Vec3<T>(e_m.x, e_m.y, e_m.z));
      }
      last_mag_used_ = use;
      last_mag_rejected_ = !use;
    }
    if (params_.ki > T(0) && (last_accel_used_ || last_mag_used_)) {
      // Anti-windup: bound the integral's contribution ki * integral per axis.
      for (int i = 0; i < 3; ++i) {
        state_.integral_e[i] =
            integralStepOf(state_.integral_e[i], e[i], dt_s, coeffs_.integral_bound);
      }
    }
    state_.q_WS = attitudeStepOf(q, values3(omega_b_S), values3(e), values3(state_.integral_e),
                                 params_.kp, params_.ki, dt_s);
    last_error_ = e;
  }

  // The gyro sample with the rest bias removed and Mahony's integral term added: the rate the
  // Mahony-EKF's prediction takes when ekf_uses_bias_corrected_gyro [rad/s].
  Vec3<T> biasCorrectedRate(const Vec3<T>& omega_S) const {
    const Vec3<T> omega_b_S =
        params_.rest.enabled ? Vec3<T>(omega_S - state_.rest.bias_S) : omega_S;
    return omega_b_S + params_.ki * state_.integral_e;
  }

  const Quat<T>& quat_WS() const { return state_.q_WS; }
  EulerAngles<T> euler() const { return toEuler(state_.q_WS); }
  // Diagnostics of the last update (not part of the State: recomputed every step).
  const Vec3<T>& lastError() const { return last_error_; }
  bool lastAccelUsed() const { return last_accel_used_; }
  bool lastMagUsed() const { return last_mag_used_; }
  // The accelerometer was rejected (AccelRejection) / the field was disturbed (MagDisturbance).
  bool lastAccelRejected() const { return last_accel_rejected_; }
  bool lastMagRejected() const { return last_mag_rejected_; }
  bool lastAtRest() const { return last_at_rest_; }

 private:
  // The magnetometer's share of the error: weighted by mag_gain_ratio, and scaled down so that
  // its proportional rate kp * |e_m| stays within mag_rate_max_rad_s.
  Vec3<T> magCorrection(Vec3<T> e_m) const {
    if (params_.mag_gain_ratio != T(1)) e_m *= params_.mag_gain_ratio;
    if (params_.mag_rate_max_rad_s > T(0)) {
      const T rate2 = params_.kp * params_.kp * e_m.squaredNorm();
      const T max = params_.mag_rate_max_rad_s;
      if (rate2 > max * max) e_m *= max / pm::sqrt(rate2);
    }
    return e_m;
  }
  static Values3<T> values3(const Vec3<T>& v) { return Values3<T>{v.x(), v.y(), v.z()}; }
  Vec3<T> last_error_ = Vec3<T>::Zero();
  bool last_accel_used_ = false;
  bool last_mag_used_ = false;
  bool last_accel_rejected_ = false;
  bool last_mag_rejected_ = false;
  bool last_at_rest_ = false;
};

// The paper's Mahony (section 2.3): one gain for both references, the norm gates only, no rest
// bias, no disturbance detection.
template <typename T>
inline MahonyParams<T> paperMahonyParams() {
  MahonyParams<T> p;
  p.kp = T(1);
  p.ki = T(0.1);
  p.accel_min_mps2 = T(0.5 * 9.80665);
  p.accel_max_mps2 = T(1.5 * 9.80665);
  p.mag_gain_ratio = T(1);
  p.mag_rate_max_rad_s = T(0);
  p.rest.enabled = false;
  p.accel_rejection.enabled = false;
  p.mag_disturbance.enabled = false;
  return p;
}

}  // namespace armtwin::fusion
