// VQF, the orientation filter of D. Laidig and T. Seel, "VQF: Highly accurate IMU orientation
// estimation with bias estimation and magnetic disturbance rejection", Information Fusion 91
// (2023), with the paper's default parameters (docs/fusion.md, "VQF"). Per sample:
//   1. gyro strapdown integration q_IS <- q_IS * exp(dt (omega_S - b) / 2) into an almost-inertial
//      frame I (drifts only with the gyro error);
//   2. the accelerometer rotated into I and low-passed there (tau_acc); the inclination correction
//      q_EI turns the filtered vector onto +z of the 6D earth frame E (heading arbitrary);
//   3. gyro bias b by a 3-state Kalman filter: in rest (low-passed gyro/accelerometer quiet for
//      rest_min_t_s) from the low-passed gyro, in motion from the inclination corrections;
//   4. heading: delta turns E about z so the horizontal field points north (+y), a first-order
//      filter (tau_mag) on the disagreement angle, suspended while the field's norm or dip departs
//      from a learned reference (magnetic disturbance), with acceptance of a new steady field.
// Output q_WS = Rz(delta - declination) * q_EI * q_IS: S-vectors into W = ENU (y geographic north;
// with declination 0, magnetic north). Until a magnetometer sample arrives, heading is that of
// the start (6D).
//
// Sample periods: the low-pass and gain coefficients are computed by setup() for the nominal
// periods (IMU dt_s, magnetometer mag_dt_s); the dt given to update() drives only the gyro
// integration, so timing jitter integrates correctly; a different rate needs setup() again.
#pragma once

#include "fusion/filter_base.hpp"
#include "fusion/portable_math.hpp"
#include "fusion/quaternion.hpp"
#include "fusion/scalar.hpp"
#include "fusion/vqf_detail.hpp"

namespace armtwin::fusion {

template <typename T>
struct VqfParams {
  T tau_acc_s = T(3);                     // accelerometer low-pass time constant [s]
  T tau_mag_s = T(9);                     // heading correction time constant [s]
  bool use_magnetometer = true;           // false: 6D (heading from the gyro alone)
  bool motion_bias_est = true;            // bias estimation from inclination corrections
  bool rest_bias_est = true;              // bias estimation in rest
  bool mag_dist_rejection = true;         // magnetic disturbance detection and rejection
  T bias_sigma_init_deg_s = T(0.5);       // initial bias standard deviation [deg/s]
  T bias_forgetting_time_s = T(100);      // time for the bias sigma to grow by 0.1 deg/s [s]
  T bias_clip_deg_s = T(2);               // bias estimate and its innovations clipped to +- [deg/s]
  T bias_sigma_motion_deg_s = T(0.1);     // motion-update measurement sigma [deg/s]
  T bias_vertical_forgetting = T(1e-4);   // motion-update weight of the vertical axis [-]
  T bias_sigma_rest_deg_s = T(0.03);      // rest-update measurement sigma [deg/s]
  T rest_min_t_s = T(1.5);                // quiet time before rest is detected [s]
  T rest_filter_tau_s = T(0.5);           // low-pass of the rest detection [s]
  T rest_th_gyr_deg_s = T(2);             // rest: |omega - lp(omega)| below [deg/s]
  T rest_th_acc_mps2 = T(0.5);            // rest: |f - lp(f)| below [m/s^2]
  T mag_current_tau_s = T(0.05);          // low-pass of the field's norm and dip [s] (<= 0: none)
  T mag_ref_tau_s = T(20);                // adaptation of the reference norm and dip [s]
  T mag_norm_th = T(0.1);                 // disturbed if |norm - ref| >= th * ref [-]
  T mag_dip_th_deg = T(10);               // disturbed if |dip - ref| >= th [deg]
  T mag_new_time_s = T(20);               // a steady new field is accepted after this motion [s]
  T mag_new_first_time_s = T(5);          // the same for the first field [s]
  T mag_new_min_gyr_deg_s = T(20);        // motion counts for acceptance above this rate [deg/s]
  T mag_min_undisturbed_time_s = T(0.5);  // undisturbed this long before the field is used [s]
  T mag_max_rejection_time_s = T(60);     // longest full rejection; then half gain [s]
  T mag_rejection_factor = T(2);          // gain divisor after it; rejection time recovers at
                                          // this multiple of real time when undisturbed [-]
  T declination_rad = T(0);               // magnetic declination, positive east [rad]
};

template <typename T>
struct VqfState {
  Quat<T> q_IS{};      // strapdown: S to the almost-inertial frame I
  Quat<T> q_EI{};      // inclination correction: I to the 6D earth frame E
  T delta_rad = T(0);  // heading: 9D earth frame = Rz(delta) E, north along +y
  bool rest_detected = false;
  bool mag_dist_detected = true;
  Vec3<T> acc_lp_I = Vec3<T>::Zero();  // low-passed f in I [m/s^2]
  vqf_detail::LowPassState<T, 3> acc_lp{};
  T acc_corr_rate_rad_s = T(0);                // last inclination correction / dt (diagnostic)
  T k_mag_init = T(1);                         // 1/N start gain of the heading filter, 0 once over
  T mag_dis_angle_rad = T(0);                  // last heading disagreement
  T mag_corr_rate_rad_s = T(0);                // last heading correction / mag_dt (diagnostic)
  Vec3<T> bias_rad_s = Vec3<T>::Zero();        // gyro bias estimate [rad/s]
  Mat3<T> bias_P = Mat3<T>::Zero();            // its covariance [(rad/s)^2], kept exactly symmetric
  vqf_detail::LowPassState<T, 9> bias_R_lp{};  // low-passed R(q_EI q_IS), row-major
  vqf_detail::LowPassState<T, 2> bias_Rb_lp{};  // low-passed (R b)_xy [rad/s]
  T rest_sq_dev_gyr = T(0);                     // |omega - lp(omega)|^2 [(rad/s)^2]
  T rest_sq_dev_acc = T(0);                     // |f - lp(f)|^2 [(m/s^2)^2]
  T rest_t_s = T(0);                            // quiet time so far
  Vec3<T> rest_gyr_lp = Vec3<T>::Zero();        // [rad/s]
  vqf_detail::LowPassState<T, 3> rest_gyr_lp_state{};
  Vec3<T> rest_acc_lp = Vec3<T>::Zero();  // [m/s^2]
  vqf_detail::LowPassState<T, 3> rest_acc_lp_state{};
  T mag_ref_norm = T(0);  // learned field norm [unit of m_S]; 0: none yet
  T mag_ref_dip_rad = T(0);
  T mag_undisturbed_t_s = T(0);
  T mag_reject_t_s = T(60);  // reset() sets mag_max_rejection_time_s
  T mag_candidate_norm = T(-1);
  T mag_candidate_dip_rad = T(0);
  T mag_candidate_t_s = T(0);
  T mag_norm = T(0);     // low-passed norm of the field in E
  T mag_dip_rad = T(0);  // low-passed dip (positive: field points down)
  vqf_detail::LowPassState<T, 2> mag_norm_dip_lp{};
};

// Derived from Params and the nominal periods by setup().
template <typename T>
struct VqfCoefficients {
  T dt_s = T(0.001);      // IMU period
  T mag_dt_s = T(0.001);  // magnetometer period
  vqf_detail::LowPassCoefficients<T> acc_lp{};
  vqf_detail::LowPassCoefficients<T> rest_lp{};
  vqf_detail::LowPassCoefficients<T> mag_norm_dip_lp{};
  T k_mag = T(0);      // heading filter gain per magnetometer sample
  T k_mag_ref = T(0);  // reference norm/dip gain per magnetometer sample
  T bias_P0 = T(0);    // initial and largest bias variance [(rad/s)^2]
  T bias_V = T(0);     // bias process noise per IMU sample [(rad/s)^2]
  T bias_motion_W = T(0);
  T bias_vertical_W = T(0);
  T bias_rest_W = T(0);
  T bias_clip_rad_s = T(0);
  T rest_th_gyr2 = T(0);  // squared thresholds
  T rest_th_acc2 = T(0);
  T mag_dip_th_rad = T(0);
  T mag_new_min_gyr_rad_s = T(0);
};

// update() (FiniteGuard) runs updateUnguarded() and probes the gyro, dt, both attitudes, the
// bias and the heading; a non-finite one restarts the filter.
template <typename T>
class Vqf : public FilterParts<VqfParams<T>, VqfState<T>, VqfCoefficients<T>>,
            public FiniteGuard<Vqf<T>, T> {
  using Parts = FilterParts<VqfParams<T>, VqfState<T>, VqfCoefficients<T>>;
  using Parts::params_, Parts::coeffs_, Parts::state_;

 public:
  using typename Parts::Params, typename Parts::State, typename Parts::Coefficients;

  Vqf() {
    setup(Params{}, T(0.001));
    reset();
  }
  // mag_dt_s <= 0: the magnetometer has the IMU's period.
  Vqf(const Params& params, T dt_s, T mag_dt_s = T(0)) {
    setup(params, dt_s, mag_dt_s);
    reset();
  }

  // Store params and compute the coefficients for the nominal periods; keeps the state.
  void setup(const Params& params, T dt_s, T mag_dt_s = T(0)) {
    params_ = params;
    Coefficients& k = coeffs_;
    k.dt_s = dt_s;
    k.mag_dt_s = mag_dt_s > T(0) ? mag_dt_s : dt_s;
    k.acc_lp = vqf_detail::lowPassCoefficients(params.tau_acc_s, dt_s);
    k.rest_lp = vqf_detail::lowPassCoefficients(params.rest_filter_tau_s, dt_s);
    if (params.mag_current_tau_s > T(0)) {
      k.mag_norm_dip_lp = vqf_detail::lowPassCoefficients(params.mag_current_tau_s, k.mag_dt_s);
    }
    k.k_mag = vqf_detail::gainFromTau(params.tau_mag_s, k.mag_dt_s);
    k.k_mag_ref = vqf_detail::gainFromTau(params.mag_ref_tau_s, k.mag_dt_s);
    const T deg = pm::kPi<T> / T(180);
    const T s0 = params.bias_sigma_init_deg_s * deg;
    k.bias_P0 = s0 * s0;
    // The process noise lets the variance grow from 0 to (0.1 deg/s)^2 in the forgetting time.
    const T s_forget = T(0.1) * deg;
    k.bias_V = s_forget * s_forget * dt_s / params.bias_forgetting_time_s;
    // Measurement variances W = p^2 / V + p: the steady-state variance of a continuous update
    // with measurement variance W is then p.
    const T s_motion = params.bias_sigma_motion_deg_s * deg;
    const T p_motion = s_motion * s_motion;
    k.bias_motion_W = p_motion * p_motion / k.bias_V + p_motion;
    const T vf =
        params.bias_vertical_forgetting > T(1e-10) ? params.bias_vertical_forgetting : T(1e-10);
    k.bias_vertical_W = k.bias_motion_W / vf;
    const T s_rest = params.bias_sigma_rest_deg_s * deg;
    const T p_rest = s_rest * s_rest;
    k.bias_rest_W = p_rest * p_rest / k.bias_V + p_rest;
    k.bias_clip_rad_s = params.bias_clip_deg_s * deg;
    const T th_gyr = params.rest_th_gyr_deg_s * deg;
    k.rest_th_gyr2 = th_gyr * th_gyr;
    k.rest_th_acc2 = params.rest_th_acc_mps2 * params.rest_th_acc_mps2;
    k.mag_dip_th_rad = params.mag_dip_th_deg * deg;
    k.mag_new_min_gyr_rad_s = params.mag_new_min_gyr_deg_s * deg;
  }

  // The start state: identity attitudes, no bias (variance P0), no magnetic reference.
  void reset() {
    state_ = State{};
    state_.bias_P = Mat3<T>::Identity() * coeffs_.bias_P0;
    state_.mag_reject_t_s = params_.mag_max_rejection_time_s;
  }

  // One step. omega_S [rad/s], f_S [m/s^2], m_S [uT, any unit], dt_s [s] for the gyro
  // integration; m_fresh: m_S is a new sample (a repeated one is skipped). An all-zero f_S or
  // m_S is skipped too (no sample).
  void updateUnguarded(const Vec3<T>& omega_S, const Vec3<T>& f_S, const Vec3<T>& m_S, T dt_s,
                       bool m_fresh = true) {
    updateGyr(omega_S, dt_s);
    updateAcc(f_S);
    if (m_fresh && params_.use_magnetometer) {
      updateMag(m_S);
    }
  }

  // The inputs' probe plus the state's (finite_guard.hpp): both attitudes, the bias and the
  // heading.
  T probeWith(T inputs) const {
    const State& s = state_;
    return inputs + finiteProbe(s.q_IS) + finiteProbe(s.q_EI) + finiteProbe(s.bias_rad_s) +
           s.delta_rad * T(0);
  }

  // Gyro part: rest detection on the gyro, then the strapdown step with the bias removed.
  void updateGyr(const Vec3<T>& omega_S, T dt_s) {
    State& s = state_;
    if (params_.rest_bias_est || params_.mag_dist_rejection) {
      vqf_detail::lowPassStep(coeffs_.rest_lp, s.rest_gyr_lp_state, omega_S.data(),
                              s.rest_gyr_lp.data());
      const Vec3<T> dev = omega_S - s.rest_gyr_lp;
      s.rest_sq_dev_gyr = dev.x() * dev.x() + dev.y() * dev.y() + dev.z() * dev.z();
      // A low-passed rate beyond the bias clip is motion, not bias.
      const T clip = coeffs_.bias_clip_rad_s;
      if (s.rest_sq_dev_gyr >= coeffs_.rest_th_gyr2 || pm::fabs(s.rest_gyr_lp.x()) > clip ||
          pm::fabs(s.rest_gyr_lp.y()) > clip || pm::fabs(s.rest_gyr_lp.z()) > clip) {
        s.rest_t_s = T(0);
        s.rest_detected = false;
      }
    }
    const Vec3<T> w = omega_S - s.bias_rad_s;
    s.q_IS = normalized(multiply(s.q_IS, expRotationVector<T>(w * dt_s)));
  }

  // Accelerometer part: rest detection, inclination correction, bias estimation.
  void updateAcc(const Vec3<T>& f_S) {
    if (f_S.x() == T(0) && f_S.y() == T(0) && f_S.z() == T(0)) {
      return;
    }
    State& s = state_;
    const Coefficients& k = coeffs_;
    if (params_.rest_bias_est) {
      vqf_detail::lowPassStep(k.rest_lp, s.rest_acc_lp_state, f_S.data(), s.rest_acc_lp.data());
      const Vec3<T> dev = f_S - s.rest_acc_lp;
      s.rest_sq_dev_acc = dev.x() * dev.x() + dev.y() * dev.y() + dev.z() * dev.z();
      if (s.rest_sq_dev_acc >= k.rest_th_acc2) {
        s.rest_t_s = T(0);
        s.rest_detected = false;
      } else {
        s.rest_t_s += k.dt_s;
        if (s.rest_t_s >= params_.rest_min_t_s) {
          s.rest_detected = true;
        }
      }
    }

    // Low-pass in I, where a static gravity is constant whatever the motion.
    const Vec3<T> f_I = rotate(s.q_IS, f_S);
    vqf_detail::lowPassStep(k.acc_lp, s.acc_lp, f_I.data(), s.acc_lp_I.data());
    // Filtered gravity direction in E; the correction turns it onto +z about a horizontal axis.
    Vec3<T> a_E = rotate(s.q_EI, s.acc_lp_I);
    const T n = pm::sqrt(a_E.squaredNorm());
    if (n > T(0)) {
      a_E *= T(1) / n;
    }
    const T cw = pm::sqrt((a_E.z() + T(1)) * T(0.5));
    Quat<T> corr;
    if (cw > T(1e-6)) {
      corr = Quat<T>{cw, T(0.5) * a_E.y() / cw, T(-0.5) * a_E.x() / cw, T(0)};
    } else {
      corr = Quat<T>{T(0), T(1), T(0), T(0)};  // upside down: half a turn about x
    }
    s.q_EI = normalized(multiply(corr, s.q_EI));
    // acos(a_z) written with the portable atan2.
    const T sin_c = pm::sqrt(pm::fabs((T(1) - a_E.z()) * (T(1) + a_E.z())));
    s.acc_corr_rate_rad_s = pm::atan2(sin_c, a_E.z()) / k.dt_s;

    if (params_.motion_bias_est || params_.rest_bias_est) {
      estimateBias(a_E);
    }
  }

  // Magnetometer part: disturbance detection and the heading filter.
  void updateMag(const Vec3<T>& m_S) {
    if (m_S.x() == T(0) && m_S.y() == T(0) && m_S.z() == T(0)) {
      return;
    }
    State& s = state_;
    const Coefficients& k = coeffs_;
    const Vec3<T> m_E = rotate(quat6D_WS(), m_S);

    if (params_.mag_dist_rejection) {
      const T norm = pm::sqrt(m_E.squaredNorm());
      T nd[2] = {norm, norm > T(0) ? -pm::asin(m_E.z() / norm) : T(0)};
      if (params_.mag_current_tau_s > T(0)) {
        vqf_detail::lowPassStep(k.mag_norm_dip_lp, s.mag_norm_dip_lp, nd, nd);
      }
      s.mag_norm = nd[0];
      s.mag_dip_rad = nd[1];
      const T th_n = params_.mag_norm_th;
      // Disturbed whenever norm or dip leave the reference's band; undisturbed only after
      // mag_min_undisturbed_time_s inside it, when the reference also adapts.
      if (pm::fabs(s.mag_norm - s.mag_ref_norm) < th_n * s.mag_ref_norm &&
          pm::fabs(s.mag_dip_rad - s.mag_ref_dip_rad) < k.mag_dip_th_rad) {
        s.mag_undisturbed_t_s += k.mag_dt_s;
        if (s.mag_undisturbed_t_s >= params_.mag_min_undisturbed_time_s) {
          s.mag_dist_detected = false;
          s.mag_ref_norm += k.k_mag_ref * (s.mag_norm - s.mag_ref_norm);
          s.mag_ref_dip_rad += k.k_mag_ref * (s.mag_dip_rad - s.mag_ref_dip_rad);
        }
      } else {
        s.mag_undisturbed_t_s = T(0);
        s.mag_dist_detected = true;
      }
      // A new field that stays steady while the sensor turns (so it is not a local bump) for
      // mag_new_time_s (the first one: mag_new_first_time_s) replaces the reference.
      if (pm::fabs(s.mag_norm - s.mag_candidate_norm) < th_n * s.mag_candidate_norm &&
          pm::fabs(s.mag_dip_rad - s.mag_candidate_dip_rad) < k.mag_dip_th_rad) {
        if (s.rest_gyr_lp.squaredNorm() >= k.mag_new_min_gyr_rad_s * k.mag_new_min_gyr_rad_s) {
          s.mag_candidate_t_s += k.mag_dt_s;
        }
        s.mag_candidate_norm += k.k_mag_ref * (s.mag_norm - s.mag_candidate_norm);
        s.mag_candidate_dip_rad += k.k_mag_ref * (s.mag_dip_rad - s.mag_candidate_dip_rad);
        if (s.mag_dist_detected &&
            (s.mag_candidate_t_s >= params_.mag_new_time_s ||
             (s.mag_ref_norm == T(0) && s.mag_candidate_t_s >= params_.mag_new_first_time_s))) {
          s.mag_ref_norm = s.mag_candidate_norm;
          s.mag_ref_dip_rad = s.mag_candidate_dip_rad;
          s.mag_dist_detected = false;
          s.mag_undisturbed_t_s = params_.mag_min_undisturbed_time_s;
        }
      } else {
        s.mag_candidate_t_s = T(0);
        s.mag_candidate_norm = s.mag_norm;
        s.mag_candidate_dip_rad = s.mag_dip_rad;
      }
    }

    // Heading of the horizontal field in E, clockwise from +y, minus the current correction.
    s.mag_dis_angle_rad = wrapOnce(pm::atan2(m_E.x(), m_E.y()) - s.delta_rad);
    T gain = k.k_mag;
    if (params_.mag_dist_rejection) {
      if (s.mag_dist_detected) {
        if (s.mag_reject_t_s <= params_.mag_max_rejection_time_s) {
          s.mag_reject_t_s += k.mag_dt_s;
          gain = T(0);
        } else {
          gain /= params_.mag_rejection_factor;
        }
      } else {
        const T r = s.mag_reject_t_s - params_.mag_rejection_factor * k.mag_dt_s;
        s.mag_reject_t_s = r > T(0) ? r : T(0);
      }
    }
    // Start: gain at least 1/N on the N-th sample (a running mean), until tau_mag has passed.
    if (s.k_mag_init != T(0)) {
      if (gain < s.k_mag_init) {
        gain = s.k_mag_init;
      }
      s.k_mag_init = s.k_mag_init / (s.k_mag_init + T(1));
      if (s.k_mag_init * params_.tau_mag_s < k.mag_dt_s) {
        s.k_mag_init = T(0);
      }
    }
    s.delta_rad = wrapOnce(s.delta_rad + gain * s.mag_dis_angle_rad);
    s.mag_corr_rate_rad_s = gain * s.mag_dis_angle_rad / k.mag_dt_s;
  }

  // q_WS: Rz(delta - declination) * q_EI * q_IS (computed on call).
  Quat<T> quat_WS() const {
    T sn, cs;
    pm::sinCos(T(0.5) * (state_.delta_rad - params_.declination_rad), sn, cs);
    const Quat<T> q = quat6D_WS();
    return Quat<T>{cs * q.w - sn * q.z, cs * q.x - sn * q.y, cs * q.y + sn * q.x,
                   cs * q.z + sn * q.w};
  }
  // Without the heading correction: q_EI * q_IS (tilt right, heading that of the start).
  Quat<T> quat6D_WS() const { return multiply(state_.q_EI, state_.q_IS); }
  EulerAngles<T> euler() const { return toEuler(quat_WS()); }

  const Vec3<T>& bias_rad_s() const { return state_.bias_rad_s; }
  // Upper bound of the bias standard deviation [rad/s]: sqrt of the largest absolute row sum
  // of P (Gershgorin), at most sigma_init.
  T biasSigma_rad_s() const {
    const Mat3<T>& p = state_.bias_P;
    T m = T(0);
    for (int i = 0; i < 3; ++i) {
      const T r = pm::fabs(p(i, 0)) + pm::fabs(p(i, 1)) + pm::fabs(p(i, 2));
      m = r > m ? r : m;
    }
    return pm::sqrt(m < coeffs_.bias_P0 ? m : coeffs_.bias_P0);
  }
  bool restDetected() const { return state_.rest_detected; }
  bool magDistDetected() const { return state_.mag_dist_detected; }
  T delta_rad() const { return state_.delta_rad; }

 private:
  static T wrapOnce(T a) {
    const T two_pi = T(2) * pm::kPi<T>;
    if (a > pm::kPi<T>) {
      return a - two_pi;
    }
    if (a < -pm::kPi<T>) {
      return a + two_pi;
    }
    return a;
  }

  // Kalman filter on the bias b (3 states), after the inclination correction of a_E (the
  // normalised filtered gravity in E before the correction).
  void estimateBias(const Vec3<T>& a_E) {
    State& s = state_;
    const Coefficients& k = coeffs_;
    const T clip = k.bias_clip_rad_s;
    const Vec3<T>& b = s.bias_rad_s;
    // R maps S-rates to E (rotation of q_EI q_IS); R b's horizontal part is low-passed with R
    // itself, so the motion update compares like with like.
    const Mat3<T> r_now = toRotationMatrix(quat6D_WS());
    T rv[9];
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) {
        rv[3 * i + j] = r_now(i, j);
      }
    }
    T rb[2] = {rv[0] * b.x() + rv[1] * b.y() + rv[2] * b.z(),
               rv[3] * b.x() + rv[4] * b.y() + rv[5] * b.z()};
    vqf_detail::lowPassStep(k.acc_lp, s.bias_R_lp, rv, rv);
    vqf_detail::lowPassStep(k.acc_lp, s.bias_Rb_lp, rb, rb);

    T h[9];  // measurement matrix
    Vec3<T> e;
    Vec3<T> w_meas;
    bool measure = true;
    if (s.rest_detected && params_.rest_bias_est) {
      // In rest the low-passed gyro is the bias.
      e = s.rest_gyr_lp - b;
      for (int i = 0; i < 9; ++i) {
        h[i] = (i % 4 == 0) ? T(1) : T(0);
      }
      w_meas = Vec3<T>::Constant(k.bias_rest_W);
    } else if (params_.motion_bias_est) {
      // The correction rate (-a_y, a_x) / dt about E's x and y is what the bias left in the
      // filtered attitude: measurement lp(R b), predicted lp(R) b. Vertical: no information,
      // a weak pull to zero.
      for (int i = 0; i < 9; ++i) {
        h[i] = rv[i];
      }
      e.x() = -a_E.y() / k.dt_s + rb[0] - (h[0] * b.x() + h[1] * b.y() + h[2] * b.z());
      e.y() = a_E.x() / k.dt_s + rb[1] - (h[3] * b.x() + h[4] * b.y() + h[5] * b.z());
      e.z() = -(h[6] * b.x() + h[7] * b.y() + h[8] * b.z());
      w_meas = Vec3<T>(k.bias_motion_W, k.bias_motion_W, k.bias_vertical_W);
    } else {
      measure = false;
    }

    // Prediction: the variance grows by V per sample up to P0 (also without a measurement).
    Mat3<T>& p = s.bias_P;
    for (int i = 0; i < 3; ++i) {
      if (p(i, i) < k.bias_P0) {
        p(i, i) += k.bias_V;
      }
    }
    if (!measure) {
      return;
    }
    for (int i = 0; i < 3; ++i) {
      e[i] = e[i] < -clip ? -clip : (e[i] > clip ? clip : e[i]);
    }
    // A = H P (P symmetric: its upper triangle is read); S = A H^T + W (symmetric).
    const T p00 = p(0, 0), p01 = p(0, 1), p02 = p(0, 2), p11 = p(1, 1), p12 = p(1, 2),
            p22 = p(2, 2);
    T a[9];
    for (int i = 0; i < 3; ++i) {
      const T hi0 = h[3 * i], hi1 = h[3 * i + 1], hi2 = h[3 * i + 2];
      a[3 * i + 0] = hi0 * p00 + hi1 * p01 + hi2 * p02;
      a[3 * i + 1] = hi0 * p01 + hi1 * p11 + hi2 * p12;
      a[3 * i + 2] = hi0 * p02 + hi1 * p12 + hi2 * p22;
    }
    auto dotRows = [&](int i, int j) {  // (A H^T)_ij = row i of A . row j of H
      return a[3 * i] * h[3 * j] + a[3 * i + 1] * h[3 * j + 1] + a[3 * i + 2] * h[3 * j + 2];
    };
    const T s00 = dotRows(0, 0) + w_meas.x(), s11 = dotRows(1, 1) + w_meas.y(),
            s22 = dotRows(2, 2) + w_meas.z();
    const T s01 = dotRows(0, 1), s02 = dotRows(0, 2), s12 = dotRows(1, 2);
    const Symmetric3<T> inv = symmetricInverse(Symmetric3<T>{s00, s01, s02, s11, s12, s22});
    const T i00 = inv.m00, i01 = inv.m01, i02 = inv.m02, i11 = inv.m11, i12 = inv.m12,
            i22 = inv.m22;
    // K = P H^T S^-1 = A^T S^-1: b += A^T (S^-1 e); P -= A^T S^-1 A (symmetric, upper
    // triangle computed and mirrored).
    const T u0 = i00 * e.x() + i01 * e.y() + i02 * e.z();
    const T u1 = i01 * e.x() + i11 * e.y() + i12 * e.z();
    const T u2 = i02 * e.x() + i12 * e.y() + i22 * e.z();
    Vec3<T>& bias = s.bias_rad_s;
    bias.x() += a[0] * u0 + a[3] * u1 + a[6] * u2;
    bias.y() += a[1] * u0 + a[4] * u1 + a[7] * u2;
    bias.z() += a[2] * u0 + a[5] * u1 + a[8] * u2;
    T g[9];  // S^-1 A
    for (int j = 0; j < 3; ++j) {
      g[j] = i00 * a[j] + i01 * a[3 + j] + i02 * a[6 + j];
      g[3 + j] = i01 * a[j] + i11 * a[3 + j] + i12 * a[6 + j];
      g[6 + j] = i02 * a[j] + i12 * a[3 + j] + i22 * a[6 + j];
    }
    for (int i = 0; i < 3; ++i) {
      for (int j = i; j < 3; ++j) {
        const T d = p(i, j) - (a[i] * g[j] + a[3 + i] * g[3 + j] + a[6 + i] * g[6 + j]);
        p(i, j) = d;
        p(j, i) = d;
      }
    }
    for (int i = 0; i < 3; ++i) {
      bias[i] = bias[i] < -clip ? -clip : (bias[i] > clip ? clip : bias[i]);
    }
  }
};

}  // namespace armtwin::fusion
